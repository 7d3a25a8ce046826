"""DAgger's collector: the teacher and the student share the wheel, the teacher labels every state.

At each control step and in each env, the teacher acts with probability ``beta`` and the student (greedy)
otherwise. The teacher's own state machine is stepped on every observation either way, so its label is the
action it would take in the state the mixture reached (Ross, Gordon and Bagnell 2011, Algorithm 3.1). With
``beta`` 1 this is behaviour cloning's data; with ``beta`` 0 the states are the student's alone.

It is shared: NNDelayedQ's imitation phase can collect its examples with it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv


@dataclass
class RoundRollout:
    """What one collection gathered.

    :param observations: the visited states (n, obs_dim)
    :param labels: the teacher's action in each (n, act_dim)
    :param student_actions: the student's greedy action in each (n, act_dim)
    :param student_share: the fraction of steps the student's action was the one applied
    :param episode_lengths: control steps of the episodes that ended
    :param falls: how many of them ended by a fall (terminated, not truncated)
    """

    observations: np.ndarray
    labels: np.ndarray
    student_actions: np.ndarray
    student_share: float
    episode_lengths: list[int] = field(default_factory=list)
    falls: int = 0

    @property
    def action_mse(self) -> float:
        """Mean squared error of the student's action against the teacher's on these states."""
        return float(np.mean((self.student_actions - self.labels) ** 2))


class MixedCollector:
    """Steps a VecEnv with a mixture of teacher and student, keeping the teacher's state between calls.

    :param venv: the env(s) to collect in
    :param teacher: anything with ``predict(obs, state, episode_start, deterministic)``
    :param seed: seed of the coin that chooses who acts
    """

    def __init__(self, venv: VecEnv, teacher: Any, seed: int | None = None) -> None:
        self.venv = venv
        self.teacher = teacher
        self.rng = np.random.default_rng(seed)
        self._obs: np.ndarray | None = None
        self._teacher_state: Any = None
        self._starts = np.ones(venv.num_envs, dtype=bool)
        self._lengths = np.zeros(venv.num_envs, dtype=np.int64)

    def restart(self) -> None:
        """Begin fresh episodes at the next :meth:`collect` (after the env was used elsewhere)."""
        self._obs = None

    def collect(
        self,
        n_steps: int,
        beta: float,
        student: Callable[[np.ndarray], np.ndarray],
        on_step: Callable[[int, Any, np.ndarray], bool] | None = None,
    ) -> RoundRollout:
        """Collect ``n_steps`` labelled steps (summed over envs; rounded up to whole VecEnv steps).

        :param n_steps: labelled control steps to gather
        :param beta: probability that the teacher's action is applied, in [0, 1]
        :param student: greedy student actions for a batch of observations
        :param on_step: called after each VecEnv step with the envs' count, the step's infos and dones; False
            stops early
        """
        n_envs = self.venv.num_envs
        if self._obs is None:
            self._obs = self.venv.reset()
            self._teacher_state = None
            self._starts[:] = True
            self._lengths[:] = 0
        observations, labels, students = [], [], []
        applied_student = 0
        lengths: list[int] = []
        falls = 0
        gathered = 0
        while gathered < n_steps:
            obs = self._obs
            label, self._teacher_state = self.teacher.predict(
                obs, state=self._teacher_state, episode_start=self._starts, deterministic=True
            )
            label = np.asarray(label, dtype=np.float32).reshape(n_envs, -1)
            own = np.asarray(student(obs), dtype=np.float32).reshape(n_envs, -1)
            use_student = self.rng.random(n_envs) >= beta
            actions = np.where(use_student[:, None], own, label)
            observations.append(np.array(obs, dtype=np.float32).reshape(n_envs, -1))
            labels.append(label)
            students.append(own)
            applied_student += int(use_student.sum())
            self._obs, _, dones, infos = self.venv.step(actions)
            self._starts = np.asarray(dones, dtype=bool)
            self._lengths += 1
            for i in np.flatnonzero(self._starts):
                lengths.append(int(self._lengths[i]))
                falls += int(not infos[i].get("TimeLimit.truncated", False))
                self._lengths[i] = 0
            gathered += n_envs
            if on_step is not None and on_step(n_envs, infos, self._starts) is False:
                break
        return RoundRollout(
            np.concatenate(observations),
            np.concatenate(labels),
            np.concatenate(students),
            applied_student / max(gathered, 1),
            lengths,
            falls,
        )
