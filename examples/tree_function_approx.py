"""The paper's Figure 1: the partition tree as an online 2-D function approximator.

Error against the number of samples seen, the mean of 10 runs, for a piecewise-constant function,
a quadratic in x and y, and atan2 (section 5.1.1). The paper notes a sudden drop after 20 samples:
that is ``min_samples_split``, the first moment a leaf may split. Both split rules are drawn: the
paper's unweighted std(left) + std(right) (solid) and CART's size-weighted variance (dashed).

    python examples/tree_function_approx.py --out docs/tree_function_approx.png
"""

from __future__ import annotations

import argparse
import pathlib
import sys
from collections.abc import Callable

import matplotlib

matplotlib.use("Agg")  # a file, never a window
import matplotlib.pyplot as plt
import numpy as np

from tree_agents import PartitionTreeRegressor

Function = Callable[[np.ndarray], np.ndarray]


def piecewise_constant(X: np.ndarray) -> np.ndarray:
    """Flat in each of four regions: tests the handling of discontinuities."""
    x, y = X[:, 0], X[:, 1]
    return np.where(x < -0.3, 1.0, np.where(y < 0.2, 3.0, np.where(x < 0.5, -2.0, 0.5)))


def quadratic(X: np.ndarray) -> np.ndarray:
    """Quadratic in both x and y: tests a smooth nonlinear function."""
    return X[:, 0] ** 2 + X[:, 1] ** 2


def atan2(X: np.ndarray) -> np.ndarray:
    """atan2(y, x): nonlinear, and discontinuous along the negative x axis."""
    return np.arctan2(X[:, 1], X[:, 0])


FUNCTIONS: dict[str, Function] = {"piecewise constant": piecewise_constant, "quadratic": quadratic, "atan2": atan2}


def checkpoints(n_samples: int) -> np.ndarray:
    """Sample counts to measure at: every count up to 100 (to show the drop at 20), then sparser."""
    dense = np.arange(1, min(n_samples, 100) + 1)
    sparse = np.unique(np.geomspace(101, n_samples, 60).astype(int)) if n_samples > 100 else np.zeros(0, int)
    return np.concatenate([dense, sparse])


def learning_curve(f: Function, n_samples: int, seed: int, grid: np.ndarray, **tree_kwargs: object) -> np.ndarray:
    """Mean absolute error on ``grid`` after each checkpoint's number of samples, for one run.

    :param f: the function to learn
    :param n_samples: samples of the run, drawn uniformly from [-1, 1]^2
    :param seed: the run's seed
    :param grid: test inputs, shape (m, 2)
    :param tree_kwargs: arguments of PartitionTreeRegressor
    """
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1.0, 1.0, (n_samples, 2))
    y = f(X)
    truth = f(grid)
    reg = PartitionTreeRegressor(**tree_kwargs)  # type: ignore[arg-type]
    errors, seen = [], 0
    for k in checkpoints(n_samples):
        reg.partial_fit(X[seen:k], y[seen:k])
        seen = k
        errors.append(np.mean(np.abs(reg.predict(grid) - truth)))
    return np.array(errors)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument(
        "--criteria", nargs="+", choices=["std", "variance"], default=["std", "variance"],
        help="split rules to plot: std is the paper's (solid lines), variance is CART's (dashed)",
    )
    parser.add_argument("--out", default="results/tree_function_approx.png")
    args = parser.parse_args(argv)

    g = np.linspace(-1.0, 1.0, 60)
    grid = np.array(np.meshgrid(g, g)).reshape(2, -1).T
    xs = checkpoints(args.samples)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    print(f"mean absolute error on the grid, mean of {args.runs} runs, after n samples")
    marks = [m for m in (10, 19, 21, 50, 100, 500, 1000, 2000) if m <= args.samples]
    print(f"{'function':<20}{'criterion':<10}" + "".join(f"{m:>8}" for m in marks))
    for criterion in args.criteria:
        style = "-" if criterion == "std" else "--"
        for color, (name, f) in enumerate(FUNCTIONS.items()):
            curves = np.array(
                [learning_curve(f, args.samples, seed, grid, criterion=criterion) for seed in range(args.runs)]
            )
            mean = curves.mean(axis=0)
            ax.plot(xs, mean, style, color=f"C{color}", label=f"{name} ({criterion})")
            print(f"{name:<20}{criterion:<10}" + "".join(f"{mean[np.searchsorted(xs, m)]:>8.3f}" for m in marks))
    ax.axvline(20, color="grey", linestyle=":", linewidth=1)
    ax.set_xscale("log")
    ax.set_xlabel("samples seen")
    ax.set_ylabel("mean absolute error on a 60x60 grid")
    ax.set_title(f"Partition tree as a 2-D function approximator (mean of {args.runs} runs)", fontsize=10)
    ax.legend(fontsize=8)
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"saved {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
