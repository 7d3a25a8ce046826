"""How many control steps each learner took to reach its final training speed, from a ``compare``'s
``logs/<algo>/<env>_<n>/intervals.csv``: the final speed is the mean forward velocity of the last
``--last`` intervals, and the step count is the end of the first interval whose moving mean over ``--last``
intervals is within ``--within`` of it (the earliest the curve settles at its final level).

    python examples/steps_to_final_speed.py results/compare/logs --algos tree-q dqn --envs HumanoidWalk-v1
"""

from __future__ import annotations

import argparse
import csv
import pathlib

import numpy as np


def steps_to_final(path: pathlib.Path, last: int, within: float) -> tuple[float, int]:
    """(final speed, control steps to reach it) of one run.

    :param path: its intervals.csv
    :param last: intervals averaged for the final speed and for the moving mean
    :param within: the fraction of the final speed the moving mean must reach
    """
    rows = list(csv.DictReader(path.open()))
    steps = np.array([int(r["control_steps"]) for r in rows])
    speed = np.array([float(r["forward_velocity"]) for r in rows])
    final = float(speed[-last:].mean())
    moving = np.convolve(speed, np.ones(last) / last, mode="valid")  # moving[i] ends at interval i + last - 1
    reached = np.flatnonzero(moving >= within * final) if final > 0 else np.array([len(moving) - 1])
    return final, int(steps[reached[0] + last - 1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("logs")
    parser.add_argument("--algos", nargs="+", default=["tree-q", "dqn", "nn-delayed-q"])
    parser.add_argument("--envs", nargs="+", default=["HumanoidWalk-v1", "HumanoidWalkSlippery-v1"])
    parser.add_argument("--last", type=int, default=3)
    parser.add_argument("--within", type=float, default=0.9)
    args = parser.parse_args()
    print("| env | agent | final training speed per seed (m/s) | control steps to reach it per seed | mean steps |")
    print("|---|---|---|---|---|")
    for env_id in args.envs:
        for algo in args.algos:
            runs = sorted((pathlib.Path(args.logs) / algo).glob(f"{env_id}_*/intervals.csv"))
            found = [steps_to_final(p, args.last, args.within) for p in runs]
            if not found:
                continue
            finals = ", ".join(f"{f:.2f}" for f, _ in found)
            steps = ", ".join(str(s) for _, s in found)
            print(f"| {env_id} | {algo} | {finals} | {steps} | {np.mean([s for _, s in found]):.0f} |")


if __name__ == "__main__":
    main()
