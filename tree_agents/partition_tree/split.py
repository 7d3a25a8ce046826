"""The split search: which input dimension and threshold best separate a leaf's examples.

The paper's rule (section 3.2) picks (d, t) minimising std({y | x_d < t}) + std({y | x_d >= t}).
``best_split`` evaluates every threshold of every dimension at once from sorted prefix sums,
O(n log n) per dimension; ``brute_force_split`` recounts each threshold, O(n^2) per dimension,
and exists as the reference the fast search is tested and benchmarked against.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

CRITERIA = ("std", "variance")


@dataclass(frozen=True)
class Split:
    """A candidate test ``x[feature] < threshold`` (left) for one leaf.

    :param feature: the input dimension tested
    :param threshold: left holds the examples with ``x[feature] < threshold``
    :param score: the children's impurity under the criterion (lower is better)
    :param parent_score: the leaf's own impurity under the same criterion
    :param n_left: how many of the examples go left
    """

    feature: int
    threshold: float
    score: float
    parent_score: float
    n_left: int

    @property
    def gain(self) -> float:
        """How much the split lowers the impurity (the quantity ``min_gain`` is compared with)."""
        return self.parent_score - self.score


def check_criterion(criterion: str) -> str:
    """Return ``criterion`` if it is known, else raise a ValueError naming the allowed values.

    :param criterion: ``"std"`` (the paper's sum of the two sides' standard deviations) or
        ``"variance"`` (CART's size-weighted variance)
    """
    if criterion not in CRITERIA:
        raise ValueError(f"criterion must be one of {CRITERIA}, got {criterion!r}")
    return criterion


def node_impurity(y: np.ndarray, criterion: str = "std") -> float:
    """The impurity of a set of targets before any split.

    :param y: targets, shape (n,)
    :param criterion: ``"std"`` or ``"variance"``
    """
    check_criterion(criterion)
    y = np.asarray(y, dtype=np.float64)
    if y.size == 0:
        return 0.0
    return float(np.std(y) if criterion == "std" else np.var(y))


def _as_examples(X: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    X = np.asarray(X, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if X.ndim != 2:
        raise ValueError(f"X must be 2-D (n_examples, n_features), got shape {X.shape}")
    if y.shape != (X.shape[0],):
        raise ValueError(f"y must have shape ({X.shape[0]},) to match X, got {y.shape}")
    return X, y


def _threshold_between(low: float, high: float) -> float:
    """A threshold t with low < t <= high, so ``low`` goes left and ``high`` right."""
    t = low + (high - low) / 2.0
    # Adjacent floats can round the midpoint down onto ``low``; then ``high`` itself separates them.
    return t if t > low else high


def best_split(
    X: np.ndarray, y: np.ndarray, criterion: str = "std", min_samples_leaf: int = 1
) -> Split | None:
    """The best axis-orthogonal split of the examples (X, y), or None if no valid split exists.

    Thresholds lie only between two distinct values of a dimension, so ties never straddle a
    test and a constant column offers no split.

    :param X: example inputs, shape (n, n_features)
    :param y: example targets, shape (n,)
    :param criterion: ``"std"`` (paper: std(left) + std(right)) or ``"variance"`` (CART: size-weighted
        variance of the two sides)
    :param min_samples_leaf: the fewest examples either side may hold
    :return: the split with the lowest score; ties go to the smallest left side, then the lowest feature
    """
    check_criterion(criterion)
    X, y = _as_examples(X, y)
    n, n_features = X.shape
    if n < 2 * max(1, min_samples_leaf) or n_features == 0:
        return None
    order = np.argsort(X, axis=0, kind="stable")
    xs = np.take_along_axis(X, order, axis=0)
    # Centring the targets first keeps the prefix sums of squares well conditioned when the
    # targets are large and their spread small (Q-values of a long-lived CartPole, say).
    yc = y - y.mean()
    ys = yc[order]
    s1 = np.cumsum(ys, axis=0)[:-1]
    s2 = np.cumsum(ys * ys, axis=0)[:-1]
    t1, t2 = yc.sum(), float(np.dot(yc, yc))
    n_left = np.arange(1, n, dtype=np.float64)[:, None]
    n_right = n - n_left
    var_left = s2 / n_left - (s1 / n_left) ** 2
    var_right = (t2 - s2) / n_right - ((t1 - s1) / n_right) ** 2
    # Prefix sums leave a rounding residue where the true variance is 0 (a pure side), and the
    # std criterion's square root would blow it up to ~1e-8: read anything that small as 0.
    tiny = 1e-12 * float(np.max(yc * yc))
    var_left[var_left <= tiny] = 0.0
    var_right[var_right <= tiny] = 0.0
    if criterion == "std":
        score = np.sqrt(var_left) + np.sqrt(var_right)
        parent = float(np.sqrt(max(t2 / n - (t1 / n) ** 2, 0.0)))
    else:
        score = (n_left * var_left + n_right * var_right) / n
        parent = float(max(t2 / n - (t1 / n) ** 2, 0.0))
    valid = xs[1:] > xs[:-1]
    sizes_ok = (n_left >= min_samples_leaf) & (n_right >= min_samples_leaf)
    score = np.where(valid & sizes_ok, score, np.inf)
    best = int(np.argmin(score))
    i, d = divmod(best, n_features)
    if not np.isfinite(score[i, d]):
        return None
    return Split(
        feature=d,
        threshold=_threshold_between(float(xs[i, d]), float(xs[i + 1, d])),
        score=float(score[i, d]),
        parent_score=parent,
        n_left=i + 1,
    )


def brute_force_split(
    X: np.ndarray, y: np.ndarray, criterion: str = "std", min_samples_leaf: int = 1
) -> Split | None:
    """The reference search: for every dimension and every threshold between distinct values,
    partition the examples and compute both sides' impurity from scratch. O(n^2) per dimension.

    :param X: example inputs, shape (n, n_features)
    :param y: example targets, shape (n,)
    :param criterion: ``"std"`` or ``"variance"``
    :param min_samples_leaf: the fewest examples either side may hold
    """
    check_criterion(criterion)
    X, y = _as_examples(X, y)
    n = X.shape[0]
    best: Split | None = None
    parent = node_impurity(y, criterion)
    for d in range(X.shape[1]):
        values = np.unique(X[:, d])
        for low, high in itertools.pairwise(values):
            t = _threshold_between(float(low), float(high))
            left = X[:, d] < t
            n_left = int(left.sum())
            if n_left < min_samples_leaf or n - n_left < min_samples_leaf:
                continue
            if criterion == "std":
                score = float(np.std(y[left]) + np.std(y[~left]))
            else:
                score = float((n_left * np.var(y[left]) + (n - n_left) * np.var(y[~left])) / n)
            if best is None or score < best.score:
                best = Split(d, t, score, parent, n_left)
    return best
