"""Epsilon-greedy exploration over Q-rows, ties broken at random, and its linear schedule."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.utils import LinearSchedule


def greedy_actions(q_rows: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """The greedy action of every row, ties broken at random: a fresh, all-zero table then explores
    every action instead of always taking the first.

    :param q_rows: Q-values, shape (..., n_actions)
    :param rng: source of the tie-breaking noise
    :return: int64 array of shape (...)
    """
    best = q_rows == q_rows.max(axis=-1, keepdims=True)
    # Among the tied maxima, the one with the largest uniform draw wins: a uniform pick.
    return np.argmax(np.where(best, rng.random(q_rows.shape), -1.0), axis=-1)


def epsilon_greedy_actions(q_rows: np.ndarray, epsilon: float, rng: np.random.Generator) -> np.ndarray:
    """Greedy actions, each replaced by a uniform random action with probability ``epsilon``.

    :param q_rows: Q-values, shape (..., n_actions)
    :param epsilon: exploration probability in [0, 1]
    :param rng: random generator
    :return: int64 array of shape (...)
    """
    actions = greedy_actions(q_rows, rng)
    explore = rng.random(actions.shape) < epsilon
    random_actions = rng.integers(0, q_rows.shape[-1], size=actions.shape)
    return np.where(explore, random_actions, actions)


def exploration_schedule(initial_eps: float, final_eps: float, fraction: float) -> LinearSchedule:
    """Epsilon as a function of SB3's remaining progress: linear from ``initial_eps`` to
    ``final_eps`` over the first ``fraction`` of training, then constant.

    :param initial_eps: epsilon at the start
    :param final_eps: epsilon after the decay
    :param fraction: the share of training the decay takes; 0 means no decay (``final_eps``
        throughout), which SB3's LinearSchedule cannot express (it would divide by 0)
    """
    if fraction == 0:
        return LinearSchedule(final_eps, final_eps, 1.0)
    return LinearSchedule(initial_eps, final_eps, fraction)
