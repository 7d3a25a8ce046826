"""What a training phase's loop gets from the algorithm, explicitly.

The loops (``imitation_loop.py``, ``delayed_q_loop.py``) step the envs and keep SB3's counters through these
calls only; ``NNDelayedQ.learn`` builds one context per ``learn`` call, so the only code that writes the
algorithm's own state is the algorithm's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from stable_baselines3.common.logger import Logger

#: What ``PhaseContext.step`` returns: new observations, rewards, dones, infos, and False once a callback
#: asked to stop.
StepResult = tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]], bool]


@dataclass(frozen=True)
class PhaseContext:
    """The envs, the random generator, the logger, and the calls that change the algorithm's state.

    :param env: the agent's own training env (``training_env.DecisionVecEnv``) over the plain envs
    :param rng: the algorithm's random generator (exploration, command choices)
    :param logger: SB3's logger of the run
    :param step: step every env with the actions: counts the steps, runs the callbacks, keeps the new
        observations as the last ones and SB3's progress up to date
    :param num_timesteps: the steps taken so far
    :param last_obs: the latest observations
    :param end_episode: count a finished episode; returns the count since the run started
    :param add_updates: count Q updates
    :param n_updates: the Q updates counted so far
    :param set_exploration_rate: the epsilon ``predict`` explores with now
    :param record_rollout: record the episode count, the recent returns and lengths, and epsilon
    :param dump_logs: record fps, time and steps, then write everything recorded
    """

    env: Any  # the agent's own DecisionVecEnv
    rng: np.random.Generator
    logger: Logger
    step: Callable[[np.ndarray], StepResult]
    num_timesteps: Callable[[], int]
    last_obs: Callable[[], np.ndarray]
    end_episode: Callable[[], int]
    add_updates: Callable[[int], None]
    n_updates: Callable[[], int]
    set_exploration_rate: Callable[[float], None]
    record_rollout: Callable[[float], None]
    dump_logs: Callable[[], None]
