"""Train PartitionTreeQ with PostureActions on the humanoid and report how fast it walks.

Each run prints one JSON line: the training curve's forward velocity (window means), the greedy
policy's evaluation (velocity, distance per episode, episode length, falls), the tree's size.
``--agent random`` measures the random actor the same way.

    python examples/tree_q_humanoid.py --env HumanoidWalk-v0 --steps 100000 --seed 0
    python examples/tree_q_humanoid.py --paper          # the paper's agent: PAPER_SETTINGS over the entry
    python examples/tree_q_humanoid.py --agent random
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the env ids)
from baselines.random_agent import RandomAgent
from humanoid_walk_env.wrappers import PostureActions
from humanoid_walk_sb3 import WalkingMetricsCallback, run_policy
from tree_agents import PartitionTreeQ
from tree_agents.tree_q import PAPER_SETTINGS
from tree_agents.tree_q.hyperparams import tree_q_hyperparams


def make_env(env_id: str, balance_assist: bool, decision_interval: int) -> gym.Env:
    """The humanoid with the posture action set.

    :param env_id: HumanoidWalk-v0 or HumanoidWalkSlippery-v0
    :param balance_assist: switch the torso aid on
    :param decision_interval: control steps per decision
    """
    return PostureActions(gym.make(env_id, balance_assist=balance_assist), decision_interval=decision_interval)


def window_means(values: list[float], fraction: float = 0.1) -> float:
    """The mean of the last ``fraction`` of a curve (at least one point)."""
    if not values:
        return float("nan")
    k = max(1, round(len(values) * fraction))
    return float(np.mean(values[-k:]))


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="HumanoidWalk-v0")
    parser.add_argument("--agent", choices=["tree_q", "random"], default="tree_q")
    parser.add_argument("--steps", type=int, default=100_000, help="control steps of training")
    parser.add_argument("--eval-steps", type=int, default=3000, help="control steps of greedy evaluation")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-balance-assist", action="store_true")
    parser.add_argument("--decision-interval", type=int, default=5)
    parser.add_argument("--paper", action="store_true", help="the paper's agent (tree_agents.tree_q.PAPER_SETTINGS)")
    parser.add_argument("--inherit-q", choices=["true", "false"], default=None)
    parser.add_argument("--n-step", type=int, default=None)
    parser.add_argument("--criterion", choices=["std", "variance"], default=None)
    parser.add_argument("--out", default=None, help="append the JSON line to this file")
    args = parser.parse_args(argv)

    assist = not args.no_balance_assist
    env = make_env(args.env, assist, args.decision_interval)
    dt = float(env.unwrapped.dt)
    window_seconds = 2000 * dt  # the findings' 2,000-control-step windows
    decisions = int(np.ceil(args.steps / args.decision_interval))
    result: dict[str, Any] = {
        "env": args.env, "agent": args.agent, "seed": args.seed, "balance_assist": assist,
        "control_steps": args.steps, "decision_interval": args.decision_interval,
    }
    start = time.time()
    if args.agent == "random":
        policy: Any = RandomAgent(env, seed=args.seed)
        train_curve: list[float] = []
    else:
        kwargs = tree_q_hyperparams(args.env)
        if args.paper:
            kwargs.update(PAPER_SETTINGS)  # the paper's learning rule, the entry's task settings
        if args.inherit_q is not None:
            kwargs["inherit_q"] = args.inherit_q == "true"
        if args.n_step is not None:
            kwargs["n_step"] = args.n_step
        if args.criterion is not None:
            kwargs["criterion"] = args.criterion
        result["hyperparams"] = kwargs
        model = PartitionTreeQ("TreeQPolicy", env, seed=args.seed, **kwargs)
        metrics_cb = WalkingMetricsCallback(interval_seconds=window_seconds)
        model.learn(decisions, callback=metrics_cb)
        assert metrics_cb.metrics is not None and model.table is not None
        train_curve = [r.forward_velocity for r in metrics_cb.metrics.intervals]
        train = metrics_cb.metrics.summary()
        result.update(
            n_leaves=model.table.n_leaves, depth=model.table.tree.depth,
            train_forward_velocity=train.forward_velocity, train_final_window_velocity=window_means(train_curve),
            train_curve=[round(v, 3) for v in train_curve], train_falls=train.falls,
        )
        policy = model
        tests = [line for line in model.export_text(decimals=2).splitlines() if "state" not in line]
        result["first_tests"] = tests[:6]
    result["train_seconds"] = round(time.time() - start, 1)
    eval_env = make_env(args.env, assist, args.decision_interval)
    summary = run_policy(policy, eval_env, n_steps=args.eval_steps, deterministic=True, seed=10_000 + args.seed)
    s = summary.summary()
    result.update(
        eval_forward_velocity=s.forward_velocity, eval_mean_distance=s.mean_distance,
        eval_mean_episode_length=s.mean_episode_length, eval_falls=s.falls,
    )
    line = json.dumps(result)
    print(line, flush=True)
    if args.out:
        with open(args.out, "a") as f:
            f.write(line + "\n")
    return result


if __name__ == "__main__":
    main(sys.argv[1:])
