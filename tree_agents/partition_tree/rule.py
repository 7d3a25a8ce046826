"""When a leaf may split, and on which test: the growth rule shared by the regressor and the agent."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tree_agents.partition_tree.split import Split, best_split, check_criterion
from tree_agents.partition_tree.tree import PartitionTree


@dataclass(frozen=True)
class GrowthRule:
    """The limits and thresholds of tree growth; every argument is checked on creation.

    :param min_samples_split: examples a leaf (or leaf-action pair) must hold before a split is
        tried; the paper's is 20
    :param min_gain: a split is made only if it lowers the impurity by more than this
    :param criterion: ``"std"`` (paper) or ``"variance"`` (CART)
    :param min_samples_leaf: the fewest examples either child may receive
    :param max_leaves: the most leaves (states) the tree may grow; None for no limit
    :param max_depth: the deepest a leaf may be; None for no limit
    :param split_interval: new examples a group must gather between two split attempts; 1 tries
        on every example once ``min_samples_split`` are held (the paper's behaviour)
    """

    min_samples_split: int = 20
    min_gain: float = 0.0
    criterion: str = "std"
    min_samples_leaf: int = 1
    max_leaves: int | None = None
    max_depth: int | None = None
    split_interval: int = 1

    def __post_init__(self) -> None:
        if int(self.min_samples_split) != self.min_samples_split or self.min_samples_split < 2:
            raise ValueError(
                f"min_samples_split must be an integer >= 2 (a split needs two sides), got {self.min_samples_split}"
            )
        if not np.isfinite(self.min_gain) or self.min_gain < 0:
            raise ValueError(f"min_gain must be a finite number >= 0, got {self.min_gain}")
        check_criterion(self.criterion)
        if self.min_samples_leaf < 1 or 2 * self.min_samples_leaf > self.min_samples_split:
            raise ValueError(
                "min_samples_leaf must be >= 1 and at most min_samples_split / 2, "
                f"got {self.min_samples_leaf} with min_samples_split={self.min_samples_split}"
            )
        if self.max_leaves is not None and self.max_leaves < 1:
            raise ValueError(f"max_leaves must be >= 1 or None, got {self.max_leaves}")
        if self.max_depth is not None and self.max_depth < 0:
            raise ValueError(f"max_depth must be >= 0 or None, got {self.max_depth}")
        if self.split_interval < 1:
            raise ValueError(f"split_interval must be >= 1, got {self.split_interval}")

    def may_grow(self, tree: PartitionTree, leaf: int) -> bool:
        """Whether ``leaf`` is allowed to split at all (the leaf and depth limits).

        :param tree: the tree
        :param leaf: the leaf id
        """
        if self.max_leaves is not None and tree.n_leaves >= self.max_leaves:
            return False
        return self.max_depth is None or tree.leaf_depth(leaf) < self.max_depth

    def due(self, held: int, fresh: int) -> bool:
        """Whether a group holding ``held`` examples, ``fresh`` of them new, should try a split.

        :param held: examples the group holds
        :param fresh: examples added since its last attempt
        """
        return held >= self.min_samples_split and fresh >= self.split_interval

    def find(self, X: np.ndarray, y: np.ndarray) -> Split | None:
        """The best split of these examples if it gains more than ``min_gain``, else None.

        :param X: example inputs, shape (n, n_features)
        :param y: example targets, shape (n,)
        """
        if len(y) < self.min_samples_split:
            return None
        split = best_split(X, y, self.criterion, self.min_samples_leaf)
        if split is None or not split.gain > self.min_gain:
            return None
        return split
