"""The partition tree: the split search against brute force, the tree's arrays, the regressor."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from tree_agents.partition_tree import (
    ExampleBuffers,
    PartitionTree,
    PartitionTreeRegressor,
    best_split,
    brute_force_split,
)


def _random_examples(rng: np.random.Generator, kind: str) -> tuple[np.ndarray, np.ndarray]:
    n, d = int(rng.integers(2, 40)), int(rng.integers(1, 5))
    if kind == "ties":
        X = rng.integers(0, 3, (n, d)).astype(float)  # many equal values per column
        y = rng.integers(0, 3, n).astype(float)  # many equal scores
    elif kind == "constant":
        X = rng.normal(size=(n, d))
        X[:, 0] = 1.5  # a constant column offers no threshold
        y = rng.normal(size=n)
    else:
        X = rng.normal(size=(n, d))
        y = 1e4 + 100 * rng.normal(size=n)  # large mean, small spread: prefix-sum cancellation
    return X, y


@pytest.mark.parametrize("criterion", ["std", "variance"])
@pytest.mark.parametrize("kind", ["continuous", "ties", "constant"])
@pytest.mark.parametrize("min_samples_leaf", [1, 3])
def test_split_matches_brute_force(criterion: str, kind: str, min_samples_leaf: int) -> None:
    rng = np.random.default_rng(hash((criterion, kind, min_samples_leaf)) % 2**32)
    for _ in range(60):
        X, y = _random_examples(rng, kind)
        fast = best_split(X, y, criterion, min_samples_leaf)
        slow = brute_force_split(X, y, criterion, min_samples_leaf)
        assert (fast is None) == (slow is None)
        if fast is None:
            continue
        scale = max(1.0, abs(slow.score))
        assert fast.score == pytest.approx(slow.score, abs=1e-7 * scale)
        assert fast.parent_score == pytest.approx(slow.parent_score, abs=1e-7 * max(1.0, slow.parent_score))
        # The fast search's test, recounted from scratch, really scores what it claims.
        left = X[:, fast.feature] < fast.threshold
        assert left.sum() == fast.n_left
        assert min_samples_leaf <= left.sum() <= len(y) - min_samples_leaf
        if criterion == "std":
            recount = np.std(y[left]) + np.std(y[~left])
        else:
            recount = (left.sum() * np.var(y[left]) + (~left).sum() * np.var(y[~left])) / len(y)
        assert recount == pytest.approx(fast.score, abs=1e-7 * scale)
        assert kind != "constant" or fast.feature != 0


def test_split_finds_the_step_and_not_a_constant_column() -> None:
    rng = np.random.default_rng(0)
    X = np.column_stack([np.full(200, 3.0), rng.uniform(-1, 1, 200), rng.uniform(-1, 1, 200)])
    y = np.where(X[:, 2] < 0.25, -1.0, 2.0)
    split = best_split(X, y)
    assert split is not None and split.feature == 2
    assert split.score == pytest.approx(0.0)
    assert -1 < split.threshold < 1
    assert np.all((X[:, 2] < split.threshold) == (X[:, 2] < 0.25))


def test_no_split_when_every_column_is_constant() -> None:
    X = np.ones((30, 3))
    assert best_split(X, np.arange(30.0)) is None
    assert brute_force_split(X, np.arange(30.0)) is None


def test_split_rejects_unknown_criterion_and_bad_shapes() -> None:
    with pytest.raises(ValueError, match="criterion"):
        best_split(np.zeros((4, 1)), np.zeros(4), criterion="gini")
    with pytest.raises(ValueError, match="y must have shape"):
        best_split(np.zeros((4, 1)), np.zeros(5))


def test_tree_apply_routes_by_threshold_and_keeps_leaf_ids_compact() -> None:
    tree = PartitionTree(n_features=2)
    right = tree.split(0, feature=0, threshold=0.0)
    assert right == 1
    deeper = tree.split(right, feature=1, threshold=5.0)
    X = np.array([[-1.0, 9.0], [0.0, 4.0], [2.0, 6.0], [0.0, 5.0]])
    np.testing.assert_array_equal(tree.apply(X), [0, 1, deeper, deeper])
    assert tree.n_leaves == 3 and tree.depth == 2
    assert tree.leaf_depth(0) == 1 and tree.leaf_depth(deeper) == 2


def test_tree_apply_batch_and_row_paths_agree_on_a_deep_tree() -> None:
    rng = np.random.default_rng(1)
    tree = PartitionTree(n_features=3, capacity=2)  # grows its arrays many times
    for _ in range(300):
        leaf = int(rng.integers(tree.n_leaves))
        tree.split(leaf, int(rng.integers(3)), float(rng.normal()))
    X = rng.normal(size=(500, 3))
    batch = tree.apply(X)
    rows = np.concatenate([tree.apply(X[i : i + 1]) for i in range(len(X))])
    np.testing.assert_array_equal(batch, rows)
    assert set(batch.tolist()) <= set(range(tree.n_leaves))
    # Pickling keeps the partition (and drops nothing it needs).
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(tree)).apply(X), batch)


def test_tree_rejects_bad_arguments() -> None:
    with pytest.raises(ValueError, match="n_features"):
        PartitionTree(0)
    tree = PartitionTree(2)
    with pytest.raises(ValueError, match="feature"):
        tree.split(0, feature=2, threshold=0.0)
    with pytest.raises(ValueError, match="leaf"):
        tree.split(3, feature=0, threshold=0.0)
    with pytest.raises(ValueError, match="shape"):
        tree.apply(np.zeros((4, 3)))


def test_export_text_names_the_features() -> None:
    tree = PartitionTree(n_features=2)
    tree.split(0, feature=1, threshold=0.5)
    text = tree.export_text(["hip", "knee"], leaf_values=np.array([1.0, 2.0]), decimals=2)
    assert text.splitlines() == [
        "|--- knee <  0.50",
        "|   |--- state 0: 1.00",
        "|--- knee >= 0.50",
        "|   |--- state 1: 2.00",
    ]
    with pytest.raises(ValueError, match="feature_names"):
        tree.export_text(["only one"])


def test_example_buffers_stay_bounded() -> None:
    buffers = ExampleBuffers(n_features=2, buffer_size=5)
    for k in range(12):
        buffers.add(3, np.array([k, -k]), float(k))
    X, y = buffers.get(3)
    assert buffers.count(3) == 5 and len(y) == 5
    assert sorted(y.tolist()) == [7.0, 8.0, 9.0, 10.0, 11.0]  # the newest five
    np.testing.assert_array_equal(X[:, 0], y)
    assert buffers.count(0) == 0 and buffers.count(100) == 0
    nbytes = buffers.nbytes
    for k in range(1000):
        buffers.add(3, np.array([k, k]), 0.0)
    assert buffers.nbytes == nbytes


def _functions() -> dict:
    def piecewise(X: np.ndarray) -> np.ndarray:
        return np.where(X[:, 0] < 0.3, np.where(X[:, 1] < -0.2, 1.0, 3.0), -2.0)

    return {
        "piecewise": piecewise,
        "quadratic": lambda X: X[:, 0] ** 2 + 2 * X[:, 1] ** 2,
        "atan2": lambda X: np.arctan2(X[:, 1], X[:, 0]),
    }


@pytest.mark.parametrize("name", ["piecewise", "quadratic", "atan2"])
def test_regressor_error_falls_on_the_papers_functions(name: str) -> None:
    f = _functions()[name]
    rng = np.random.default_rng(2)
    X_test = rng.uniform(-1, 1, (2000, 2))
    y_test = f(X_test)
    reg = PartitionTreeRegressor()
    errors = []
    for _ in range(15):
        X = rng.uniform(-1, 1, (100, 2))
        reg.partial_fit(X, f(X))
        errors.append(np.mean(np.abs(reg.predict(X_test) - y_test)))
    baseline = np.mean(np.abs(y_test - y_test.mean()))  # predicting the mean everywhere
    assert errors[-1] < 0.5 * baseline
    assert errors[-1] < errors[0]
    assert reg.n_leaves > 1


def test_regressor_limits_hold() -> None:
    rng = np.random.default_rng(3)
    X = rng.uniform(-1, 1, (3000, 2))
    y = np.arctan2(X[:, 1], X[:, 0])
    assert PartitionTreeRegressor(max_leaves=7).partial_fit(X, y).n_leaves == 7
    shallow = PartitionTreeRegressor(max_depth=3).partial_fit(X, y)
    assert shallow.tree_ is not None and shallow.tree_.depth == 3 and shallow.n_leaves <= 8
    # A gain the data can never reach means no split at all.
    assert PartitionTreeRegressor(min_gain=10.0).partial_fit(X, y).n_leaves == 1


def test_regressor_waits_for_min_samples_split() -> None:
    X = np.column_stack([np.linspace(-1, 1, 40), np.zeros(40)])
    y = np.where(X[:, 0] < 0, 0.0, 1.0)
    order = np.random.default_rng(4).permutation(40)
    reg = PartitionTreeRegressor(min_samples_split=20)
    reg.partial_fit(X[order[:19]], y[order[:19]])
    assert reg.n_leaves == 1
    reg.partial_fit(X[order[19:20]], y[order[19:20]])
    assert reg.n_leaves >= 2
    assert "x" in reg.export_text(["x", "unused"])


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"min_samples_split": 1}, "min_samples_split"),
        ({"min_gain": -1.0}, "min_gain"),
        ({"criterion": "gini"}, "criterion"),
        ({"max_leaves": 0}, "max_leaves"),
        ({"max_depth": -1}, "max_depth"),
        ({"buffer_size": 5}, "buffer_size"),
        ({"min_samples_leaf": 11}, "min_samples_leaf"),
        ({"split_interval": 0}, "split_interval"),
    ],
)
def test_regressor_rejects_bad_arguments(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        PartitionTreeRegressor(**kwargs)
