"""Log dumping under SB3's keys (as DQN writes them), for algorithms that run their own loop."""

from __future__ import annotations

import sys
import time

from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.utils import safe_mean


def record_rollout_logs(model: BaseAlgorithm, exploration_rate: float) -> None:
    """Record the episode count, the recent episodes' mean return and length, and epsilon.

    :param model: the algorithm (its ``ep_info_buffer`` and ``logger``)
    :param exploration_rate: the current epsilon
    """
    assert model.ep_info_buffer is not None
    model.logger.record("time/episodes", model._episode_num, exclude="tensorboard")
    if len(model.ep_info_buffer) > 0 and len(model.ep_info_buffer[0]) > 0:
        model.logger.record("rollout/ep_rew_mean", safe_mean([ep["r"] for ep in model.ep_info_buffer]))
        model.logger.record("rollout/ep_len_mean", safe_mean([ep["l"] for ep in model.ep_info_buffer]))
    model.logger.record("rollout/exploration_rate", exploration_rate)


def dump_time_logs(model: BaseAlgorithm) -> None:
    """Record fps, elapsed time and total steps, then write everything recorded so far.

    :param model: the algorithm (inside ``learn``, after ``_setup_learn`` set its start time)
    """
    elapsed = max((time.time_ns() - model.start_time) / 1e9, sys.float_info.epsilon)
    fps = int((model.num_timesteps - model._num_timesteps_at_start) / elapsed)
    model.logger.record("time/fps", fps)
    model.logger.record("time/time_elapsed", int(elapsed), exclude="tensorboard")
    model.logger.record("time/total_timesteps", model.num_timesteps, exclude="tensorboard")
    model.logger.dump(step=model.num_timesteps)
