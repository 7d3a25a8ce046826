"""Which parts of PartitionTreeQ's learning rule help: an ablation on CartPole-v1 (minutes per row on a CPU).

Each row is the class defaults with some arguments changed; each trains on the given seeds and is
scored by the greedy policy's mean return over 10 episodes (reset seed 10,000 + seed), beside a
uniform random policy. The rows are the ones docs/tree_agent.md reports (50,000 steps, seeds 0-2).

    python examples/tree_q_cartpole_ablation.py --steps 50000 --seeds 0 1 2
    python examples/tree_q_cartpole_ablation.py --rows defaults paper
"""

from __future__ import annotations

import argparse
import sys

import gymnasium as gym
import numpy as np
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

from tree_agents import PartitionTreeQ
from tree_agents.tree_q import PAPER_SETTINGS

# The learning rule before issue 12 (n_step 4, no shrinkage, no replay), as its CartPole entry had it.
OLD = dict(n_step=4, split_prior=0.0, replay_size=0)
ROWS = {
    "paper": dict(PAPER_SETTINGS),
    "old (n_step=4, plain child means)": OLD,
    "old + split_prior=5": {**OLD, "split_prior": 5.0},
    "old + refresh_targets": {**OLD, "refresh_targets": True},
    "old + replay": {**OLD, "replay_size": 10_000},
    "old + Q(lambda=0.9), n_step=1": {**OLD, "n_step": 1, "trace_lambda": 0.9},
    "old + split_prior + replay": {**OLD, "split_prior": 5.0, "replay_size": 10_000},
    "old + split_prior + replay + refresh": {**OLD, "split_prior": 5.0, "replay_size": 10_000, "refresh_targets": True},
    "defaults (n_step=8, split_prior, replay)": {},
    "defaults with n_step=16": {"n_step": 16},
    "defaults with exploration_hold=2": {"exploration_hold": 2.0},
}
SHORT = {"defaults": "defaults (n_step=8, split_prior, replay)", "paper": "paper"}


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
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--rows", nargs="+", default=None, help=f"rows to run (default all; short names {list(SHORT)})")
    args = parser.parse_args(argv)
    names = list(ROWS) if args.rows is None else [SHORT.get(r, r) for r in args.rows]
    unknown = [n for n in names if n not in ROWS]
    if unknown:
        parser.error(f"--rows: unknown {unknown}; allowed: {list(SHORT)} or {list(ROWS)}")
    print(f"random policy: {random_return():.1f}")
    print(f"{'setting':<44}{'mean':>8}{'worst':>8}  per seed")
    for name in names:
        scores = []
        for seed in args.seeds:
            model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=seed, **ROWS[name])
            model.learn(args.steps)
            eval_env = Monitor(gym.make("CartPole-v1"))
            eval_env.reset(seed=10_000 + seed)
            score, _ = evaluate_policy(model, eval_env, n_eval_episodes=10)
            scores.append(score)
        print(f"{name:<44}{np.mean(scores):>8.1f}{np.min(scores):>8.1f}  {[round(s) for s in scores]}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
