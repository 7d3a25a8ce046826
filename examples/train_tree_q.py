"""The shortest path to training the paper's tree agent: PartitionTreeQ over 5 rate-limited postures
(one decision every 5 control steps, the balance aid on), with the walking metrics in tensorboard.

    .venv/bin/python examples/train_tree_q.py                  # 4,000 decisions = 20,000 control steps
    .venv/bin/python examples/train_tree_q.py --decisions 20000 --env HumanoidWalkSlippery-v0
    .venv/bin/python examples/watch_agent.py                    # then watch it (writes an mp4)
    tensorboard --logdir runs/tree_q
"""

from __future__ import annotations

import argparse

import gymnasium as gym

import humanoid_walk_env  # registers the env ids (and gives ENV_IDS)
from humanoid_walk_env.wrappers import PostureActions
from humanoid_walk_sb3 import WalkingMetricsCallback
from tree_agents import PartitionTreeQ
from tree_agents.tree_q.hyperparams import tree_q_hyperparams


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="HumanoidWalk-v0", choices=humanoid_walk_env.ENV_IDS)
    parser.add_argument("--decisions", type=int, default=4000, help="agent decisions (5 control steps each)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--save", default="logs/tree_q_example.zip")
    args = parser.parse_args()

    env = PostureActions(gym.make(args.env, balance_assist=True), decision_interval=5)
    # The tuned defaults of tree_agents/hyperparams/tree_q.yml (the CLI reads the same file).
    model = PartitionTreeQ("TreeQPolicy", env, seed=args.seed, tensorboard_log="runs/tree_q",
                           **tree_q_hyperparams(args.env))  # fmt: skip
    metrics = WalkingMetricsCallback(interval_seconds=10.0)
    model.learn(args.decisions, callback=metrics, progress_bar=True)
    model.save(args.save)

    velocities = [round(iv.forward_velocity, 2) for iv in metrics.metrics.intervals]
    print(f"forward velocity per 10 s of simulated time: {velocities}")
    print(f"{model.table.n_leaves} states learned; saved to {args.save}; the first tests:")
    print("\n".join(model.export_text().splitlines()[:12]))


if __name__ == "__main__":
    main()
