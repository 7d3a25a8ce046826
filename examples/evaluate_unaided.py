"""Full-episode greedy evaluation of trained runs (e.g. a ``compare``'s ``logs/``), each run's own env (no aid
on v1), as a Markdown table: distance, speed, falls per minute, full 16.7 s episodes, duty factor, flight.

    python examples/evaluate_unaided.py results/compare/logs --algos balanced-gait tree-q dqn nn-delayed-q \
        --envs HumanoidWalk-v1 HumanoidWalkSlippery-v1 --runs 1 2 3 --episodes 3
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from humanoid_walk_cli.enjoy import watch


def mean_of(gaits: list, name: str) -> float:
    """The mean of a gait parameter over the episodes that have it (NaN if none).

    :param gaits: the episodes' ``GaitParameters``
    :param name: the field
    """
    values = [float(getattr(g, name)) for g in gaits if isinstance(getattr(g, name), (int, float))]
    values = [v for v in values if math.isfinite(v)]
    return float(np.mean(values)) if values else float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("logs", help="the log folder (<logs>/<algo>/<env>_<n>)")
    parser.add_argument("--algos", nargs="+", required=True)
    parser.add_argument("--envs", nargs="+", default=["HumanoidWalk-v1", "HumanoidWalkSlippery-v1"])
    parser.add_argument("--runs", type=int, nargs="+", default=[1, 2, 3], help="run numbers (one per seed)")
    parser.add_argument("--episodes", type=int, default=3, help="episodes per run, resets seed 100, 101, ...")
    args = parser.parse_args()
    print("| env | agent | runs x episodes | distance (m) | speed (m/s) | falls / min | full episodes | "
          "duty factor L / R | flight | per episode (m, F: fell) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|---|---|")
    for env_id in args.envs:
        for algo in args.algos:
            results = [
                r
                for run in args.runs
                for r in watch(args.logs, algo, env_id, episodes=args.episodes, exp_id=run, seed=100)
            ]
            seconds = sum(r.length for r in results) / 60.0
            distance = np.array([r.distance for r in results])
            falls = sum(r.fell for r in results)
            full = sum(r.length >= 1000 for r in results)
            gaits = [r.gait for r in results if r.gait is not None]

            print(
                f"| {env_id} | {algo} | {len(args.runs)} x {args.episodes} | {distance.mean():.1f} "
                f"(min {distance.min():.1f}) | {distance.sum() / seconds:.2f} | {falls / (seconds / 60):.1f} | "
                f"{full} / {len(results)} | {mean_of(gaits, 'duty_factor_left'):.2f} / "
                f"{mean_of(gaits, 'duty_factor_right'):.2f} | {mean_of(gaits, 'flight'):.3f} | "
                f"{', '.join(f'{r.distance:.1f}' + (' F' if r.fell else '') for r in results)} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
