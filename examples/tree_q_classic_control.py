"""PartitionTreeQ with its defaults beside SB3's DQN at rl-baselines3-zoo's settings, on classic control.

Every run trains for the same budget on one env and is scored by its greedy policy's mean return
over 10 episodes of a fresh env (reset seed 10,000 + seed). PartitionTreeQ gets no argument but the
seed: ``PartitionTreeQ("TreeQPolicy", env_id, seed=seed)``. DQN gets the zoo's entry for the task
(rl-baselines3-zoo ``hyperparams/dqn.yml``), only its budget is this script's.

    python examples/tree_q_classic_control.py --envs CartPole-v1 MountainCar-v0 --seeds 0 1 2 3 4
    python examples/tree_q_classic_control.py --agents tree-q --envs Acrobot-v1 --out runs.jsonl
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3 import DQN
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from tree_agents import PartitionTreeQ

#: The budgets of the goals (issue 12): CartPole 50k steps, MountainCar 200k; Acrobot as the zoo's DQN.
BUDGETS = {"CartPole-v1": 50_000, "MountainCar-v0": 200_000, "Acrobot-v1": 100_000}

#: rl-baselines3-zoo's DQN entries (hyperparams/dqn.yml), without their n_timesteps.
ZOO_DQN: dict[str, dict[str, Any]] = {
    "CartPole-v1": dict(
        learning_rate=2.3e-3, batch_size=64, buffer_size=100_000, learning_starts=1000, gamma=0.99,
        target_update_interval=10, train_freq=256, gradient_steps=128, exploration_fraction=0.16,
        exploration_final_eps=0.04, policy_kwargs=dict(net_arch=[256, 256]),
    ),
    "MountainCar-v0": dict(
        learning_rate=4e-3, batch_size=128, buffer_size=10_000, learning_starts=1000, gamma=0.98,
        target_update_interval=600, train_freq=16, gradient_steps=8, exploration_fraction=0.2,
        exploration_final_eps=0.07, policy_kwargs=dict(net_arch=[256, 256]),
    ),
    "Acrobot-v1": dict(
        learning_rate=6.3e-4, batch_size=128, buffer_size=50_000, learning_starts=0, gamma=0.99,
        target_update_interval=250, train_freq=4, gradient_steps=-1, exploration_fraction=0.12,
        exploration_final_eps=0.1, policy_kwargs=dict(net_arch=[256, 256]),
    ),
}  # fmt: skip


def run(agent: str, env_id: str, seed: int, steps: int) -> dict[str, Any]:
    """Train one agent on one seed and score its greedy policy."""
    start = time.time()
    if agent == "tree-q":
        model: Any = PartitionTreeQ("TreeQPolicy", env_id, seed=seed)
    else:
        model = DQN("MlpPolicy", env_id, seed=seed, device="cpu", **ZOO_DQN[env_id])
    model.learn(steps)
    eval_env = Monitor(gym.make(env_id))
    eval_env.reset(seed=10_000 + seed)
    score, _ = evaluate_policy(model, eval_env, n_eval_episodes=10)
    result = dict(agent=agent, env=env_id, seed=seed, steps=steps, greedy_return=round(float(score), 1),
                  train_seconds=round(time.time() - start))  # fmt: skip
    if agent == "tree-q":
        result["leaves"] = model.table.n_leaves
    return result


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--agents", nargs="+", default=["tree-q", "dqn"], choices=["tree-q", "dqn"])
    parser.add_argument("--envs", nargs="+", default=["CartPole-v1", "MountainCar-v0"], choices=list(BUDGETS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--out", default=None, help="append each run's JSON line to this file")
    args = parser.parse_args(argv)
    rows = []
    for env_id in args.envs:
        for agent in args.agents:
            scores = []
            for seed in args.seeds:
                result = run(agent, env_id, seed, BUDGETS[env_id])
                scores.append(result["greedy_return"])
                print(json.dumps(result), flush=True)
                if args.out:
                    with open(args.out, "a") as f:
                        f.write(json.dumps(result) + "\n")
            rows.append((env_id, agent, scores))
    print("\n| task (budget) | agent | greedy return, mean | worst seed | per seed |\n|---|---|---|---|---|")
    for env_id, agent, scores in rows:
        per_seed = ", ".join(f"{s:.0f}" for s in scores)
        task = f"{env_id} ({BUDGETS[env_id]:,})"
        print(f"| {task} | {agent} | {np.mean(scores):.1f} | {np.min(scores):.1f} | {per_seed} |")


if __name__ == "__main__":
    main(sys.argv[1:])
