"""A local random search over BalancedGait's settings for a human stride (issue 20), and the evaluation of one
setting: speed, falls, cadence, step length and width, cost of transport on HumanoidWalk-v1 with no aid.

    nice -n 10 python examples/stride_search.py cmaes --generations 12 --seeds 100 101 102 103 104 --out cma.jsonl
    nice -n 10 python examples/stride_search.py search --trials 60 --seeds 100 101 --out stride.jsonl
    python examples/stride_search.py eval --seeds 0 1 2 --speeds 0.5 1.0 1.4 1.6 [--gains stride.jsonl]
    python examples/stride_search.py figure --seeds 11 --steps 1000 --figure docs/gait_cycle_human_stride.png

``cmaes`` is a separable CMA-ES (examples/sep_cma.py) over the settings of ``CMA_SETTINGS``, scoring each candidate
at several commanded speeds (default 1.4, 1.1, 0.8 m/s) on two of the search seeds per generation (in turn); a
candidate that falls early at the first speed is not run further (its other runs count as falls). Every candidate
appends a JSON line; each generation's mean is the line with ``"mean": true``.
``search`` perturbs 1-3 settings of the best so far (multiplicatively, or by a small step around 0) and keeps a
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
from sep_cma import SepCMA

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait, BalancedGaitGains
from humanoid_walk_env.metrics import GaitCycleRecorder, joint_ranges, reference_table
from humanoid_walk_sb3.runner import run_policy

# What the search may move, with the scale of one perturbation (relative, or absolute for values near 0).
SEARCHED = {
    "swing_seconds": 0.15, "swing_seconds_per_speed": 0.03, "max_swing_seconds": 0.1, "double_seconds": 0.2,
    "swing_hip": 0.1, "swing_hip_per_speed": 0.04, "c_d": 0.15, "c_v": 0.15, "c_d_lateral": 0.1,
    "c_v_lateral": 0.1, "swing_hip_lateral": 0.2, "swing_knee": 0.1, "stance_knee": 0.2, "swing_ankle": 0.2,
    "stance_ankle": 0.3, "lean": 0.3, "lean_per_speed": 0.2, "stance_push": 0.04, "stance_push_after": 0.05,
    "push_off": 0.04, "step_width": 0.03, "k_speed_integral": 0.1, "k_torso": 0.1, "kd_torso": 0.1,
}  # fmt: skip


# The CMA-ES's coordinates: (setting, index in a tuple or None, one unit of the search, lowest, highest).
CMA_SETTINGS = (
    ("swing_seconds", None, 0.03, 0.02, 0.4), ("swing_seconds_per_speed", None, 0.05, -0.1, 0.4),
    ("max_swing_seconds", None, 0.06, 0.35, 0.9), ("swing_hip", 0, 0.06, -1.2, 0.2), ("swing_hip", 1, 0.06, -1.2, 0.2),
    ("swing_hip_per_speed", None, 0.05, -0.2, 0.6), ("c_d", None, 0.05, 0.0, 1.0), ("c_v", None, 0.04, 0.0, 0.6),
    ("c_d_lateral", None, 0.06, 0.0, 1.5), ("c_v_lateral", None, 0.04, 0.0, 1.0), ("swing_knee", 0, 0.1, -2.0, -0.2),
    ("stance_knee", None, 0.04, -0.6, 0.0), ("swing_ankle", 0, 0.08, -0.8, 0.4), ("swing_ankle", 1, 0.08, -0.8, 0.4),
    ("stance_ankle", None, 0.03, -0.3, 0.3), ("lean", None, 0.03, -0.3, 0.3), ("lean_per_speed", None, 0.03, -0.1, 0.4),
    ("k_torso", None, 0.1, 0.3, 3.0), ("kd_torso", None, 5.0, 5.0, 150.0), ("hip_damping_cancel", None, 0.08, 0.0, 1.0),
    ("double_seconds", None, 0.015, 0.0, 0.15), ("push_off", None, 0.04, -0.3, 0.4),
    ("swing_comp", None, 0.05, 0.0, 1.0), ("k_speed_integral", None, 0.1, 0.0, 2.0),
    ("stance_push", None, 0.03, -0.3, 0.3), ("step_width", None, 0.02, 0.0, 0.2),
    ("speed_integral_limit", None, 0.05, 0.02, 1.0), ("speed_integral_behind", None, 0.1, 0.0, 1.0),
    ("swing_knee", 1, 0.05, -0.8, 0.0), ("swing_hip_lateral", 0, 0.02, -0.3, 0.1),
    ("swing_hip_lateral", 1, 0.02, -0.3, 0.1),
)  # fmt: skip


def to_gains(start: BalancedGaitGains, x: np.ndarray) -> BalancedGaitGains:
    """The settings at CMA coordinates ``x`` (0 = ``start``), clipped to ``CMA_SETTINGS``' bounds."""
    changes: dict = {}
    for (name, index, unit, lo, hi), xi in zip(CMA_SETTINGS, x):
        base = getattr(start, name) if index is None else getattr(start, name)[index]
        value = float(min(max(base + unit * xi, lo), hi))
        if index is None:
            changes[name] = value
        else:
            current = list(changes.get(name, getattr(start, name)))
            current[index] = value
            changes[name] = tuple(current)
    if "stance_push" in changes and changes["stance_push"] != 0.0 and start.stance_push_after == 0.0:
        changes["stance_push_after"] = 0.25  # late stance: a quarter second in (a stance lasts about half a second)
    return dataclasses.replace(start, **changes)


