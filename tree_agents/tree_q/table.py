"""The tree-partitioned Q-table: states are the tree's leaves, and leaves split on their examples.

This holds everything PartitionTreeQ learns (the tree, Q[leaf, action], the example buffers) and
nothing of SB3, so it pickles as plain arrays inside the model zip and can be tested on its own.
"""

from __future__ import annotations

import numpy as np

from tree_agents.common import greedy_actions
from tree_agents.partition_tree.buffers import ExampleBuffers
from tree_agents.partition_tree.rule import GrowthRule
from tree_agents.partition_tree.split import Split
from tree_agents.partition_tree.tree import PartitionTree


class TreeQTable:
    """Q-values over the leaves of a partition tree, with per-(leaf, action) example buffers.

    :param n_features: the dimension of the (flattened) observation
    :param n_actions: the number of discrete actions
    :param rule: when and how leaves split
    :param buffer_size: examples kept per (leaf, action) pair
    :param inherit_q: on a split, the children start from the parent's Q-values re-estimated from
        the examples on their side, and keep those examples (True); or start from ``q_init`` with
        no examples, the old partition's knowledge thrown away (False, the paper's)
    :param q_init: the Q-value of a fresh leaf
    """

    def __init__(
        self,
        n_features: int,
        n_actions: int,
        rule: GrowthRule,
        buffer_size: int,
        inherit_q: bool = True,
        q_init: float = 0.0,
    ) -> None:
        if n_actions < 1:
            raise ValueError(f"n_actions must be >= 1, got {n_actions}")
        if buffer_size < rule.min_samples_split:
            raise ValueError(
                f"buffer_size must be >= min_samples_split ({rule.min_samples_split}) or no leaf "
                f"could ever split, got {buffer_size}"
            )
        self.n_actions = int(n_actions)
        self.rule = rule
        self.inherit_q = bool(inherit_q)
        self.q_init = float(q_init)
        self.tree = PartitionTree(n_features)
        self.q = np.full((16, self.n_actions), self.q_init, dtype=np.float64)
        self.buffers = ExampleBuffers(n_features, buffer_size, capacity=16 * self.n_actions)
        self.n_splits = 0

    @property
    def n_leaves(self) -> int:
        """The number of states."""
        return self.tree.n_leaves

    def q_values(self, obs: np.ndarray) -> np.ndarray:
        """Q-rows of a batch of observations.

        :param obs: shape (n, n_features)
        :return: shape (n, n_actions)
        """
        return self.q[self.tree.apply(obs)]

    def values(self, obs: np.ndarray) -> np.ndarray:
        """max_a Q(leaf(obs), a) for a batch of observations.

        :param obs: shape (n, n_features)
        """
        return self.q_values(obs).max(axis=1)

    def greedy(self, obs: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        """The argmax action of each observation.

        :param obs: shape (n, n_features)
        :param rng: breaks ties at random when given; without it the lowest tied action wins
            (deterministic, as ``predict(deterministic=True)`` must be). Random ties matter in
            training: with a zero table, plain argmax would always pick action 0.
        """
        q = self.q_values(obs)
        return q.argmax(axis=1) if rng is None else greedy_actions(q, rng)

    def update(self, obs: np.ndarray, action: int, target: float, alpha: float) -> float:
        """One Q-learning step toward ``target`` and one stored example; may split the leaf.

        :param obs: one observation, shape (n_features,)
        :param action: the action taken
        :param target: the (n-step) return target
        :param alpha: the learning rate
        :return: the TD error before the update
        """
        leaf = int(self.tree.apply(obs)[0])
        td_error = target - self.q[leaf, action]
        self.q[leaf, action] += alpha * td_error
        group = leaf * self.n_actions + action
        self.buffers.add(group, obs, target)
        if self.rule.due(self.buffers.count(group), int(self.buffers.fresh[group])) and self.rule.may_grow(
            self.tree, leaf
        ):
            self.buffers.fresh[group] = 0
            split = self.rule.find(*self.buffers.get(group))
            if split is not None:
                self.split_leaf(leaf, split)
        return float(td_error)

    def split_leaf(self, leaf: int, split: Split) -> int:
        """Split ``leaf`` by ``split`` and give its children their starting Q-values and examples.

        :param leaf: the leaf to split
        :param split: the test to install
        :return: the new leaf's id (the left child keeps ``leaf``)
        """
        parent_q = self.q[leaf].copy()
        new = self.tree.split(leaf, split.feature, split.threshold)
        self._reserve(new + 1)
        for action in range(self.n_actions):
            g_left, g_right = leaf * self.n_actions + action, new * self.n_actions + action
            if not self.inherit_q:
                self.buffers.clear(g_left)
                continue
            X, y = self.buffers.get(g_left)
            go_left = X[:, split.feature] < split.threshold
            X_r, y_r = X[~go_left].copy(), y[~go_left].copy()
            self.buffers.replace(g_left, X[go_left], y[go_left])
            self.buffers.replace(g_right, X_r, y_r)
            # A side's mean target is what Q-learning would have averaged toward there; a side
            # with no example of this action keeps the parent's value.
            for child, g in ((leaf, g_left), (new, g_right)):
                _, y_side = self.buffers.get(g)
                self.q[child, action] = y_side.mean() if len(y_side) else parent_q[action]
        if not self.inherit_q:
            self.q[leaf] = self.q_init
            self.q[new] = self.q_init
        self.n_splits += 1
        return new

    def export_text(self, feature_names: list[str] | None = None, decimals: int = 3) -> str:
        """The learned states as text, each leaf with its Q-row.

        :param feature_names: one name per observation dimension
        :param decimals: digits after the point
        """
        return self.tree.export_text(feature_names, self.q[: self.n_leaves], decimals)

    def _reserve(self, n_leaves: int) -> None:
        if n_leaves > self.q.shape[0]:
            grown = np.full((max(n_leaves, 2 * self.q.shape[0]), self.n_actions), self.q_init)
            grown[: self.q.shape[0]] = self.q
            self.q = grown
        self.buffers.reserve(n_leaves * self.n_actions)
