"""Online regression on a partition tree: the paper's tree as a function approximator (section 5.1.1)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tree_agents.partition_tree.buffers import ExampleBuffers
from tree_agents.partition_tree.rule import GrowthRule
from tree_agents.partition_tree.tree import PartitionTree


class PartitionTreeRegressor:
    """Predicts the mean target of the leaf an input falls in; leaves split as examples arrive.

    Each leaf keeps its most recent examples (at most ``buffer_size``). Once it holds
    ``min_samples_split`` of them it looks for the paper's best split of their targets and, if the
    split gains more than ``min_gain``, becomes a test whose two children share its examples.

    :param min_samples_split: examples a leaf must hold before it tries to split (paper: 20)
    :param min_gain: the least impurity reduction a split must bring
    :param criterion: ``"std"`` (paper: std(left) + std(right)) or ``"variance"`` (CART)
    :param min_samples_leaf: the fewest examples either child may receive
    :param max_leaves: the most leaves the tree may grow; None for no limit
    :param max_depth: the deepest a leaf may be; None for no limit
    :param buffer_size: examples kept per leaf (default ``5 * min_samples_split``)
    :param split_interval: new examples a leaf must receive between two split attempts
    """

    def __init__(
        self,
        min_samples_split: int = 20,
        min_gain: float = 0.0,
        criterion: str = "std",
        min_samples_leaf: int = 1,
        max_leaves: int | None = None,
        max_depth: int | None = None,
        buffer_size: int | None = None,
        split_interval: int = 1,
    ) -> None:
        self.rule = GrowthRule(
            min_samples_split=min_samples_split,
            min_gain=min_gain,
            criterion=criterion,
            min_samples_leaf=min_samples_leaf,
            max_leaves=max_leaves,
            max_depth=max_depth,
            split_interval=split_interval,
        )
        self.buffer_size = 5 * min_samples_split if buffer_size is None else int(buffer_size)
        if self.buffer_size < min_samples_split:
            raise ValueError(
                f"buffer_size must be >= min_samples_split ({min_samples_split}) or no leaf could "
                f"ever split, got {buffer_size}"
            )
        self.tree_: PartitionTree | None = None
        self._buffers: ExampleBuffers | None = None
        self._sum = np.zeros(1)
        self._count = np.zeros(1)

    @property
    def n_leaves(self) -> int:
        """The number of leaves (0 before any data)."""
        return 0 if self.tree_ is None else self.tree_.n_leaves

    def leaf_values(self) -> np.ndarray:
        """The prediction of every leaf, shape (n_leaves,)."""
        n = self.n_leaves
        return self._sum[:n] / np.maximum(self._count[:n], 1.0)

    def partial_fit(self, X: np.ndarray, y: np.ndarray) -> PartitionTreeRegressor:
        """Learn from a batch of examples, one at a time in order (as an online learner would).

        :param X: inputs, shape (n, n_features)
        :param y: targets, shape (n,)
        :return: self
        """
        X = np.asarray(X, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64).reshape(-1)
        if X.ndim != 2 or X.shape[0] != y.shape[0]:
            raise ValueError(f"X must be (n, n_features) with n = len(y) = {y.shape[0]}, got {X.shape}")
        if self.tree_ is None:
            self.tree_ = PartitionTree(X.shape[1])
            self._buffers = ExampleBuffers(X.shape[1], self.buffer_size)
        elif X.shape[1] != self.tree_.n_features:
            raise ValueError(f"X must have {self.tree_.n_features} features, got {X.shape[1]}")
        assert self._buffers is not None
        leaves = self.tree_.apply(X)
        for i in range(X.shape[0]):
            leaf = int(leaves[i])
            self._buffers.add(leaf, X[i], y[i])
            self._sum[leaf] += y[i]
            self._count[leaf] += 1
            if self._grow(leaf):
                # The partition changed: route the rest of the batch through the new tree.
                leaves[i + 1 :] = self.tree_.apply(X[i + 1 :])
        return self

    def predict(self, X: np.ndarray) -> np.ndarray:
        """The leaf mean for each input (0 before any data).

        :param X: inputs, shape (n, n_features)
        """
        X = np.asarray(X, dtype=np.float64)
        if self.tree_ is None:
            return np.zeros(X.shape[0] if X.ndim == 2 else 1)
        return self.leaf_values()[self.tree_.apply(X)]

    def export_text(self, feature_names: Sequence[str] | None = None, decimals: int = 3) -> str:
        """The learned partition as text, each leaf with its prediction.

        :param feature_names: one name per input dimension
        :param decimals: digits after the point
        """
        if self.tree_ is None:
            raise ValueError("export_text needs a fitted regressor: call partial_fit first")
        return self.tree_.export_text(feature_names, self.leaf_values(), decimals)

    def _grow(self, leaf: int) -> bool:
        """Split ``leaf`` (and then its children, as long as they qualify); True if anything split."""
        assert self.tree_ is not None and self._buffers is not None
        grew = False
        pending = [leaf]
        while pending:
            leaf = pending.pop()
            buffers = self._buffers
            due = self.rule.due(buffers.count(leaf), int(buffers.fresh[leaf]))
            if not (due and self.rule.may_grow(self.tree_, leaf)):
                continue
            buffers.fresh[leaf] = 0
            split = self.rule.find(*buffers.get(leaf))
            if split is None:
                continue
            # Oldest first, so each child's ring goes on overwriting its oldest example.
            X, y = buffers.get_ordered(leaf)
            go_left = X[:, split.feature] < split.threshold
            X_right, y_right = X[~go_left], y[~go_left]
            new = self.tree_.split(leaf, split.feature, split.threshold)
            buffers.replace(leaf, X[go_left], y[go_left])
            buffers.replace(new, X_right, y_right)
            self._reserve(new + 1)
            for child in (leaf, new):
                _, yc = buffers.get(child)
                self._sum[child], self._count[child] = yc.sum(), len(yc)
            pending += [leaf, new]
            grew = True
        return grew

    def _reserve(self, n: int) -> None:
        if n > self._sum.shape[0]:
            size = max(n, 2 * self._sum.shape[0])
            self._sum = np.concatenate([self._sum, np.zeros(size - self._sum.shape[0])])
            self._count = np.concatenate([self._count, np.zeros(size - self._count.shape[0])])
