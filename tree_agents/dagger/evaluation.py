"""The student alone, greedy, on given reset seeds: distance, episode length, falls and (where a teacher is
given) its action error against the teacher on the student's own states (the on-policy error that behaviour
cloning leaves high)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np


@dataclass(frozen=True)
class StudentEvaluation:
    """One greedy evaluation.

    :param seeds: the reset seeds
    :param distances: forward distance of the torso per episode, m
    :param lengths: control steps per episode
    :param falls: per episode, True if it ended by a fall
    :param action_mse: mean squared error against the teacher on the visited states (nan: no teacher)
    """

    seeds: tuple[int, ...]
    distances: tuple[float, ...]
    lengths: tuple[int, ...]
    falls: tuple[bool, ...]
    action_mse: float

    @property
    def mean_distance(self) -> float:
        return float(np.mean(self.distances))

    @property
    def n_falls(self) -> int:
        return int(sum(self.falls))

    def score(self) -> tuple[int, float]:
        """What the best student is kept by: fewest falls first, then the mean distance."""
        return (-self.n_falls, self.mean_distance)


def evaluate_student(
    act: Callable[[np.ndarray], np.ndarray],
    env: gym.Env,
    seeds: Sequence[int],
    teacher: Any = None,
    max_steps: int | None = None,
) -> StudentEvaluation:
    """Run ``act`` alone for one episode per seed.

    :param act: greedy action for one observation
    :param env: a single (not vectorised) env
    :param seeds: one reset seed per episode
    :param teacher: labels the visited states (``predict(obs, state, episode_start)``), or None
    :param max_steps: cut episodes at this many control steps (None: the env's own time limit)
    """
    distances, lengths, falls, errors = [], [], [], []
    for seed in seeds:
        obs, info = env.reset(seed=int(seed))
        x0 = float(info["x_position"])
        x = x0
        state, start, n, fell = None, np.ones(1, dtype=bool), 0, False
        while True:
            action = np.asarray(act(obs), dtype=np.float32).reshape(env.action_space.shape)
            if teacher is not None:
                label, state = teacher.predict(obs, state=state, episode_start=start, deterministic=True)
                errors.append(float(np.mean((action - np.asarray(label).reshape(action.shape)) ** 2)))
                start = np.zeros(1, dtype=bool)
            obs, _, terminated, truncated, info = env.step(action)
            x = float(info["x_position"])
            n += 1
            if terminated or truncated or (max_steps is not None and n >= max_steps):
                fell = bool(terminated)
                break
        distances.append(x - x0)
        lengths.append(n)
        falls.append(fell)
    return StudentEvaluation(
        tuple(int(s) for s in seeds),
        tuple(distances),
        tuple(lengths),
        tuple(falls),
        float(np.mean(errors)) if errors else float("nan"),
    )
