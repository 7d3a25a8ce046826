"""The paper's nets over BalancedGait on HumanoidWalk-v1 (no aid), imitated the paper's way or by DAgger, then
phase 2's delayed Q over BalancedGait's commands; each measured alone (every decision the unit one: the teacher's
default command) and with the Q-learner, on held-out reset seeds, one greedy 1,000-control-step episode each.

    python examples/nn_delayed_q_dagger.py --imitation plain --out runs/nets.jsonl
    python examples/nn_delayed_q_dagger.py --imitation dagger --rounds 7 --beta-decay 0.5 --out runs/nets.jsonl
    python examples/held_out_figures.py --summary runs/nets.jsonl

``--joints all`` lets the nets drive every action entry (each joint's pd target and torque offset): BalancedGait
then runs only as the clock (its state machine: the phase, a net input, is given by hand) and, in training, as
the labeller; ``--joints sagittal`` is the shipped set (the six sagittal joints, BalancedGait drives the rest).
One JSON line per episode (``held_out_figures``' format, with the nets' on-policy action error).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import time

import gymnasium as gym
import numpy as np
import torch

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from humanoid_walk_env.seeds import held_out_seeds
from humanoid_walk_env.wrappers import WalkingReward
from tree_agents import NNDelayedQ


def make_env() -> gym.Env:
    """v1 with BalancedGait's servos, no aid, the walking reward phase 2 learns from (the YAML's)."""
    return WalkingReward(gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs()), target_speed=1.5, fall_penalty=100.0)


class OnPolicyError:
    """Wraps a policy; on each step also asks the teacher (the actor with the nets off) for its action in the
    same state, and keeps the squared error of the nets' entries."""

    def __init__(self, policy, model: NNDelayedQ) -> None:
        self.policy, self.model, self.errors = policy, model, []

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        actor = self.model.actor
        state_in = actor.restart(state, 1, episode_start)
        action, state = self.policy.predict(obs, state, episode_start, deterministic)
        teacher = actor.step(np.asarray(obs)[None], state_in, state[2], np.zeros(1, dtype=bool)).actions[0]
        index = self.model.joint_index
        self.errors.append(float(np.mean((np.asarray(action)[index] - teacher[index]) ** 2)))
        return action, state


def measure(name: str, policy, model: NNDelayedQ, seeds: list[int], out: pathlib.Path) -> None:
    from humanoid_walk_cli.enjoy import _episode

    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    with out.open("a") as stream:
        for seed in seeds:
            probe = OnPolicyError(policy, model)
            r = _episode(probe, env, True, seed)
            row = {"walker": name, "env": "HumanoidWalk-v1", "seed": seed, "distance": r.distance, "length": r.length,
                   "fell": r.fell, "gait": None if r.gait is None else r.gait.as_dict(),
                   "onpolicy_mse": float(np.mean(probe.errors))}  # fmt: skip
            stream.write(json.dumps(row) + "\n")
            stream.flush()
            word = r.gait.gait if r.gait else "n/a"
            print(f"{name} seed {seed}: {r.distance:.2f} m, {r.length} steps, fell {r.fell}, {word}, "
                  f"on-policy MSE {row['onpolicy_mse']:.4f}", flush=True)  # fmt: skip
    env.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--imitation", choices=("plain", "dagger"), default="plain")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--beta-decay", type=float, default=0.5)
    parser.add_argument("--labels", type=int, default=21_000, help="phase 1's control steps (one label each)")
    parser.add_argument("--phase2", type=int, default=900, help="phase 2's decisions (10 control steps each)")
    parser.add_argument("--joints", choices=("all", "sagittal"), default="all")
    parser.add_argument("--seeds", type=int, default=10, help="the first N held-out seeds")
    parser.add_argument("--seed", type=int, default=0, help="the training seed")
    parser.add_argument("--out", default="nets_dagger.jsonl")
    args = parser.parse_args()
    torch.set_num_threads(1)
    env = make_env()
    joints = tuple(env.unwrapped.action_names) if args.joints == "all" else None
    model = NNDelayedQ(
        "NNDelayedQPolicy", env, teacher="balanced", commands="sustainable", decision_interval=10, joints=joints,
        net_inputs="balance", hidden_sizes=(32, 16), phase_encoding="sincos", imitation_chunk_size=3000,
        imitation_gradient_steps=600, delay=3, gamma=0.9, q_init=[0.0, -30.0, -30.0, -30.0], seed=args.seed,
        imitation=args.imitation, dagger_rounds=args.rounds, beta_decay=args.beta_decay, walking_metrics=False,
    )  # fmt: skip
    tag = f"{args.imitation}{'' if args.imitation == 'plain' else f'-{args.rounds}x{args.beta_decay}'}-{args.joints}"
    tag += "" if args.seed == 0 else f"-seed{args.seed}"
    start = time.time()
    model.learn(args.labels // 10, imitation_fraction=1.0)
    print(f"{tag}: phase 1 {time.time() - start:.0f} s, {len(model.imitation_history)} chunks, last relative "
          f"error {np.round(model.imitation_history[-1][2], 3).tolist()}, DAgger shares {model.dagger_shares}",
          flush=True)  # fmt: skip
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    seeds = held_out_seeds(args.seeds)
    measure(f"nets-{tag}", model.nets_alone(), model, seeds, out)
    if args.phase2 > 0:
        start = time.time()
        model.learn(args.phase2, reset_num_timesteps=False)
        print(f"{tag}: phase 2 {time.time() - start:.0f} s", flush=True)
        measure(f"nets+Q-{tag}", model, model, seeds, out)


if __name__ == "__main__":
    main()