def cmaes(args: argparse.Namespace) -> None:
    start = BalancedGaitGains.human_stride() if args.start is None else from_json(open(args.start).readlines()[-1])
    es = SepCMA(np.zeros(len(CMA_SETTINGS)), args.sigma, popsize=args.popsize, seed=args.rng)
    for generation in range(args.generations):
        seeds = [args.seeds[(2 * generation + i) % len(args.seeds)] for i in range(min(2, len(args.seeds)))]
        points = es.ask()
        costs = []
        for k, x in enumerate(points):
            gains = to_gains(start, x)
            runs = []
            for speed in args.speeds:
                for seed in seeds:
                    r = evaluate(gains, speed, seed, args.steps)
                    runs.append(r)
                    if r["fell"] and r["steps"] < args.steps // 2 and speed == args.speeds[0]:
                        break
                if runs[-1]["fell"] and runs[-1]["steps"] < args.steps // 2 and speed == args.speeds[0]:
                    break
            n_runs = len(args.speeds) * len(seeds)
            value = score(runs, args.steps, 0.45, args.cadence_weight) * len(runs) / n_runs
            value -= 100.0 * (n_runs - len(runs)) / n_runs  # the runs not made count as early falls
            costs.append(-value)
            line = {"generation": generation, "candidate": k, "seeds": seeds, "score": value, "runs": runs,
                    "gains": as_json(gains)}  # fmt: skip
            with open(args.out, "a") as f:
                f.write(json.dumps(line) + "\n")
            summary = ", ".join(f"{r['speed']}:{r['velocity']:.2f} {r['cadence'] or 0:.0f}/min "
                                f"{r['step_length'] or 0:.2f}m" + (" FELL" if r["fell"] else "") for r in runs)
            print(f"g{generation} c{k} {value:.2f} {summary}", flush=True)
        es.tell(points, np.array(costs))
        with open(args.out, "a") as f:
            f.write(json.dumps({"generation": generation, "mean": True, "sigma": es.sigma,
                                "best": float(-min(costs)), "gains": as_json(to_gains(start, es.mean))}) + "\n")
        print(f"generation {generation}: best {-min(costs):.2f}, median {-float(np.median(costs)):.2f}, "
              f"sigma {es.sigma:.3f}", flush=True)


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
    gains: BalancedGaitGains,
    speed: float,
    seed: int,
    steps: int = 600,
    recorder: GaitCycleRecorder | None = None,
    physics_rate_power: bool = False,
) -> dict:
    """One episode of ``steps`` control steps at ``speed`` from reset ``seed``: what the search scores.
    ``velocity`` is the distance over the time after the first 3 s (start-up) of an episode that did not fall.

    :param gains: the settings
    :param speed: target speed, m/s
    :param seed: reset seed
    :param steps: control steps (60 per second)
    :param recorder: records the joint angles (the gait-cycle figure)
    :param physics_rate_power: the cost of transport from the power at every physics step (the honest one; the
        default samples it at the end of each control step, which reads lower)
    """
    kwargs = BalancedGait.env_kwargs(gains) | ({"physics_rate_power": True} if physics_rate_power else {})
    base = gym.make("HumanoidWalk-v1", max_episode_steps=steps, **kwargs)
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


def score(runs: list[dict], steps: int, stride_per_speed: float | None = None, cadence_weight: float = 0.2) -> float:
    """Higher is better: no fall first, then speed on target, cadence <= 118, long steps, cost, no sideways drift.

    :param stride_per_speed: the step length asked for, metres per m/s of command (None: 0.22 + 0.32 v, the
        local search's)
    :param cadence_weight: the cost of each step/min above 118
    """
    total = 0.0
    for r in runs:
        if r["fell"] or r["cadence"] is None:
            total += -100.0 + 50.0 * r["steps"] / steps
            continue
        total -= 20.0 * abs(r["velocity"] / r["speed"] - 1.0)
        total -= cadence_weight * max(0.0, r["cadence"] - 118.0)
        wanted = 0.22 + 0.32 * r["speed"] if stride_per_speed is None else stride_per_speed * r["speed"]
        total -= 30.0 * max(0.0, wanted - (r["step_length"] or 0.0))  # 0.67 m (0.63 m) at 1.4 m/s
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
    parser.add_argument("mode", choices=("cmaes", "search", "eval", "figure"))
    parser.add_argument("--seeds", type=int, nargs="+", default=[100, 101])
    parser.add_argument("--speeds", type=float, nargs="+", default=[1.4])
    parser.add_argument("--steps", type=int, default=600, help="control steps per episode")
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--generations", type=int, default=12, help="cmaes: generations")
    parser.add_argument("--popsize", type=int, default=10, help="cmaes: candidates per generation")
    parser.add_argument("--cadence-weight", type=float, default=0.2, help="cmaes: score lost per step/min above 118")
    parser.add_argument("--sigma", type=float, default=0.6, help="cmaes: first step size, in CMA_SETTINGS' units")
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
        search(args)
        return
    if args.mode == "cmaes":
        cmaes(args)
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
