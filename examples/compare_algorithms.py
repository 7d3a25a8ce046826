"""The comparison ``humanoid-walk compare`` runs (the paper's Figures 3 and 4), through the Python API
in a page: gymnasium.make, the action wrappers, the agents, the walking-metrics callback and SB3's
evaluate_policy, one seed, one process. For several seeds in parallel, use the command line.

    .venv/bin/python examples/compare_algorithms.py                  # 6,000 control steps per agent
    .venv/bin/python examples/compare_algorithms.py --control-steps 30000 --png my_figure.png
"""

from __future__ import annotations

import argparse
import pathlib

import gymnasium as gym
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import torch
import yaml
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor

import humanoid_walk_env
import tree_agents
from baselines import HandCodedGait, RandomAgent, sb3
from humanoid_walk_env.wrappers import PostureActions
from humanoid_walk_sb3 import WalkingMetricsCallback, run_policy
from tree_agents import NNDelayedQ, PartitionTreeQ

ZOO_KEYS = ("n_timesteps", "policy", "env_wrapper", "env_kwargs", "n_envs")


def model_kwargs(file_name: str, env_id: str) -> dict:
    """The algorithm's arguments from tree_agents/hyperparams/<file> (rl-zoo format)."""
    entries = yaml.safe_load((pathlib.Path(tree_agents.__file__).parent / "hyperparams" / file_name).read_text())
    return {k: v for k, v in entries[env_id].items() if k not in ZOO_KEYS}


def postures(env: gym.Env) -> gym.Env:
    return PostureActions(env, decision_interval=5)  # a decision every 5 steps: what let tabular Q-learning walk


def tree_q(env: gym.Env, env_id: str, seed: int) -> PartitionTreeQ:
    return PartitionTreeQ("TreeQPolicy", env, seed=seed, **model_kwargs("tree_q.yml", env_id))


def nn_delayed_q(env: gym.Env, env_id: str, seed: int) -> NNDelayedQ:
    kwargs = model_kwargs("nn_delayed_q.yml", env_id)
    return NNDelayedQ("NNDelayedQPolicy", env, seed=seed, walking_metrics=False, **kwargs)


def unwrapped(env: gym.Env) -> gym.Env:
    return env  # random, the gait and PPO act on the continuous joint targets


# name -> (action wrapper, agent builder (env, env id, seed), learns?)
AGENTS = {
    "random": (unwrapped, lambda env, env_id, seed: RandomAgent(env, seed=seed), False),
    "hand-coded": (unwrapped, lambda env, env_id, seed: HandCodedGait(env), False),
    "tree-q": (postures, tree_q, True),
    "nn-delayed-q": (unwrapped, nn_delayed_q, True),  # acts on the joint targets, builds its own training env
    "dqn": (postures, lambda env, env_id, seed: sb3.build_model("dqn", env_id, env=env, seed=seed), True),
    "ppo": (unwrapped, lambda env, env_id, seed: sb3.build_model("ppo", env_id, env=env, seed=seed), True),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--control-steps", type=int, default=6000, help="training budget per agent, 1/60 s each")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--png", default="results/example_forward_velocity.png")
    args = parser.parse_args()
    torch.set_num_threads(1)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), sharey=True)
    for ax, env_id in zip(axes, humanoid_walk_env.ENV_IDS):
        for name, (wrap, build, learns) in AGENTS.items():
            env = wrap(Monitor(gym.make(env_id, balance_assist=True)))
            agent = build(env, env_id, args.seed)
            repeat = getattr(env, "decision_interval", 1)  # control steps per agent step
            if learns:
                callback = WalkingMetricsCallback(interval_seconds=5.0)
                agent.learn(args.control_steps // repeat, callback=callback)
                metrics = callback.metrics
            else:
                metrics = run_policy(agent, env, args.control_steps, interval_seconds=5.0, seed=args.seed)
            eval_env = wrap(Monitor(gym.make(env_id, balance_assist=True)))
            if learns:
                agent.set_env(eval_env)
            reward, _ = evaluate_policy(agent, eval_env, n_eval_episodes=1, deterministic=True)
            greedy = run_policy(agent, eval_env, 1000, seed=args.seed + 1).summary()
            curve = metrics.intervals
            ax.plot([iv.sim_time for iv in curve], [iv.forward_velocity for iv in curve], label=name)
            print(
                f"{env_id:24s} {name:13s} final interval {curve[-1].forward_velocity:5.2f} m/s | greedy "
                f"{greedy.forward_velocity:5.2f} m/s, {greedy.mean_distance:5.1f} m/episode, reward {reward:.1f}"
            )
        ax.set(title=env_id, xlabel="simulated time (s)", ylabel="forward velocity (m/s)")
        ax.legend(fontsize=8)
    pathlib.Path(args.png).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.png, dpi=100)
    print(f"figure: {args.png}")


if __name__ == "__main__":
    main()
