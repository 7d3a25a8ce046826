"""The arguments of the fixed controllers' ``predict()``: one observation or a batch, as SB3 passes, and the states."""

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


def start_states(state, episode_start, shape: tuple[int, ...], dtype: type = np.float64) -> np.ndarray:
    """The per-env states a ``predict`` call starts from (a fresh float array): zeros where ``state`` is None, and
    rows restarted at 0 where ``episode_start`` is True.

    :param state: the states the previous call returned, or None
    :param episode_start: per env, True where an episode begins, or None
    :param shape: ``(n_envs,)`` or ``(n_envs, rows)``
    :param dtype: the states' type
    """
    n = shape[0]
    states = np.zeros(shape, dtype=dtype) if state is None else np.array(state, dtype=dtype).reshape(shape)
    if episode_start is not None:
        states[np.asarray(episode_start, dtype=bool).reshape(n)] = 0.0
    return states


class FixedPolicy:
    """SB3's ``predict`` for a fixed controller: one observation or a batch in, actions and per-env states out.

    A subclass sets ``_n_obs`` (the env's observation size) and ``_state_shape`` (the rows of one env's state,
    ``()`` for a number), implements ``_act_batch``, and may keep a state of its own for calls that pass none
    (``_kept_state``, ``_keep``): a plain loop that never hands the state back still walks.
    """

    _n_obs: int
    _state_shape: tuple[int, ...] = ()
    _state_dtype: type = np.float64

    def predict(
        self,
        observation: np.ndarray,
        state: np.ndarray | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The next action for one observation ``(obs_dim,)`` or a batch ``(n_envs, obs_dim)``.

        :param observation: the env's observation(s)
        :param state: the states the previous call returned; None: a new episode, or the state the controller
            kept from its last call without one (see the controller)
        :param episode_start: per env, True where an episode begins (its state restarts)
        :param deterministic: unused (the controller is deterministic)
        :return: actions (the batch's shape, or one action for one observation) and the next states
        """
        batch, single = observation_batch(observation, self._n_obs)
        n = batch.shape[0]
        kept = self._kept_state(n, episode_start) if state is None else state
        states = start_states(kept, episode_start, (n, *self._state_shape), self._state_dtype)
        actions, new_states = self._act_batch(batch, states)
        if state is None:
            self._keep(new_states, episode_start)
        return (actions[0] if single else actions), new_states

    def _act_batch(self, batch: np.ndarray, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def _kept_state(self, n: int, episode_start: np.ndarray | None) -> np.ndarray | None:
        """The state to start from when the caller passes none (None: zeros)."""
        return None

    def _keep(self, new_states: np.ndarray, episode_start: np.ndarray | None) -> None:
        """Remember ``new_states`` after a call that passed no state (default: nothing is kept)."""
