"""Runs the random actor and the hand-coded gait (open loop and with balance feedback) on both grounds,
with and without the balance aid, and prints velocity, distance, falls and cost of transport.

    .venv/bin/python examples/baselines_demo.py                 # 1,000 control steps per run
    .venv/bin/python examples/baselines_demo.py --steps 3000 --tb-dir runs/baselines
    tensorboard --logdir runs/baselines                        # the walk/* curves, one run each
"""

from __future__ import annotations

import argparse
import os

import gymnasium as gym

import humanoid_walk_env
from baselines import HandCodedGait, RandomAgent
from humanoid_walk_sb3 import run_policy

POLICIES = ("random", "hand-coded", "hand-coded+feedback")


def make_policy(name: str, env: gym.Env, seed: int):
    """:param name: one of POLICIES
    :param env: the env it acts in
    :param seed: the random actor's seed"""
    if name == "random":
        return RandomAgent(env, seed=seed)
    return HandCodedGait(env, balance_feedback=name.endswith("feedback"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=1000, help="control steps per run (60 per simulated second)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the resets and the random actor")
    parser.add_argument("--tb-dir", default=None, help="write each run's walk/* scalars under this folder")
    args = parser.parse_args()
    if args.steps < 1:
        parser.error(f"--steps must be >= 1, got {args.steps}")

    header = (
        f"{'ground':<24} {'aid':<4} {'policy':<20} {'velocity m/s':>12} {'distance m':>11} "
        f"{'episode steps':>13} {'falls/min':>9} {'CoT':>6}"
    )
    print(header)
    print("-" * len(header))
    for env_id in humanoid_walk_env.ENV_IDS:
        for assist in (True, False):
            for name in POLICIES:
                env = gym.make(env_id, balance_assist=assist)
                log_dir = None
                if args.tb_dir is not None:
                    log_dir = os.path.join(args.tb_dir, f"{env_id}-{'aid' if assist else 'noaid'}-{name}")
                policy = make_policy(name, env, args.seed)
                metrics = run_policy(policy, env, args.steps, log_dir=log_dir, seed=args.seed)
                env.close()
                s = metrics.summary()
                # Only finished episodes have a distance: 1,000 steps is one whole time-limited episode.
                distance = s.mean_distance
                print(
                    f"{env_id:<24} {'on' if assist else 'off':<4} {name:<20} {s.forward_velocity:>12.2f} "
                    f"{distance:>11.2f} {s.mean_episode_length:>13.0f} {s.falls_per_min:>9.1f} "
                    f"{s.cost_of_transport:>6.2f}"
                )
    print(
        "\nvelocity: progress per simulated time, the jump back after each fall's reset included (the paper's "
        "measure);\ndistance and episode steps: means over finished episodes; CoT: sum|tau*omega|dt / (m g d)."
    )


if __name__ == "__main__":
    main()
