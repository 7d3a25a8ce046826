"""Learning curves of the from-scratch runs (PPO, SAC, TQC on HumanoidWalk-v2, no aid), from the runs' own files.

Reads each run folder's Monitor CSVs (training episodes: return, length) and ``evaluations.csv`` (greedy
evaluations during training), prints a table per run (training episodes binned by control steps) and draws
``--plot`` (mean training episode length and return against control steps).

    python examples/from_scratch_curves.py logs/ppo/HumanoidWalk-v2_1 logs/sac/HumanoidWalk-v2_1 --plot curves.png
"""

from __future__ import annotations

import argparse
import csv
import pathlib

import numpy as np


def training_episodes(run: pathlib.Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(cumulative control steps at each episode's end, return, length), all envs merged by wall time."""
    rows = []
    for path in sorted(run.glob("*.monitor.csv")):
        lines = path.read_text().splitlines()[1:]  # a JSON header line first
        rows += [(float(r["t"]), float(r["r"]), int(r["l"])) for r in csv.DictReader(lines)]
    rows.sort()
    lengths = np.array([r[2] for r in rows])
    return np.cumsum(lengths), np.array([r[1] for r in rows]), lengths


def evaluations(run: pathlib.Path) -> list[dict[str, str]]:
    path = run / "evaluations.csv"
    return list(csv.DictReader(path.open())) if path.exists() else []


def binned(steps: np.ndarray, values: np.ndarray, width: int) -> list[tuple[int, float, int]]:
    """(bin end, mean of the values of episodes ending in the bin, episodes)."""
    out = []
    for end in range(width, int(steps[-1]) + width, width):
        mask = (steps > end - width) & (steps <= end)
        if mask.any():
            out.append((end, float(values[mask].mean()), int(mask.sum())))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", type=pathlib.Path)
    parser.add_argument("--bin", type=int, default=2000, help="control steps per table row")
    parser.add_argument("--plot", default=None)
    args = parser.parse_args()
    curves = {}
    for run in args.runs:
        steps, returns, lengths = training_episodes(run)
        name = run.parent.name
        curves[name] = (steps, returns, lengths)
        total = int(steps[-1]) if len(steps) else 0
        print(f"\n{name} ({run}): {len(lengths)} training episodes, {total} control steps")
        print("| control steps | training episodes | mean length (steps) | mean return |")
        print("|---|---|---|---|")
        for (end, length, n), (_, ret, _) in zip(binned(steps, lengths, args.bin), binned(steps, returns, args.bin)):
            print(f"| {end:,} | {n} | {length:.1f} | {ret:.1f} |")
        for row in evaluations(run):
            print(f"  greedy at {int(row['agent_steps']):,} steps: {float(row['mean_episode_length']):.1f} steps per "
                  f"episode, {float(row['mean_distance']):.2f} m, falls {row['falls']}/{row['episodes']}")
    if args.plot:
        import matplotlib.pyplot as plt

        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.5))
        for name, (steps, returns, lengths) in curves.items():
            k = max(1, len(lengths) // 50)
            smooth = np.convolve(lengths, np.ones(k) / k, mode="valid")
            a.plot(steps[k - 1 :], smooth, label=name)
            b.plot(steps[k - 1 :], np.convolve(returns, np.ones(k) / k, mode="valid"), label=name)
        a.set(xlabel="control steps", ylabel="training episode length (steps)", title="HumanoidWalk-v2, no aid")
        b.set(xlabel="control steps", ylabel="training episode return")
        a.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=90)


if __name__ == "__main__":
    main()
