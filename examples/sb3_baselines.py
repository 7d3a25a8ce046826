"""Trains SB3's DQN or PPO with the default hyperparameters of ``baselines/hyperparams/<algo>.yml``,
logs the walk/* metrics to tensorboard, then runs the greedy policy and prints its metrics.

    .venv/bin/python examples/sb3_baselines.py dqn                        # 20k decisions = 100k control steps
    .venv/bin/python examples/sb3_baselines.py ppo --env HumanoidWalkSlippery-v0 --timesteps 50000
    .venv/bin/python examples/sb3_baselines.py ppo --timesteps 20000 --overrides \
        '{"env_wrapper": [{"humanoid_walk_env.wrappers.PostureActions": {"decision_interval": 5}}], "n_steps": 512}'
    tensorboard --logdir runs/sb3
"""

from __future__ import annotations

import argparse
import json

import torch

import humanoid_walk_env
from baselines import sb3
from humanoid_walk_sb3 import WalkingMetricsCallback, run_policy

WINDOW_STEPS = 2000  # control steps per velocity window (the prototype's tabular runs used 2,000 too)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("algo", choices=sorted(sb3.ALGOS))
    parser.add_argument("--env", default="HumanoidWalk-v0", choices=humanoid_walk_env.ENV_IDS)
    parser.add_argument("--timesteps", type=int, default=None, help="agent steps (default: the YAML's n_timesteps)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--tb-dir", default="runs/sb3")
    parser.add_argument("--overrides", type=json.loads, default={}, help="JSON object of YAML keys that win")
    parser.add_argument("--eval-seed", type=int, default=123, help="seed of the greedy evaluation's env")
    parser.add_argument("--eval-steps", type=int, default=3000, help="control steps of the greedy evaluation")
    args = parser.parse_args()
    torch.set_num_threads(1)  # small nets: threads only contend with the physics on 2 cores

    timesteps = args.timesteps or sb3.default_timesteps(args.algo, args.env)
    model = sb3.build_model(args.algo, args.env, overrides=args.overrides, seed=args.seed, tensorboard_log=args.tb_dir)
    dt = model.env.get_attr("dt")[0]
    callback = WalkingMetricsCallback(interval_seconds=WINDOW_STEPS * dt)
    model.learn(timesteps, callback=callback, tb_log_name=f"{args.algo}-{args.env}")
    windows = [round(iv.forward_velocity, 2) for iv in callback.metrics.intervals]
    print(f"{args.algo} on {args.env}: velocity per {WINDOW_STEPS}-control-step window while training:")
    print(windows)

    hyperparams = {**sb3.load_hyperparams(args.algo, args.env), **args.overrides}
    eval_env = sb3.make_env(args.env, hyperparams, seed=args.eval_seed)
    s = run_policy(model, eval_env, args.eval_steps, deterministic=True).summary()
    print(
        f"greedy: velocity {s.forward_velocity:.2f} m/s, distance {s.mean_distance:.2f} m per episode, "
        f"{s.mean_episode_length:.0f} steps per episode, {s.falls_per_min:.2f} falls/min, "
        f"cost of transport {s.cost_of_transport:.2f}"
    )


if __name__ == "__main__":
    main()
