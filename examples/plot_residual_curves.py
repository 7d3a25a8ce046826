"""Learning curves of residual runs (``curve.csv`` of ``examples/residual_learning_curve.py``) in one figure.

One line per run: the mean greedy distance over its evaluation seeds at each evaluation, a filled marker where all
of its evaluation episodes were full (no fall), a hollow one where some fell. The dashed line is BalancedGait alone
on the same seeds (the curve's row at 0 steps): a run below it has learned nothing.

    python examples/plot_residual_curves.py logs/residual/ppo/HumanoidWalk-v1_* --out docs/residual_curves.png
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read(run: Path) -> list[dict]:
    with open(run / "curve.csv", newline="") as f:
        return list(csv.DictReader(f))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", type=Path, nargs="+")
    parser.add_argument("--labels", nargs="+", help="one label per run (default: the folder's name)")
    parser.add_argument("--title", default="Residual PPO over BalancedGait, no aid")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    labels = args.labels or [f"{r.parent.parent.name}/{r.name}" for r in args.runs]
    if len(labels) != len(args.runs):
        parser.error("--labels: give one label per run")
    fig, ax = plt.subplots(figsize=(7, 4))
    baseline = None
    for run, label in zip(args.runs, labels):
        rows = read(run)
        steps = [int(r["steps"]) / 1000 for r in rows]
        dist = [float(r["mean_distance"]) for r in rows]
        n = len(rows[0]["distances"].split())
        full = [int(r["full_episodes"]) == n for r in rows]
        (line,) = ax.plot(steps, dist, label=label, lw=1.2)
        ax.scatter(
            [s for s, f in zip(steps, full) if f], [d for d, f in zip(dist, full) if f], color=line.get_color(), s=18
        )
        ax.scatter(
            [s for s, f in zip(steps, full) if not f], [d for d, f in zip(dist, full) if not f],
            facecolors="none", edgecolors=line.get_color(), s=18,
        )  # fmt: skip
        baseline = dist[0] if baseline is None else baseline
    ax.axhline(baseline, color="k", ls="--", lw=1, label="BalancedGait alone (residual 0)")
    ax.set_xlabel("control steps (thousands)")
    ax.set_ylabel("greedy distance per 16.7 s episode (m)")
    ax.set_title(args.title + "\nfilled: all evaluation episodes full; hollow: some fell", fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)


if __name__ == "__main__":
    main()
