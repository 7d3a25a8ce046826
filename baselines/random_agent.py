"""RandomAgent: uniform random actions with SB3's ``predict`` interface (the paper's random actor)."""

from __future__ import annotations

import copy
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv


class RandomAgent:
    """Samples every action uniformly from the env's action space (Box, Discrete or MultiDiscrete).

    :param env: the env it acts in (a gymnasium Env, wrapped or not, or a VecEnv)
    :param seed: seed of its own copy of the action space, for repeatable runs
    """

    def __init__(self, env: gym.Env | VecEnv, seed: int | None = None) -> None:
        if not isinstance(env, (gym.Env, VecEnv)):
            raise ValueError(f"env must be a gymnasium Env or an SB3 VecEnv, got {type(env).__name__}")
        # Its own copy, so sampling does not move the env's space's generator.
        self.action_space: gym.Space = copy.deepcopy(env.action_space)
        self.action_space.seed(seed)
        self._obs_shape = env.observation_space.shape

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]:
        """A random action for one observation, or one per row of a batch.

        :param observation: one observation or a batch ``(n_envs, *obs_shape)``
        :param state: passed through (the agent has none)
        :param episode_start: unused
        :param deterministic: unused: a random actor is random either way
        :return: the action(s) and ``state``
        """
        obs = np.asarray(observation)
        if obs.shape == self._obs_shape:
            return np.asarray(self.action_space.sample()), state
        n = obs.shape[0]
        return np.stack([np.asarray(self.action_space.sample()) for _ in range(n)]), state
