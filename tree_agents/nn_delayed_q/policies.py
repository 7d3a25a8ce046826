"""NNDelayedQ's policy: the per-joint nets (a torch module, so they travel in the state_dict) and the
greedy choice of scales from the Q-table (a numpy array the algorithm owns and hands over)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy

from tree_agents.nn_delayed_q.delayed_q import decode_joint_actions
from tree_agents.nn_delayed_q.nets import JointNets
from tree_agents.nn_delayed_q.q_state import QStateEncoder


def greedy_preferring(q_rows: np.ndarray, preferred: int) -> np.ndarray:
    """
    The greedy action of every row; among tied maxima the ``preferred`` one, else the first.
    Deterministic, so that a saved and a loaded model act alike; preferring the unit scale makes
    a state the learner has not told apart yet behave exactly like the imitation nets.

    :param q_rows: shape (batch, n_actions)
    :param preferred: the action to take among tied maxima
    :return: shape (batch,)
    """
    best = q_rows == q_rows.max(axis=-1, keepdims=True)
    return np.where(best[:, preferred], preferred, np.argmax(best, axis=-1))


class NNDelayedQPolicy(BasePolicy):
    """
    :param observation_space: the ScaledControllerActions observation space (phase last)
    :param action_space: ``MultiDiscrete([n_scales] * n_joints)`` or ``Discrete(n_scales ** n_joints)``
    :param lr_schedule: unused (the nets have their own optimiser in phase 1); kept for SB3's signature
    :param joint_names: the joints the nets drive
    :param n_inputs: length of each net's input vector
    :param hidden_sizes: the nets' sigmoid layers (the paper: (9, 3))
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        lr_schedule: Any = None,
        joint_names: Sequence[str] = ("joint",),
        n_inputs: int = 9,
        hidden_sizes: Sequence[int] = (9, 3),
    ) -> None:
        super().__init__(observation_space, action_space)
        self.nets = JointNets(joint_names, n_inputs, hidden_sizes)
        self.coordinated = isinstance(action_space, spaces.Discrete)
        self.q_table: np.ndarray | None = None
        self.encoder: QStateEncoder | None = None
        self.unit_action = 0
        self.n_scales = 1

    def set_q(self, q_table: np.ndarray, encoder: QStateEncoder, unit_action: int, n_scales: int) -> None:
        """
        Hand the policy the algorithm's Q-table (shared, not copied: updates show at once).

        :param q_table: shape (n_states, n_heads, n_actions)
        :param encoder: observation -> discrete state
        :param unit_action: the action index of each head that means "scale 1.0 for every joint"
        :param n_scales: number of scales per joint
        """
        self.q_table = q_table
        self.encoder = encoder
        self.unit_action = int(unit_action)
        self.n_scales = int(n_scales)

    def greedy_action(self, observation: np.ndarray) -> np.ndarray:
        """
        :param observation: shape (batch, obs_dim)
        :return: the greedy action per env in the action space's layout
        """
        if self.q_table is None or self.encoder is None:
            raise RuntimeError("the policy has no Q-table yet: build it through NNDelayedQ")
        states = self.encoder.encode(np.asarray(observation))
        rows = self.q_table[states]  # (batch, n_heads, n_actions)
        picks = greedy_preferring(rows.reshape(-1, rows.shape[-1]), self.unit_action).reshape(rows.shape[:2])
        return picks[:, 0] if self.coordinated else picks

    def _predict(self, observation: th.Tensor, deterministic: bool = True) -> th.Tensor:
        # The Q-table is numpy: leave torch for the lookup, come back for SB3's predict().
        return th.as_tensor(self.greedy_action(observation.cpu().numpy()))

    def joint_scale_indices(self, actions: np.ndarray) -> np.ndarray:
        """
        :param actions: actions in the action space's layout, shape (batch,) or (batch, n_joints)
        :return: each joint's scale index, shape (batch, n_joints)
        """
        if self.coordinated:
            return decode_joint_actions(actions, len(self.nets.joint_names), self.n_scales)
        return np.asarray(actions, dtype=np.int64)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(joint_names=self.nets.joint_names, n_inputs=self.nets.n_inputs, hidden_sizes=self.nets.hidden_sizes)
        return data


MlpPolicy = NNDelayedQPolicy
