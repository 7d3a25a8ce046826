"""The observation argument of the fixed controllers' ``predict()``: one observation or a batch, as SB3 passes."""

from __future__ import annotations

import numpy as np


def observation_batch(observation, n_obs: int) -> tuple[np.ndarray, bool]:
    """The observations as a float batch ``(n_envs, n_obs)``, and whether a single one was given.

    :param observation: one observation ``(n_obs,)`` or a batch ``(n_envs, n_obs)``
    :param n_obs: the env's observation size
    :raises ValueError: for any other shape, naming the allowed ones
    """
    obs = np.asarray(observation, dtype=np.float64)
    single = obs.ndim == 1
    batch = obs.reshape(1, -1) if single else obs
    if batch.ndim != 2 or batch.shape[1] != n_obs:
        raise ValueError(f"observation must have shape ({n_obs},) or (n_envs, {n_obs}), got {obs.shape}")
    return batch, single
