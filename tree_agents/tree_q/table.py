"""The tree-partitioned Q-table: states are the tree's leaves, and leaves split on their examples.

This holds everything PartitionTreeQ learns (the tree, Q[leaf, action], the example buffers) and
nothing of SB3, so it pickles as plain arrays inside the model zip and can be tested on its own.
"""

from __future__ import annotations

from collections.abc import Sequence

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
    :param q_init: the Q-value of a fresh leaf: one number, or one per action
    :param split_prior: with ``inherit_q``, a child's value for an action is the mean target of
        its n examples on that side shrunk toward the parent's value as toward a prior worth this
        many examples, ``(n * mean + split_prior * parent) / (n + split_prior)``; and a side with
        fewer than ``rule.min_samples_leaf`` examples of an action keeps the parent's value. 0 is
        the plain mean.
    :param refresh_targets: store each example's return parts (partial return, discount,
        bootstrap observation) and recompute its target with the current Q before it values a split;
        without it a target keeps the bootstrap value of the time it was stored
    """

    def __init__(
        self,
        n_features: int,
        n_actions: int,
        rule: GrowthRule,
        buffer_size: int,
        inherit_q: bool = True,
        q_init: float | Sequence[float] = 0.0,
        split_prior: float = 0.0,
        refresh_targets: bool = False,
    ) -> None:
        if n_actions < 1:
            raise ValueError(f"n_actions must be >= 1, got {n_actions}")
        if buffer_size < rule.min_samples_split:
            raise ValueError(
                f"buffer_size must be >= min_samples_split ({rule.min_samples_split}) or no leaf "
                f"could ever split, got {buffer_size}"
            )
        if not np.isfinite(split_prior) or split_prior < 0:
            raise ValueError(f"split_prior must be a finite number >= 0, got {split_prior}")
        self.n_actions = int(n_actions)
        self.n_features = int(n_features)
        self.rule = rule
        self.inherit_q = bool(inherit_q)
        # A row broadcast over the actions (np.full and row assignment take it as they take a number).
        self.q_init = np.broadcast_to(np.asarray(q_init, dtype=np.float64), (int(n_actions),)).copy()
        self.split_prior = float(split_prior)
        self.refresh_targets = bool(refresh_targets)
        self.tree = PartitionTree(n_features)
        self.q = np.full((16, self.n_actions), self.q_init, dtype=np.float64)
        self.buffers = ExampleBuffers(n_features, buffer_size, capacity=16 * self.n_actions)
        # In lockstep with ``buffers``: per example [bootstrap observation, partial return, discount].
        self.returns = (
            ExampleBuffers(n_features + 2, buffer_size, capacity=16 * self.n_actions) if self.refresh_targets else None
        )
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

    def update(
        self,
        obs: np.ndarray,
        action: int,
        target: float,
        alpha: float,
        partial_return: float = 0.0,
        discount: float = 0.0,
        bootstrap_obs: np.ndarray | None = None,
    ) -> float:
        """One Q-learning step toward ``target`` and one stored example; may split the leaf.

        :param obs: one observation, shape (n_features,)
        :param action: the action taken
        :param target: the (n-step) return target
        :param alpha: the learning rate
        :param partial_return: the target's discounted rewards (kept for ``refresh_targets``)
        :param discount: the weight of its bootstrap value (0 if none)
        :param bootstrap_obs: the observation it bootstraps from (None if none)
        :return: the TD error before the update
        """
        leaf = int(self.tree.apply(obs)[0])
        td_error = target - self.q[leaf, action]
        self.q[leaf, action] += alpha * td_error
        group = leaf * self.n_actions + action
        self.buffers.add(group, obs, target)
        if self.returns is not None:
            boot = obs if bootstrap_obs is None else bootstrap_obs
            self.returns.add(group, np.concatenate([np.asarray(boot).reshape(-1), [partial_return, discount]]), 0.0)
        if self.rule.due(self.buffers.count(group), int(self.buffers.fresh[group])) and self.rule.may_grow(
            self.tree, leaf
        ):
            self.buffers.fresh[group] = 0
            self._refresh(group)
            split = self.rule.find(*self.buffers.get(group))
            if split is not None:
                self.split_leaf(leaf, split)
        return float(td_error)

    def update_batch(self, obs: np.ndarray, actions: np.ndarray, targets: np.ndarray, alpha: float) -> np.ndarray:
        """Q-learning steps for a batch (replayed transitions): no examples stored, no splits.

        k rows of the batch on the same (leaf, action) move it as k sequential steps toward their
        mean target would, by ``1 - (1 - alpha)^k`` of the way: summing k steps of ``alpha`` instead
        would overshoot once ``k * alpha > 1`` (a young tree, where most rows share a leaf).

        :param obs: shape (n, n_features)
        :param actions: shape (n,)
        :param targets: shape (n,)
        :param alpha: the learning rate
        :return: the TD errors before the update
        """
        leaves = self.tree.apply(obs)
        td = targets - self.q[leaves, actions]
        cells, inverse, counts = np.unique(leaves * self.n_actions + actions, return_inverse=True, return_counts=True)
        mean_td = np.bincount(inverse, weights=td, minlength=len(cells)) / counts
        step = 1.0 - (1.0 - alpha) ** counts
        flat = self.q.reshape(-1)  # a view: q is C-contiguous (n_leaves, n_actions)
        flat[cells] += step * mean_td
        return td

    def _refresh(self, group: int) -> None:
        """Recompute the group's stored targets with the current Q (``refresh_targets`` only)."""
        if self.returns is None or self.buffers.count(group) == 0:
            return
        parts, _ = self.returns.get(group)
        boot, partial, discount = parts[:, : self.n_features], parts[:, -2], parts[:, -1]
        self.buffers.set_targets(group, partial + discount * self.values(boot))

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
                self._clear(g_left)
                continue
            self._refresh(g_left)
            # Oldest first, so each child's ring goes on overwriting its oldest example.
            X, y = self.buffers.get_ordered(g_left)
            go_left = X[:, split.feature] < split.threshold
            self.buffers.replace(g_left, X[go_left], y[go_left])
            self.buffers.replace(g_right, X[~go_left], y[~go_left])
            if self.returns is not None:
                parts, zeros = self.returns.get_ordered(g_left)
                self.returns.replace(g_left, parts[go_left], zeros[go_left])
                self.returns.replace(g_right, parts[~go_left], zeros[~go_left])
            for child, side in ((leaf, go_left), (new, ~go_left)):
                self.q[child, action] = self._child_value(y[side], parent_q[action])
        if not self.inherit_q:
            self.q[leaf] = self.q_init
            self.q[new] = self.q_init
        self.n_splits += 1
        return new

    def _child_value(self, y_side: np.ndarray, parent: float) -> float:
        """A child's starting value for one action from its side's targets (see ``split_prior``)."""
        n = len(y_side)
        # Too few examples say little about the side (one outlier is not a value): keep the parent's.
        if n == 0 or n < self.rule.min_samples_leaf:
            return parent
        return float((y_side.sum() + self.split_prior * parent) / (n + self.split_prior))

    def _clear(self, group: int) -> None:
        self.buffers.clear(group)
        if self.returns is not None:
            self.returns.clear(group)

    def export_text(self, feature_names: list[str] | None = None, decimals: int = 3) -> str:
        """The learned states as text, each leaf with its Q-row.

        :param feature_names: one name per observation dimension
        :param decimals: digits after the point
        """
        return self.tree.export_text(feature_names, self.q[: self.n_leaves], decimals)

    def __setstate__(self, state: dict) -> None:
        # Tables saved before split_prior / refresh_targets existed: the old behaviour.
        state.setdefault("split_prior", 0.0)
        state.setdefault("refresh_targets", False)
        state.setdefault("returns", None)
        state.setdefault("n_features", state["tree"].n_features)
        q_init = np.asarray(state.get("q_init", 0.0), dtype=np.float64)
        state["q_init"] = np.broadcast_to(q_init, (state["n_actions"],)).copy()  # old tables: one number
        self.__dict__.update(state)

    def _reserve(self, n_leaves: int) -> None:
        if n_leaves > self.q.shape[0]:
            grown = np.full((max(n_leaves, 2 * self.q.shape[0]), self.n_actions), self.q_init)
            grown[: self.q.shape[0]] = self.q
            self.q = grown
        self.buffers.reserve(n_leaves * self.n_actions)
        if self.returns is not None:
            self.returns.reserve(n_leaves * self.n_actions)
