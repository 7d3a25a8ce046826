"""Watkins's Q(lambda) over the tree's leaves: eligibility traces, one per env of a VecEnv.

A trace holds the recent (observation, action) pairs of an env's episode; each one-step TD error
of that env also updates the pairs before it, the k-th most recent by ``(gamma lambda)^k``. The
observations are kept rather than their leaves, so a pair still credits the right state after its
leaf splits. Watkins's cut: the TD error of an exploratory (non-greedy) action says nothing of the
greedy policy's return from the earlier pairs, so the trace is emptied before it is applied; it is
also emptied at an episode's end. A trace
keeps at most the pairs whose weight is above ``min_weight``.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np


class EligibilityTraces:
    """Per-env traces of (observation, action) pairs.

    :param n_envs: the number of envs
    :param gamma: the discount factor
    :param trace_lambda: lambda in (0, 1]
    :param min_weight: pairs whose weight would fall below this are dropped
    """

    def __init__(self, n_envs: int, gamma: float, trace_lambda: float, min_weight: float = 0.01) -> None:
        self.decay = float(gamma) * float(trace_lambda)
        length = 1 if self.decay <= 0 else max(1, math.ceil(math.log(min_weight) / math.log(self.decay)))
        self.length = length if self.decay < 1 else 200
        self.traces: list[deque[tuple[np.ndarray, int]]] = [deque(maxlen=self.length) for _ in range(n_envs)]
        self.weights = self.decay ** np.arange(1, self.length + 1)

    def __len__(self) -> int:
        return len(self.traces)

    def pairs(self, env: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The env's earlier pairs, most recent first, with their weights.

        :param env: the env index
        :return: observations (k, n_features), actions (k,), weights (k,)
        """
        trace = self.traces[env]
        if not trace:
            return np.zeros((0, 0)), np.zeros(0, dtype=np.int64), np.zeros(0)
        obs = np.stack([o for o, _ in reversed(trace)])
        actions = np.fromiter((a for _, a in reversed(trace)), dtype=np.int64, count=len(trace))
        return obs, actions, self.weights[: len(trace)]

    def push(self, env: int, obs: np.ndarray, action: int) -> None:
        """Add the pair just updated (the caller cuts the trace, with :meth:`clear`, before
        crediting it with the TD error of an exploratory action).

        :param env: the env index
        :param obs: the observation
        :param action: the action taken
        """
        self.traces[env].append((np.array(obs, dtype=np.float64), int(action)))

    def clear(self, env: int | None = None) -> None:
        """Empty one env's trace (an episode ended) or all of them.

        :param env: the env index, or None for all
        """
        for i in range(len(self.traces)) if env is None else (env,):
            self.traces[i].clear()
