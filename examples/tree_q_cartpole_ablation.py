"""Which of PartitionTreeQ's fixes to the paper helps: an ablation on CartPole-v1 (minutes on a CPU).

Each setting trains on seeds 0-3 for 20,000 steps and is scored by the greedy policy's mean
return over 10 episodes, beside a uniform random policy.

    python examples/tree_q_cartpole_ablation.py
"""

from __future__ import annotations

import argparse
import sys

import gymnasium as gym
import numpy as np
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from tree_agents import PartitionTreeQ
from tree_agents.tree_q.hyperparams import tree_q_hyperparams

SETTINGS = {
    "paper (inherit_q=False, n_step=1)": dict(inherit_q=False, n_step=1),
    "inherit_q=False, n_step=4": dict(inherit_q=False, n_step=4),
    "inherit_q=True, n_step=1": dict(inherit_q=True, n_step=1),
    "inherit_q=True, n_step=4": dict(inherit_q=True, n_step=4),
    "inherit_q=True, n_step=4, variance": dict(inherit_q=True, n_step=4, criterion="variance"),
}


def random_return(n_episodes: int = 30) -> float:
    """The mean return of uniform random actions."""
    env = gym.make("CartPole-v1")
    env.action_space.seed(0)
    returns = []
    for episode in range(n_episodes):
        env.reset(seed=episode)
        total, done = 0.0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            total, done = total + float(reward), terminated or truncated
        returns.append(total)
    return float(np.mean(returns))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3])
    args = parser.parse_args(argv)
    print(f"random policy: {random_return():.1f}")
    print(f"{'setting':<38}{'mean':>8}{'worst':>8}  per seed")
    for name, override in SETTINGS.items():
        scores = []
        for seed in args.seeds:
            kwargs = {**tree_q_hyperparams("CartPole-v1"), **override}
            model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=seed, **kwargs)
            model.learn(args.steps)
            score, _ = evaluate_policy(model, Monitor(gym.make("CartPole-v1")), n_eval_episodes=10)
            scores.append(score)
        print(f"{name:<38}{np.mean(scores):>8.1f}{np.min(scores):>8.1f}  {[round(s) for s in scores]}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
