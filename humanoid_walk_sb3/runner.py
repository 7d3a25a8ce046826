"""Runs any policy with SB3's ``predict`` interface (random, hand-coded, or a trained model) and
measures it with the same metrics and tensorboard keys as the training callback."""

from __future__ import annotations

from typing import Any, Protocol

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv
from torch.utils.tensorboard import SummaryWriter

from humanoid_walk_env.metrics.records_writer import write_records
from humanoid_walk_env.metrics.walking_metrics import WalkingMetrics
from humanoid_walk_sb3.env_facts import dt_and_mass, reset_infos, toppling_stiffness


class PredictPolicy(Protocol):
    """SB3's policy interface."""

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]: ...


def run_policy(
    policy: PredictPolicy,
    env: gym.Env | VecEnv,
    n_steps: int,
    log_dir: str | None = None,
    interval_seconds: float = 10.0,
    deterministic: bool = True,
    seed: int | None = None,
    count_fall_resets: bool = True,
) -> WalkingMetrics:
    """Run ``policy`` for ``n_steps`` control steps per env, resetting after every episode.

    :param policy: anything with SB3's ``predict(observation, state, episode_start, deterministic)``
    :param env: a single env (wrapped in a DummyVecEnv here) or a VecEnv
    :param n_steps: control steps (simulated time / dt) per env; with an action-repeat wrapper the run
        stops at the first decision that reaches it
    :param log_dir: tensorboard directory for the ``walk/*`` scalars, or None for no log
    :param interval_seconds: simulated seconds per forward-velocity interval
    :param deterministic: passed to ``predict``
    :param seed: seed for the first reset, or None
    :param count_fall_resets: count the jump back after a fall's reset as progress (the paper's plots)
    :return: the metrics (``.summary()``, ``.intervals``, ``.episodes``)
    """
    if n_steps < 1:
        raise ValueError(f"n_steps must be >= 1 control step, got {n_steps}")
    venv = env if isinstance(env, VecEnv) else DummyVecEnv([lambda: env])
    dt, mass = dt_and_mass(venv)
    metrics = WalkingMetrics(
        dt,
        mass,
        n_envs=venv.num_envs,
        interval_seconds=interval_seconds,
        count_fall_resets=count_fall_resets,
        toppling_stiffness=toppling_stiffness(venv),
    )
    writer = SummaryWriter(log_dir) if log_dir is not None else None
    if seed is not None:
        venv.seed(seed)
    obs = venv.reset()
    metrics.start(reset_infos(venv))
    state = None
    episode_start = np.ones(venv.num_envs, dtype=bool)
    steps_done = np.zeros(venv.num_envs, dtype=np.int64)
    try:
        while steps_done.min() < n_steps:
            action, state = policy.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)
            obs, _, dones, infos = venv.step(action)
            intervals, episodes = metrics.update(infos, dones, reset_infos(venv))
            if writer is not None:
                write_records(writer, intervals, episodes)
            steps_done += np.array([int(info.get("control_steps", 1)) for info in infos])
            episode_start = dones
    finally:
        if writer is not None:
            writer.close()
    return metrics
