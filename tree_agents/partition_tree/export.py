"""Readable text of a partition tree, laid out like scikit-learn's ``export_text``.

This module reads a tree through the arrays it stores (the ``TreeArrays`` protocol) and imports
nothing of ``tree.py``, so ``PartitionTree.export_text`` can call it without an import circle.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np


class TreeArrays(Protocol):
    """What ``export_text`` reads of a tree: its size and its flat node arrays."""

    n_features: int
    n_leaves: int
    feature: np.ndarray
    threshold: np.ndarray
    left: np.ndarray
    right: np.ndarray
    leaf_of_node: np.ndarray


def _format_value(value: np.ndarray | float, decimals: int) -> str:
    arr = np.atleast_1d(np.asarray(value, dtype=np.float64))
    body = ", ".join(f"{v:.{decimals}f}" for v in arr)
    return body if arr.size == 1 else f"[{body}]"


def export_text(
    tree: TreeArrays,
    feature_names: Sequence[str] | None = None,
    leaf_values: np.ndarray | None = None,
    decimals: int = 3,
) -> str:
    """One line per test and per leaf, children indented under their test.

    :param tree: the tree to describe (a ``PartitionTree`` or anything with its arrays)
    :param feature_names: one name per input dimension (default ``x[i]``)
    :param leaf_values: optional per-leaf values, shape (n_leaves,) or (n_leaves, k)
    :param decimals: digits after the point for thresholds and values
    """
    if feature_names is None:
        names = [f"x[{i}]" for i in range(tree.n_features)]
    else:
        names = [str(n) for n in feature_names]
        if len(names) != tree.n_features:
            raise ValueError(f"feature_names must hold {tree.n_features} names, got {len(names)}")
    if leaf_values is not None:
        leaf_values = np.asarray(leaf_values)
        if leaf_values.shape[0] < tree.n_leaves:
            raise ValueError(f"leaf_values must have {tree.n_leaves} rows, got {leaf_values.shape[0]}")
    lines: list[str] = []
    # An explicit stack instead of recursion: deep trees must not hit Python's recursion limit.
    stack: list[tuple[int, int, str]] = [(0, 0, "")]
    while stack:
        node, depth, prefix = stack.pop()
        indent = "|   " * depth + "|--- "
        feat = int(tree.feature[node])
        if prefix:
            lines.append(indent + prefix)
            depth += 1
            indent = "|   " * depth + "|--- "
        if feat < 0:
            leaf = int(tree.leaf_of_node[node])
            text = f"state {leaf}"
            if leaf_values is not None:
                text += f": {_format_value(leaf_values[leaf], decimals)}"
            lines.append(indent + text)
            continue
        t = f"{tree.threshold[node]:.{decimals}f}"
        # Pushed right first so the left branch prints first.
        stack.append((int(tree.right[node]), depth, f"{names[feat]} >= {t}"))
        stack.append((int(tree.left[node]), depth, f"{names[feat]} <  {t}"))
    return "\n".join(lines) + "\n"
