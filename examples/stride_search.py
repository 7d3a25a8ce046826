"""A local random search over BalancedGait's settings for a human stride, and the evaluation of one setting:
speed, falls, cadence, step length and width, cost of transport on HumanoidWalk-v1 with no aid.

    nice -n 10 python examples/stride_search.py search --trials 60 --seeds 100 101 --out stride.jsonl
    python examples/stride_search.py eval --seeds 0 1 2 --speeds 0.5 1.0 1.4 1.6 [--gains stride.jsonl]
    python examples/stride_search.py figure --seeds 11 --steps 1000 --figure docs/gait_cycle_human_stride.png

The CMA-ES search that found ``BalancedGaitGains.human_stride()`` is a command: ``humanoid-walk tune-gait``
(``baselines/stride_search.py`` holds the episode, the score and the coordinates it and this example share).
``search`` perturbs 1-3 settings of the best so far (multiplicatively, or by a small step around 0) and keeps a
trial that scores better on every search seed together; each trial appends a JSON line. It starts from
``BalancedGaitGains.human_stride()``. Search seeds are reset seeds that the evaluation then leaves out.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import pathlib
import sys

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGaitGains
from baselines.stride_search import as_json, evaluate, from_json, score
from humanoid_walk_env.metrics import GaitCycleRecorder, joint_ranges, reference_table
from humanoid_walk_env.seeds import refuse_held_out

# What the search may move, with the scale of one perturbation (relative, or absolute for values near 0).
SEARCHED = {
    "swing_seconds": 0.15, "swing_seconds_per_speed": 0.03, "max_swing_seconds": 0.1, "double_seconds": 0.2,
    "swing_hip": 0.1, "swing_hip_per_speed": 0.04, "c_d": 0.15, "c_v": 0.15, "c_d_lateral": 0.1,
    "c_v_lateral": 0.1, "swing_hip_lateral": 0.2, "swing_knee": 0.1, "stance_knee": 0.2, "swing_ankle": 0.2,
    "stance_ankle": 0.3, "lean": 0.3, "lean_per_speed": 0.2, "stance_push": 0.04, "stance_push_after": 0.05,
    "push_off": 0.04, "step_width": 0.03, "k_speed_integral": 0.1, "k_torso": 0.1, "kd_torso": 0.1,
}  # fmt: skip


def perturb(
    gains: BalancedGaitGains, rng: np.random.Generator, size: float = 1.0, names: list[str] | None = None
) -> BalancedGaitGains:
    changes = {}
    names = list(SEARCHED) if not names else names
    for name in rng.choice(names, size=int(rng.integers(1, min(3, len(names)) + 1)), replace=False):
        value, scale = getattr(gains, name), size * SEARCHED[name]

        def move(v: float, scale: float = scale) -> float:
            step = rng.normal() * scale
            return v + step if abs(v) < 3 * scale else v * (1.0 + step)

        changes[name] = tuple(move(v) for v in value) if isinstance(value, tuple) else move(value)
        if name in ("stance_push_after", "step_width", "double_seconds", "k_speed_integral"):
            changes[name] = abs(changes[name])
    try:
        return dataclasses.replace(gains, **changes)
    except ValueError:
        return gains


def search(args: argparse.Namespace) -> None:
    rng = np.random.default_rng(args.rng)
    best = BalancedGaitGains.human_stride() if args.start is None else from_json(open(args.start).readlines()[-1])
    cases = [(v, s) for v in args.speeds for s in args.seeds]
    best_score = score([evaluate(best, v, s, args.steps) for v, s in cases], args.steps)
    print(f"start {best_score:.2f}", flush=True)
    for trial in range(args.trials):
        candidate = perturb(best, rng, args.size, args.params)
        runs = [evaluate(candidate, v, s, args.steps) for v, s in cases]
        value = score(runs, args.steps)
        kept = value > best_score
        if kept:
            best, best_score = candidate, value
        line = {"trial": trial, "score": value, "kept": kept, "runs": runs, "gains": as_json(candidate)}
        if kept:
            with open(args.out, "a") as f:
                f.write(json.dumps(line) + "\n")
        summary = ", ".join(f"{r['velocity']:.2f}m/s {r['cadence'] or 0:.0f}/min {r['step_length'] or 0:.2f}m "
                            f"drift {r['heading_drift'] or 0:+.2f}"
                            + (" FELL" if r["fell"] else "") for r in runs)  # fmt: skip
        print(f"{trial} {value:.2f} {'KEPT' if kept else ''} {summary}", flush=True)


def figure(gains: BalancedGaitGains, args: argparse.Namespace) -> None:
    """The gait-cycle figure and the joint peaks beside the adult reference: one episode per seed and speed."""
    from humanoid_walk_cli.gait_plot import plot_gait_cycle

    recorder = GaitCycleRecorder(gym.make("HumanoidWalk-v1").unwrapped.joint_names)
    for v in args.speeds:
        for s in args.seeds:
            r = evaluate(gains, v, s, args.steps, recorder)
            recorder.end_episode()
            print(json.dumps({k: (round(x, 3) if isinstance(x, float) else x) for k, x in r.items()}), flush=True)
    legs = recorder.cycles()
    title = f"BalancedGait, human stride, {args.speeds} m/s, HumanoidWalk-v1, no aid, seeds {args.seeds}"
    plot_gait_cycle(legs, pathlib.Path(args.figure), title)
    print(reference_table(joint_ranges(legs), title="human stride"))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mode", choices=("search", "eval", "figure"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[100, 101])
    parser.add_argument("--speeds", type=float, nargs="+", default=[1.4])
    parser.add_argument("--steps", type=int, default=600, help="control steps per episode")
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--rng", type=int, default=0)
    parser.add_argument("--size", type=float, default=1.0, help="scale of the perturbations")
    parser.add_argument("--params", nargs="+", choices=sorted(SEARCHED), help="search only these settings")
    parser.add_argument("--start", help="a search's JSONL: start from its last kept setting")
    parser.add_argument("--gains", help="eval: a search's JSONL (its last kept setting); default human_stride()")
    parser.add_argument("--out", default="stride_search.jsonl")
    parser.add_argument("--physics-rate-power", action="store_true", help="eval: cost of transport at the physics rate")
    parser.add_argument("--figure", default="gait_cycle_human_stride.png", help="figure: the PNG to write")
    args = parser.parse_args(argv)
    if args.mode == "search":
        refuse_held_out(args.seeds, "--seeds")  # a search chooses: never on the headline seeds
        search(args)
        return
    gains = BalancedGaitGains.human_stride() if args.gains is None else from_json(open(args.gains).readlines()[-1])
    if args.mode == "figure":
        figure(gains, args)
        return
    for v in args.speeds:
        for s in args.seeds:
            r = evaluate(gains, v, s, args.steps, physics_rate_power=args.physics_rate_power)
            print(json.dumps({k: (round(x, 3) if isinstance(x, float) else x) for k, x in r.items()}), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
