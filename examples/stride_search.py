"""A local random search over BalancedGait's settings for a human stride (issue 20), and the evaluation of one
setting: speed, falls, cadence, step length and width, cost of transport on HumanoidWalk-v1 with no aid.

    nice -n 10 python examples/stride_search.py search --trials 60 --seeds 100 101 --out stride.jsonl
    python examples/stride_search.py eval --seeds 0 1 2 --speeds 0.5 1.0 1.4 1.6 [--gains stride.jsonl]
    python examples/stride_search.py figure --seeds 11 --steps 1000 --figure docs/gait_cycle_human_stride.png

The search perturbs 1-3 settings of the best so far (multiplicatively, or by a small step around 0) and keeps a
trial that scores better on every search seed together; each trial appends a JSON line. It starts from
``BalancedGaitGains.human_stride()``. Search seeds are reset seeds that the evaluation then leaves out.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import pathlib
import sys

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait, BalancedGaitGains
from humanoid_walk_env.metrics import GaitCycleRecorder, joint_ranges, reference_table, run_policy

# What the search may move, with the scale of one perturbation (relative, or absolute for values near 0).
SEARCHED = {
    "swing_seconds": 0.15, "swing_seconds_per_speed": 0.03, "max_swing_seconds": 0.1, "double_seconds": 0.2,
    "swing_hip": 0.1, "swing_hip_per_speed": 0.04, "c_d": 0.15, "c_v": 0.15, "c_d_lateral": 0.1,
    "c_v_lateral": 0.1, "swing_hip_lateral": 0.2, "swing_knee": 0.1, "stance_knee": 0.2, "swing_ankle": 0.2,
    "stance_ankle": 0.3, "lean": 0.3, "lean_per_speed": 0.2, "stance_push": 0.04, "stance_push_after": 0.05,
    "push_off": 0.04, "step_width": 0.03, "k_speed_integral": 0.1, "k_torso": 0.1, "kd_torso": 0.1,
}  # fmt: skip


class _SteadySpeed(gym.Wrapper):
    """Keeps the torso's x at ``after`` control steps, to measure the speed after the start-up; hands every
    step's joint angles to a gait-cycle recorder when given one."""

    def __init__(self, env: gym.Env, after: int, recorder: GaitCycleRecorder | None = None) -> None:
        super().__init__(env)
        self.after, self.steps, self.x_after, self.recorder = after, 0, None, recorder

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.steps += 1
        if self.steps == self.after:
            self.x_after = info["x_position"]
        if self.recorder is not None:
            self.recorder.record(self.env.unwrapped.joint_positions(), info)
        return obs, reward, terminated, truncated, info


def evaluate(
    gains: BalancedGaitGains, speed: float, seed: int, steps: int = 600, recorder: GaitCycleRecorder | None = None
) -> dict:
    """One episode of ``steps`` control steps at ``speed`` from reset ``seed``: what the search scores.
    ``velocity`` is the distance over the time after the first 3 s (start-up) of an episode that did not fall.

    :param gains: the settings
    :param speed: target speed, m/s
    :param seed: reset seed
    :param steps: control steps (60 per second)
    :param recorder: records the joint angles (the gait-cycle figure)
    """
    base = gym.make("HumanoidWalk-v1", max_episode_steps=steps, **BalancedGait.env_kwargs(gains))
    env = _SteadySpeed(base, 180, recorder)
    gait = BalancedGait(env, gains=gains, target_speed=speed)
    metrics = run_policy(gait, env, n_steps=steps, seed=seed)
    env.close()
    ep = metrics.episodes[0]
    g = ep.gait
    dt = env.unwrapped.dt
    steady = None if ep.fell or env.x_after is None else (ep.distance - env.x_after) / ((ep.length - 180) * dt)
    out = {"speed": speed, "seed": seed, "fell": ep.fell, "steps": ep.length, "distance": ep.distance,
           "velocity": steady if steady is not None else ep.distance / (ep.length * dt),
           "cot": ep.cost_of_transport}  # fmt: skip
    for name in ("gait", "cadence", "step_length", "step_width", "duty_factor", "flight", "heading_drift"):
        out[name] = None if g is None else getattr(g, name)
    return out


def score(runs: list[dict], steps: int) -> float:
    """Higher is better: no fall first, then speed on target, cadence <= 118, long steps, cost, no sideways drift."""
    total = 0.0
    for r in runs:
        if r["fell"] or r["cadence"] is None:
            total += -100.0 + 50.0 * r["steps"] / steps
            continue
        total -= 20.0 * abs(r["velocity"] / r["speed"] - 1.0)
        total -= 0.2 * max(0.0, r["cadence"] - 118.0)
        total -= 30.0 * max(0.0, 0.22 + 0.32 * r["speed"] - (r["step_length"] or 0.0))  # 0.67 m at 1.4 m/s
        total -= 2.0 * max(0.0, (r["cot"] if math.isfinite(r["cot"]) else 5.0) - 0.7)
        total -= 0.0 if r["gait"] == "walk" else 5.0
        total -= 100.0 * max(0.0, abs(r["heading_drift"] or 0.0) - 0.02)  # 0.1 m per 5 m is free
    return total / len(runs)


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


def as_json(gains: BalancedGaitGains) -> dict:
    return {f.name: getattr(gains, f.name) for f in dataclasses.fields(gains) if f.name not in ("kp", "kd")}


def from_json(line: str) -> BalancedGaitGains:
    d = json.loads(line)["gains"]
    return dataclasses.replace(
        BalancedGaitGains.human_stride(), **{k: tuple(v) if isinstance(v, list) else v for k, v in d.items()}
    )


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
    parser.add_argument("--figure", default="gait_cycle_human_stride.png", help="figure: the PNG to write")
    args = parser.parse_args(argv)
    if args.mode == "search":
        search(args)
        return
    gains = BalancedGaitGains.human_stride() if args.gains is None else from_json(open(args.gains).readlines()[-1])
    if args.mode == "figure":
        figure(gains, args)
        return
    for v in args.speeds:
        for s in args.seeds:
            r = evaluate(gains, v, s, args.steps)
            print(json.dumps({k: (round(x, 3) if isinstance(x, float) else x) for k, x in r.items()}), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
