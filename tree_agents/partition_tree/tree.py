"""The partition tree: a binary tree of one-dimension threshold tests whose leaves are states.

Stored as flat arrays (one entry per node) so a batch of configurations descends the tree with a
few vectorised numpy operations per level, and so the whole tree pickles as a handful of arrays.
Leaves carry compact ids 0..n_leaves-1 (the rows of a Q-table): when a leaf splits, its left child
keeps the leaf's id and the right child takes the next free id, so no row is ever orphaned.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tree_agents.partition_tree.export import export_text as _export_text

_NO_NODE = -1
# Batches up to this size descend row by row in Python (see ``_apply_rows``).
_SMALL_BATCH = 8


class PartitionTree:
    """A growing binary partition of an ``n_features``-dimensional input space.

    Interior node k sends ``x`` left when ``x[feature[k]] < threshold[k]``, else right.

    :param n_features: the dimension of the inputs (configurations)
    :param capacity: nodes to allocate up front; the arrays double when full
    """

    def __init__(self, n_features: int, capacity: int = 64) -> None:
        if n_features < 1:
            raise ValueError(f"n_features must be >= 1, got {n_features}")
        if capacity < 1:
            raise ValueError(f"capacity must be >= 1, got {capacity}")
        self.n_features = int(n_features)
        self.feature = np.full(capacity, _NO_NODE, dtype=np.int64)
        self.threshold = np.zeros(capacity, dtype=np.float64)
        self.left = np.full(capacity, _NO_NODE, dtype=np.int64)
        self.right = np.full(capacity, _NO_NODE, dtype=np.int64)
        self.node_depth = np.zeros(capacity, dtype=np.int64)
        self.leaf_of_node = np.full(capacity, _NO_NODE, dtype=np.int64)
        self.node_of_leaf = np.full(capacity, _NO_NODE, dtype=np.int64)
        self.n_nodes = 1
        self.n_leaves = 1
        self.leaf_of_node[0] = 0
        self.node_of_leaf[0] = 0
        self._lists: tuple[list, list, list, list] | None = None

    @property
    def depth(self) -> int:
        """The depth of the deepest leaf (0 for a single root leaf)."""
        return int(self.node_depth[: self.n_nodes].max())

    def leaf_depth(self, leaf: int) -> int:
        """The depth of one leaf.

        :param leaf: a leaf id in [0, n_leaves)
        """
        return int(self.node_depth[self.node_of_leaf[leaf]])

    def apply(self, X: np.ndarray) -> np.ndarray:
        """The leaf (state) id of each row of X.

        :param X: configurations, shape (n, n_features) or (n_features,)
        :return: int64 leaf ids, shape (n,)
        """
        X = np.asarray(X)
        if X.ndim == 1:
            X = X[None, :]
        if X.ndim != 2 or X.shape[1] != self.n_features:
            raise ValueError(f"X must have shape (n, {self.n_features}), got {X.shape}")
        if X.shape[0] <= _SMALL_BATCH:
            return self._apply_rows(X)
        node = np.zeros(X.shape[0], dtype=np.int64)
        rows = np.arange(X.shape[0])
        # One pass per level: only the rows still at an interior node move on.
        while rows.size:
            at = node[rows]
            feat = self.feature[at]
            interior = feat >= 0
            if not interior.all():
                rows, at, feat = rows[interior], at[interior], feat[interior]
                if not rows.size:
                    break
            go_left = X[rows, feat] < self.threshold[at]
            node[rows] = np.where(go_left, self.left[at], self.right[at])
        return self.leaf_of_node[node]

    def _apply_rows(self, X: np.ndarray) -> np.ndarray:
        """Row-by-row descent in plain Python: for a handful of rows on a deep tree this beats the
        vectorised loop, whose fixed numpy cost is paid once per level."""
        if self._lists is None:
            n = self.n_nodes
            self._lists = (
                self.feature[:n].tolist(),
                self.threshold[:n].tolist(),
                self.left[:n].tolist(),
                self.right[:n].tolist(),
            )
        feature, threshold, left, right = self._lists
        leaves = np.empty(X.shape[0], dtype=np.int64)
        for i, row in enumerate(X.tolist()):
            node = 0
            f = feature[0]
            while f >= 0:
                node = left[node] if row[f] < threshold[node] else right[node]
                f = feature[node]
            leaves[i] = self.leaf_of_node[node]
        return leaves

    def __getstate__(self) -> dict:
        # The list mirror is a cache of the arrays: rebuilt on demand, never saved.
        state = self.__dict__.copy()
        state["_lists"] = None
        return state

    def split(self, leaf: int, feature: int, threshold: float) -> int:
        """Turn ``leaf`` into the test ``x[feature] < threshold``.

        :param leaf: the leaf id to split
        :param feature: the input dimension to test, in [0, n_features)
        :param threshold: the test's threshold
        :return: the id of the new leaf (the right child); the left child keeps ``leaf``
        """
        if not 0 <= leaf < self.n_leaves:
            raise ValueError(f"leaf must be in [0, {self.n_leaves}), got {leaf}")
        if not 0 <= feature < self.n_features:
            raise ValueError(f"feature must be in [0, {self.n_features}), got {feature}")
        self._reserve(self.n_nodes + 2)
        node = int(self.node_of_leaf[leaf])
        left, right = self.n_nodes, self.n_nodes + 1
        new_leaf = self.n_leaves
        self.feature[node] = feature
        self.threshold[node] = threshold
        self.left[node], self.right[node] = left, right
        self.leaf_of_node[node] = _NO_NODE
        for child, child_leaf in ((left, leaf), (right, new_leaf)):
            self.node_depth[child] = self.node_depth[node] + 1
            self.leaf_of_node[child] = child_leaf
            self.node_of_leaf[child_leaf] = child
        self.n_nodes += 2
        self.n_leaves += 1
        self._lists = None
        return new_leaf

    def export_text(
        self,
        feature_names: Sequence[str] | None = None,
        leaf_values: np.ndarray | None = None,
        decimals: int = 3,
    ) -> str:
        """The partition as indented text, in the manner of scikit-learn's ``export_text``.

        :param feature_names: one name per input dimension (default ``x[i]``)
        :param leaf_values: optional per-leaf values to print, shape (n_leaves,) or (n_leaves, k)
        :param decimals: digits after the point for thresholds and values
        """
        return _export_text(self, feature_names, leaf_values, decimals)

    def _reserve(self, n_nodes: int) -> None:
        capacity = self.feature.shape[0]
        if n_nodes <= capacity:
            return
        new_capacity = max(n_nodes, 2 * capacity)
        for name, fill in (
            ("feature", _NO_NODE),
            ("threshold", 0.0),
            ("left", _NO_NODE),
            ("right", _NO_NODE),
            ("node_depth", 0),
            ("leaf_of_node", _NO_NODE),
            ("node_of_leaf", _NO_NODE),
        ):
            old = getattr(self, name)
            grown = np.full(new_capacity, fill, dtype=old.dtype)
            grown[:capacity] = old
            setattr(self, name, grown)
