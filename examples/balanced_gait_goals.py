"""Issue 11's goals for BalancedGait, measured with no aid: distance, falls, drift, duty factor, flight and cost of
transport per episode (16.7 s) on both v1 grounds; pushes at the centre of mass; commanded speeds.

    python examples/balanced_gait_goals.py [--seeds 5] [--quick]

Prints Markdown tables (docs/balanced_gait.md holds the figures of one run). Duty factor and flight come from
the foot contacts counted at the physics rate (``info["foot_contacts"]``); the cost of transport is the joint
work (sum of |torque x joint speed| dt) over m g distance.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from humanoid_walk_env.substeps import SubstepHook

EPISODE_SECONDS = 1000 / 60.0


class _Push(SubstepHook):
    """A force at the whole body's centre of mass, world frame, before every physics step of the push.

    :param direction: (dx, dy)
    :param newtons: its size
    :param start: seconds after the reset
    :param duration: seconds
    """

    def __init__(self, direction: tuple[float, float], newtons: float, start: float, duration: float) -> None:
        self.force = (newtons * direction[0], newtons * direction[1], 0.0)
        self.start, self.duration = start, duration

    def before_substep(self, env, k: int) -> None:
        if round(self.start / env.physics_dt) <= k < round((self.start + self.duration) / env.physics_dt):
            client = env.body.client
            com = tuple(env.body.centre_of_mass())
            client.applyExternalForce(env.body.body_id, -1, self.force, com, client.WORLD_FRAME)


def episode(env_id: str, seed: int, target_speed: float | None = None, push=None) -> dict:
    """One episode of BalancedGait with its tuned settings for the ground.

    :param env_id: a v1 id
    :param seed: the reset seed
    :param target_speed: m/s; None: the settings' own
    :param push: ((dx, dy), newtons, start in s, duration in s) applied at the whole body's centre of mass in
        the world frame at every physics step of the push (a force at the world origin would add a stray torque)
    """
    hooks = [] if push is None else [_Push(*push)]
    env = gym.make(env_id, substep_hooks=hooks, **BalancedGait.env_kwargs()).unwrapped
    gait = BalancedGait(env, target_speed=target_speed)
    obs, info = env.reset(seed=seed)
    gait.reset()
    state, start_flag, work, x_at_4s = None, np.array([True]), 0.0, None
    steps = round(EPISODE_SECONDS / env.dt)
    for step in range(steps):
        action, state = gait.predict(obs, state, episode_start=start_flag)
        start_flag = np.array([False])
        obs, _, terminated, _, info = env.step(action)
        work += info["mechanical_power"] * env.dt
        if step + 1 == round(4.0 / env.dt):
            x_at_4s = info["x_position"]
        if terminated:
            break
    seconds = (step + 1) * env.dt
    contacts = info["foot_contacts"]
    n = max(contacts.physics_steps, 1)
    x = info["x_position"]
    env.close()
    return {
        "seconds": seconds,
        "fell": bool(terminated),
        "x": x,
        "y": info["y_position"],
        "duty": min(contacts.contact_steps) / n,
        "flight": contacts.flight_steps / n,
        "cot": work / (env.total_mass * 9.81 * max(x, 1e-3)),
        "speed_after_4s": None if terminated or x_at_4s is None else (x - x_at_4s) / (seconds - 4.0),
    }


def row(name: str, runs: list[dict]) -> str:
    x = [r["x"] for r in runs]
    return (
        f"| {name} | {sum(not r['fell'] for r in runs)}/{len(runs)} | {min(x):.2f}-{max(x):.2f} "
        f"| {max(abs(r['y']) for r in runs):.2f} | {min(r['duty'] for r in runs):.3f} "
        f"| {100 * max(r['flight'] for r in runs):.1f}% | {np.mean([r['cot'] for r in runs]):.2f} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=5, help="reset seeds 0..n-1 of the unperturbed runs")
    parser.add_argument("--quick", action="store_true", help="the two grounds only (no pushes, no speeds)")
    args = parser.parse_args()
    print("| run | no fall | distance (m) | max drift (m) | min duty factor | max raw contact flight | mean CoT |")
    print("|---|---|---|---|---|---|---|")
    for env_id in ("HumanoidWalk-v1", "HumanoidWalkSlippery-v1"):
        print(row(f"{env_id}, seeds 0-{args.seeds - 1}", [episode(env_id, s) for s in range(args.seeds)]), flush=True)
    if args.quick:
        return
    for name, direction in (("forward", (1, 0)), ("backward", (-1, 0)), ("left", (0, 1)), ("right", (0, -1))):
        push = (direction, 100.0, 5.0, 0.2)
        runs = [episode("HumanoidWalk-v1", s, push=push) for s in range(3)]
        print(row(f"v1, push 100 N x 0.2 s {name} at 5 s, seeds 0-2", runs), flush=True)
    for speed in (0.7, 1.0, 1.15):
        runs = [episode("HumanoidWalk-v1", s, target_speed=speed) for s in range(3)]
        measured = ", ".join("fell" if r["speed_after_4s"] is None else f"{r['speed_after_4s']:.2f}" for r in runs)
        print(row(f"v1, target {speed} m/s, seeds 0-2 (m/s after 4 s: {measured})", runs), flush=True)


if __name__ == "__main__":
    main()
