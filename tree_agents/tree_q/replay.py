"""Dyna-style replay for PartitionTreeQ: recent transitions replayed through the current tree.

Each completed (n-step) transition is kept in a ring as (observation, action, partial return,
discount, bootstrap observation). After every env step a few of them are drawn at random and
updated again, their targets recomputed with the current tree and Q: a reward found once flows on
through the states that lead to it without waiting for those states to be visited again, and the
children of a split re-learn from the parent's recent history at once.
"""

from __future__ import annotations

import numpy as np


class TransitionReplay:
    """A ring of the most recent ``size`` transitions.

    :param n_features: the dimension of the (flattened) observation
    :param size: the most transitions kept
    """

    def __init__(self, n_features: int, size: int) -> None:
        if int(size) != size or size < 1:
            raise ValueError(f"replay_size must be an integer >= 1, got {size}")
        self.size = int(size)
        self.obs = np.zeros((self.size, n_features), dtype=np.float64)
        self.bootstrap_obs = np.zeros((self.size, n_features), dtype=np.float64)
        self.actions = np.zeros(self.size, dtype=np.int64)
        self.partial_returns = np.zeros(self.size, dtype=np.float64)
        self.discounts = np.zeros(self.size, dtype=np.float64)
        self.n_stored = 0
        self.next = 0

    def __len__(self) -> int:
        return self.n_stored

    def add(
        self, obs: np.ndarray, action: int, partial_return: float, discount: float, bootstrap_obs: np.ndarray | None
    ) -> None:
        """Keep one transition, overwriting the oldest once full.

        :param obs: the observation the action was taken in
        :param action: the action
        :param partial_return: the discounted rewards up to the bootstrap
        :param discount: the bootstrap's weight (0 if none)
        :param bootstrap_obs: the observation to bootstrap from (None if none)
        """
        i = self.next
        self.obs[i] = obs
        self.actions[i] = action
        self.partial_returns[i] = partial_return
        self.discounts[i] = discount if bootstrap_obs is not None else 0.0
        self.bootstrap_obs[i] = obs if bootstrap_obs is None else bootstrap_obs
        self.next = (i + 1) % self.size
        self.n_stored = min(self.n_stored + 1, self.size)

    def sample(self, n: int, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
        """``n`` transitions drawn uniformly with replacement.

        :param n: how many
        :param rng: the random generator
        :return: obs, actions, partial returns, discounts, bootstrap observations
        """
        idx = rng.integers(self.n_stored, size=n)
        return self.obs[idx], self.actions[idx], self.partial_returns[idx], self.discounts[idx], self.bootstrap_obs[idx]
