"""The aggregated data set of DAgger: every state visited in every round, labelled with the teacher's action."""

from __future__ import annotations

import numpy as np


class LabelledStates:
    """Observations and the teacher's actions, grown round by round (amortised doubling, no copy per step).

    :param obs_dim: observation size (flattened)
    :param act_dim: action size (flattened)
    """

    def __init__(self, obs_dim: int, act_dim: int) -> None:
        self._obs = np.empty((0, obs_dim), dtype=np.float32)
        self._act = np.empty((0, act_dim), dtype=np.float32)
        self._n = 0

    def __len__(self) -> int:
        return self._n

    def add(self, observations: np.ndarray, actions: np.ndarray) -> None:
        """Append a batch (n, obs_dim) with its labels (n, act_dim)."""
        obs = np.asarray(observations, dtype=np.float32).reshape(len(observations), -1)
        act = np.asarray(actions, dtype=np.float32).reshape(len(actions), -1)
        if len(obs) != len(act):
            raise ValueError(f"observations and actions differ in length: {len(obs)} vs {len(act)}")
        need = self._n + len(obs)
        if need > len(self._obs):
            size = max(need, 2 * len(self._obs), 1024)
            self._obs = np.resize(self._obs, (size, self._obs.shape[1]))
            self._act = np.resize(self._act, (size, self._act.shape[1]))
        self._obs[self._n : need] = obs
        self._act[self._n : need] = act
        self._n = need

    @property
    def observations(self) -> np.ndarray:
        return self._obs[: self._n]

    @property
    def actions(self) -> np.ndarray:
        return self._act[: self._n]
