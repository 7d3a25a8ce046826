"""How NNDelayedQ's phase 2 compares with the hand-coded gait it learned from.

For each seed: train NNDelayedQ (phase 1 imitation, then delayed Q-learning) with one setting, then run
three policies for the same simulated time in fresh envs, respawning after falls:
- the teacher (the hand-coded gait, every scale 1.0);
- the imitation nets alone (every scale 1.0);
- the nets with the learned scales (greedy Q).
Prints one markdown row per (setting, policy) with forward velocity, distance per episode and falls.

    .venv/bin/python examples/nn_delayed_q_vs_gait.py --env HumanoidWalkSlippery-v0 --budget 30000 \\
        --seeds 0 1 --settings paper sincos coordinated lean all
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_sb3 import run_policy
from tree_agents.nn_delayed_q import NNDelayedQ, wrap_for_nn_delayed_q

#: The paper's settings and the options past it, each measured against the first.
SETTINGS: dict[str, dict[str, Any]] = {
    "paper": {},
    "sincos": {"phase_encoding": "sincos"},
    "coordinated": {"coordinated": True},
    "lean": {"lean_thresholds": (-0.1, 0.1)},
    "all": {"phase_encoding": "sincos", "coordinated": True, "lean_thresholds": (-0.1, 0.1)},
    # Nets that give the target at a phase, stepped by differences: no drift over cycles.
    "target": {"net_output": "target"},
    "target_sincos": {"net_output": "target", "phase_encoding": "sincos"},
}


class FixedAction:
    """A policy that always takes one action: the unit scales (the controller unchanged)."""

    def __init__(self, action: np.ndarray | int) -> None:
        self.action = np.asarray(action)

    def predict(
        self, observation: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, None]:
        batch = np.atleast_2d(observation).shape[0]
        return np.repeat(self.action[None], batch, axis=0), None


def make_env(env_id: str, assist: bool, coordinated: bool) -> gym.Env:
    return wrap_for_nn_delayed_q(gym.make(env_id, balance_assist=assist), coordinated=coordinated)


def summary_row(metrics: Any) -> dict[str, float]:
    s = metrics.summary()
    return {
        "velocity": float(s.forward_velocity),
        "distance": float(s.mean_distance),
        "episode_length": float(s.mean_episode_length),
        "falls_per_min": float(s.falls_per_min),
    }


def target_drift(env: gym.Env, unit: np.ndarray, seed: int, steps: int = 240) -> list[float]:
    """How far the nets' integrated joint targets stray from the teacher's trajectory at the same phase
    (mean over the controlled joints, radians) after 1, 2, 3 and 4 cycles, or up to the first fall."""
    wrapper = env
    while not hasattr(wrapper, "controller"):
        wrapper = wrapper.env
    teacher = wrapper.controller.teacher
    index = wrapper.joint_index
    env.reset(seed=seed)
    drift = []
    for _ in range(steps):
        # The targets the step is about to move from, against the teacher's at this phase.
        drift.append(float(np.mean(np.abs(wrapper.targets[index] - teacher.targets_at(wrapper.phase)[index]))))
        _, _, terminated, truncated, _ = env.step(unit)
        if terminated or truncated:
            break
    cycle = wrapper.cycle_steps
    return [drift[min(k * cycle, len(drift) - 1)] for k in (1, 2, 3, 4)]


def measure(env_id: str, assist: bool, budget: int, seed: int, setting: str, eval_steps: int) -> dict[str, Any]:
    kwargs = SETTINGS[setting]
    coordinated = bool(kwargs.get("coordinated", False))
    model = NNDelayedQ("NNDelayedQPolicy", make_env(env_id, assist, coordinated), seed=seed, **kwargs)
    start = time.time()
    model.learn(budget)
    train_seconds = time.time() - start
    unit = np.full(() if coordinated else (6,), model.unit_action, dtype=np.int64)
    results: dict[str, Any] = {
        "train_seconds": train_seconds,
        "imitation_converged": model.imitation_converged,
        "imitation_relative_mse": model.imitation_history[-1][2].tolist() if model.imitation_history else None,
    }
    env = make_env(env_id, assist, coordinated)
    results["teacher"] = summary_row(run_policy(FixedAction(unit), env, eval_steps, seed=1000 + seed))
    env.close()
    # The nets alone: this script's own wrapper with the nets as its controller, at scale 1.0 (the drift is read there).
    env = make_env(env_id, assist, coordinated)
    env.controller = model.make_controller()
    results["nets"] = summary_row(run_policy(FixedAction(unit), env, eval_steps, seed=1000 + seed))
    results["nets_target_drift_rad"] = target_drift(env, unit, seed=1000 + seed)
    env.close()
    # The agent itself acts on the plain env (its joint action; clock and scales in predict's state).
    env = gym.make(env_id, balance_assist=assist)
    results["nets+Q"] = summary_row(run_policy(model, env, eval_steps, seed=1000 + seed))
    env.close()
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="HumanoidWalkSlippery-v0")
    parser.add_argument("--assist", action="store_true", help="with the balance aid")
    parser.add_argument("--budget", type=int, default=30_000, help="control steps of training (both phases)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--settings", nargs="+", default=["paper"], choices=sorted(SETTINGS))
    parser.add_argument("--eval-steps", type=int, default=3000, help="control steps per evaluated policy")
    parser.add_argument("--json", default=None, help="also write the raw results here")
    args = parser.parse_args()

    rows: dict[str, Any] = {}
    for setting in args.settings:
        for seed in args.seeds:
            rows[f"{setting}/{seed}"] = measure(args.env, args.assist, args.budget, seed, setting, args.eval_steps)
            print(f"# {setting} seed {seed}: {json.dumps(rows[f'{setting}/{seed}'])}", flush=True)
    print(
        f"\n{args.env}, balance aid {'on' if args.assist else 'off'}, budget {args.budget} control steps, "
        f"seeds {args.seeds}, {args.eval_steps} evaluation steps per policy (mean over seeds)\n"
    )
    print("| setting | policy | velocity m/s | distance m/episode | episode length | falls/min |")
    print("|---|---|---|---|---|---|")
    for setting in args.settings:
        for policy in ("teacher", "nets", "nets+Q"):
            values = [rows[f"{setting}/{seed}"][policy] for seed in args.seeds]
            mean = {k: np.nanmean([v[k] for v in values]) for k in values[0]}
            print(
                f"| {setting} | {policy} | {mean['velocity']:.3f} | {mean['distance']:.2f} | "
                f"{mean['episode_length']:.0f} | {mean['falls_per_min']:.1f} |"
            )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
