"""Quick looks at the learners over BalancedGait with no aid (docs/learners_unaided.md, "First looks"):

    python examples/learners_unaided_probe.py gait --speeds 1.0 1.4      # BalancedGait alone, resets 0-2
    python examples/learners_unaided_probe.py tree --budget 2000         # tree-q over its target speeds
    python examples/learners_unaided_probe.py nets --budget 3000         # NNDelayedQ: phase 1, then phase 2

Each learner is trained with seed 0 and evaluated greedily on resets 100-102; budgets count decisions of
10 control steps. Prints one line per episode: distance, control steps, fall, speed, the choices made.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import DummyVecEnv

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from baselines.gait_commands import WIDE_SPEEDS, wrap_gait_commands
from humanoid_walk_sb3 import run_policy
from tree_agents import NNDelayedQ, PartitionTreeQ
from tree_agents.nn_delayed_q.make_env import wrap_commands_for_nn_delayed_q

EVAL_RESETS = (100, 101, 102)


def gait(env_id: str, speeds: list[float]) -> None:
    env = gym.make(env_id, **BalancedGait.env_kwargs())
    for speed in speeds:
        for seed in (0, 1, 2):
            controller = BalancedGait(env, target_speed=speed)
            obs, _ = env.reset(seed=seed)
            state, start, n = None, np.ones(1, dtype=bool), 0
            while True:
                action, state = controller.predict(obs[None], state, start)
                start = np.zeros(1, dtype=bool)
                obs, _, terminated, truncated, info = env.step(action[0])
                n += 1
                if terminated or truncated:
                    break
            x = info["x_position"]
            print(f"target {speed} reset {seed}: {x:.2f} m, {n} steps, fell {terminated}, {x / (n / 60):.2f} m/s")


def evaluate(model, venv, n_actions: int, label: str, greedy: bool = True) -> None:
    for seed in EVAL_RESETS:
        venv.seed(seed)
        obs = venv.reset()
        n, choices = 0, []
        while True:
            action = model.predict(obs, deterministic=True)[0] if greedy else np.array([model.unit_action])
            choices.append(int(np.asarray(action).reshape(-1)[0]))
            obs, _, dones, infos = venv.step(action)
            n += infos[0]["control_steps"]
            if dones[0]:
                break
        x, fell = infos[0]["x_position"], not infos[0].get("TimeLimit.truncated", False)
        counts = np.bincount(choices, minlength=n_actions)
        print(f"{label} reset {seed}: {x:.2f} m, {n} steps, fell {fell}, {x / (n / 60):.2f} m/s, choices {counts}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("gait", "tree", "nets"))
    parser.add_argument("--env", default="HumanoidWalk-v1")
    parser.add_argument("--speeds", type=float, nargs="+", default=[1.0])
    parser.add_argument("--budget", type=int, default=2000, help="decisions of 10 control steps")
    args = parser.parse_args()
    if args.what == "gait":
        gait(args.env, args.speeds)
        return

    def make_tree_env() -> gym.Env:
        # The set docs/learners_unaided.md measured with (no longer the default: two of its speeds fall).
        env = gym.make(args.env, **BalancedGait.env_kwargs())
        return wrap_gait_commands(env, controller="balanced", commands=WIDE_SPEEDS)

    def make_nets_env() -> gym.Env:
        env = gym.make(args.env, **BalancedGait.env_kwargs())
        return wrap_commands_for_nn_delayed_q(env, controller="balanced", commands=WIDE_SPEEDS)

    start = time.time()
    if args.what == "tree":
        venv = DummyVecEnv([make_tree_env])
        model = PartitionTreeQ(
            "TreeQPolicy", venv, seed=0, gamma=0.9, n_step=4, min_samples_split=20, min_samples_leaf=5, max_leaves=50
        )
        model.learn(args.budget)
        print(f"trained in {time.time() - start:.0f} s")
        evaluate(model, venv, venv.action_space.n, "tree-q")
        print(model.export_text(decimals=2))
    else:
        venv = DummyVecEnv([make_nets_env])  # read for its settings: the agent acts on the env beneath
        model = NNDelayedQ(
            "NNDelayedQPolicy", venv, seed=0, net_inputs="balance", hidden_sizes=(32, 16), phase_encoding="sincos",
            imitation_chunk_size=3000, imitation_gradient_steps=300, delay=3, gamma=0.9, walking_metrics=False,
        )  # fmt: skip
        model.learn(args.budget, imitation_fraction=0.7)
        print(f"trained in {time.time() - start:.0f} s; held-out relative error of the last chunk:")
        print(np.round(model.imitation_history[-1][2], 3))
        for label, policy in (("nets alone", model.nets_alone()), ("nets + delayed Q", model)):
            for seed in EVAL_RESETS:
                metrics = run_policy(policy, model.get_env(), 1000, seed=seed)
                print(f"{label} reset {seed}: {metrics.summary().mean_distance:.2f} m/episode")


if __name__ == "__main__":
    main()
