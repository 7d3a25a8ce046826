"""The greedy policy of a tree-partitioned Q-table, in SB3's BasePolicy shape.

It has no torch parameters: the tree and the table live on the algorithm as plain numpy
attributes (saved inside the model zip with the rest of its data), and the policy only reads them.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy

from tree_agents.tree_q.table import TreeQTable


class TreeQPolicy(BasePolicy):
    """argmax_a Q(leaf(obs), a), the lowest tied action winning (so it is deterministic).

    :param observation_space: a Box observation space (flattened for the tree)
    :param action_space: a Discrete action space
    :param table: the Q-table to act from; the algorithm attaches it after building the policy
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        table: TreeQTable | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(observation_space, action_space, **kwargs)
        self.table = table

    def _obs_batch(self, observation: np.ndarray) -> tuple[np.ndarray, bool]:
        obs = np.asarray(observation)
        vectorized = obs.ndim > len(self.observation_space.shape)
        return obs.reshape(-1, int(np.prod(self.observation_space.shape))), vectorized

    def predict(
        self,
        observation: np.ndarray | dict[str, np.ndarray],
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
        """The greedy action(s) for one observation or a batch, in numpy (no torch round trip).

        :param observation: one observation or a batch of them
        :param state: unused (no recurrence); returned as given
        :param episode_start: unused
        :param deterministic: unused here: the policy is greedy; exploration is the algorithm's
        :return: the actions and ``state``
        """
        if self.table is None:
            raise RuntimeError("TreeQPolicy has no table attached: build it through PartitionTreeQ")
        if isinstance(observation, tuple) and len(observation) == 2 and isinstance(observation[1], dict):
            raise ValueError(
                "observation is an (obs, info) tuple: pass the observation alone (Gymnasium's "
                "`obs, info = env.reset()`, or a VecEnv's `obs = vec_env.reset()`)"
            )
        obs, vectorized = self._obs_batch(observation)  # type: ignore[arg-type]
        actions = self.table.greedy(obs)
        return (actions if vectorized else actions[0]), state

    def _predict(self, observation: th.Tensor, deterministic: bool = False) -> th.Tensor:
        assert self.table is not None
        obs = observation.detach().cpu().numpy().reshape(observation.shape[0], -1)
        return th.as_tensor(self.table.greedy(obs))

    def forward(self, obs: th.Tensor, deterministic: bool = True) -> th.Tensor:
        """The greedy actions of a batch of observations, as a tensor.

        :param obs: shape (n, *observation_space.shape)
        :param deterministic: unused: the policy is greedy
        """
        return self._predict(obs, deterministic)


MlpPolicy = TreeQPolicy
