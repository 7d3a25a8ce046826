"""PPO that continues from a DAgger student on WalkingReward, with no controller at run time, and what each
regulariser against forgetting the student buys. One run per call; its greedy evaluations go in ``curve.csv``.

- ``--warmup-steps N``: the critic learns alone for the first N control steps (the actor and log_std frozen):
  the student's critic head was never trained, and its first advantages are noise.
- ``--log-std S``: the exploration noise's log standard deviation at the start (the student's is -2).
- ``--imitation-coef C --imitation-steps N``: after each PPO update, ``--imitation-epochs`` passes of gradient
  steps on ``C_t`` times the frozen student's greedy action's squared error under the policy's Gaussian,
  ``sum((mean - student)^2) / (2 std^2)`` (the student's negative log-likelihood without its log-std term, so in
  the units of PPO's log-probability loss and with no pull on the exploration noise), on the rollout's states;
  ``C_t`` falls linearly from C to 0 over N control steps. Skipped while the actor is frozen (warm-up).
- ``--residual-scale R``: instead of fine-tuning the student, a fresh PPO learns a residual over the frozen
  student (``tree_agents.dagger.wrap_student_residual``: ``ResidualActions`` with the student as its
  controller), as the residual walker does over BalancedGait.
- ``--train-env``: ``HumanoidWalk-v1`` (with ``BalancedGait.env_kwargs()``, the student's env) or
  ``HumanoidWalkPerturbed-v2`` (v2 registers the same body, servos and no aid; each episode draws a friction, a
  slope, maybe ice, and two pushes). The evaluation is always nominal ``HumanoidWalk-v1``.

The evaluation (every ``--eval-freq`` steps, greedy, full episodes on ``--eval-seeds``, never held out) keeps
the best model (all episodes full, then the farthest mean) as ``best_model.zip``.

    python examples/finetune_student.py student.zip --out runs/ft --steps 200000 --warmup-steps 20000
"""

from __future__ import annotations

import argparse
import copy
import csv
import pathlib
import time
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from humanoid_walk_env.seeds import refuse_held_out
from humanoid_walk_env.wrappers import WalkingReward
from tree_agents.dagger import DAgger, evaluate_student, ppo_from_student, wrap_student_residual
from tree_agents.dagger.policies import mean_action

#: The envs fine-tuning may train in; both give the student's observation and action spaces.
TRAIN_ENVS = {"HumanoidWalk-v1": BalancedGait.env_kwargs(), "HumanoidWalkPerturbed-v2": {}}


class ImitationPPO(PPO):
    """PPO plus, after each update, ``imitation_epochs`` passes of ``coef_t * sum((mean - student)^2) / (2 std^2)``
    over the rollout's states (std detached); ``coef_t`` falls linearly from ``imitation_coef`` to 0 over
    ``imitation_steps``."""

    imitation_coef: float = 0.0
    imitation_steps: int = 1
    imitation_epochs: int = 1
    student: Any = None

    def coef(self) -> float:
        return self.imitation_coef * max(0.0, 1.0 - self.num_timesteps / self.imitation_steps)

    def train(self) -> None:
        super().train()
        coef = self.coef()
        self.logger.record("train/imitation_coef", coef)
        actor = list(self.policy.action_net.parameters())
        if coef <= 0.0 or self.student is None or not any(p.requires_grad for p in actor):
            return  # nothing to pull back (or the actor is frozen in the critic's warm-up)
        # PPO's gradient on the mean is (a - mean) / std^2 per entry; dividing the squared error by 2 std^2
        # puts the imitation term in the same units, so C near 1 weighs it like the policy loss.
        variance = 2.0 * th.exp(2.0 * self.policy.log_std.detach())
        losses = []
        for _ in range(self.imitation_epochs):
            for batch in self.rollout_buffer.get(self.batch_size):
                with th.no_grad():
                    target = mean_action(self.student, batch.observations)
                error = (mean_action(self.policy, batch.observations) - target) ** 2
                loss = coef * (error / variance).sum(dim=1).mean()
                self.policy.optimizer.zero_grad()
                loss.backward()
                self.policy.optimizer.step()
                losses.append(float(error.detach().mean()))
        self.logger.record("train/imitation_mse", float(np.mean(losses)))


class Curve(BaseCallback):
    """Greedy evaluations on a raw env (no reward wrapper, the student's observation), the best model kept."""

    def __init__(self, out: pathlib.Path, every: int, seeds: list[int], warmup: int, act_of: Any) -> None:
        super().__init__()
        self.out, self.every, self.seeds, self.warmup, self.act_of = out, every, seeds, warmup, act_of
        self.env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
        self.best: tuple[int, float] | None = None
        self.next = 0
        self.start = time.perf_counter()
        self.rows: list[dict[str, Any]] = []

    def _actor(self, trainable: bool) -> None:
        policy = self.model.policy
        for module in (policy.action_net, policy.mlp_extractor.policy_net):
            for p in module.parameters():
                p.requires_grad_(trainable)
        policy.log_std.requires_grad_(trainable)

    def _on_training_start(self) -> None:
        if self.warmup > 0:
            self._actor(False)
        self._evaluate()

    def _on_rollout_start(self) -> None:
        if self.warmup > 0 and self.num_timesteps >= self.warmup:
            self._actor(True)
            self.warmup = 0

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next:
            self._evaluate()
        return True

    def _evaluate(self) -> None:
        self.next = self.num_timesteps + self.every
        e = evaluate_student(self.act_of(self.model), self.env, self.seeds)
        row = {
            "steps": self.num_timesteps,
            "wall_s": round(time.perf_counter() - self.start, 1),
            "mean_distance": round(e.mean_distance, 3),
            "full_episodes": len(e.falls) - e.n_falls,
            "distances": " ".join(f"{d:.2f}" for d in e.distances),
            "log_std": round(float(self.model.policy.log_std.mean()), 3),
        }
        self.rows.append(row)
        with (self.out / "curve.csv").open("w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=list(row))
            writer.writeheader()
            writer.writerows(self.rows)
        print(row, flush=True)
        if self.best is None or e.score() > self.best:
            self.best = e.score()
            self.model.save(self.out / "best_model.zip")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("student", help="a DAgger model zip")
    parser.add_argument("--out", type=pathlib.Path, required=True)
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-envs", type=int, default=2)
    parser.add_argument("--target-speed", type=float, default=1.5)
    parser.add_argument("--fall-penalty", type=float, default=5.0)
    parser.add_argument("--log-std", type=float, default=-2.0)
    parser.add_argument("--warmup-steps", type=int, default=0)
    parser.add_argument("--imitation-coef", type=float, default=0.0)
    parser.add_argument("--imitation-steps", type=int, default=100_000)
    parser.add_argument("--imitation-epochs", type=int, default=5)
    parser.add_argument("--train-env", choices=sorted(TRAIN_ENVS), default="HumanoidWalk-v1")
    parser.add_argument("--residual-scale", type=float, default=0.0)
    parser.add_argument("--learning-rate", type=float, default=1e-4)
    parser.add_argument("--eval-freq", type=int, default=20_000)
    parser.add_argument("--eval-seeds", type=int, nargs="+", default=[500, 501, 502])
    args = parser.parse_args()
    refuse_held_out(args.eval_seeds, "--eval-seeds")
    th.set_num_threads(1)
    args.out.mkdir(parents=True, exist_ok=True)
    student = DAgger.load(args.student, device="cpu")
    env_id, env_kwargs = args.train_env, TRAIN_ENVS[args.train_env]
    probe = gym.make(env_id, **env_kwargs)
    if probe.observation_space != student.observation_space or probe.action_space != student.action_space:
        raise ValueError(f"--train-env: {env_id}'s spaces are not the student's")
    probe.close()
    reward = {"target_speed": args.target_speed, "fall_penalty": args.fall_penalty}
    ppo_kwargs = {"n_steps": 1024, "batch_size": 256, "n_epochs": 5, "seed": args.seed, "device": "cpu"}
    if args.residual_scale > 0:
        residual = {"student": student, "scale": args.residual_scale, "reward": reward}
        venv = make_vec_env(env_id, args.n_envs, args.seed, env_kwargs=env_kwargs,
                            wrapper_class=wrap_student_residual, wrapper_kwargs=residual)  # fmt: skip
        model = PPO("MlpPolicy", venv, learning_rate=args.learning_rate,
                    policy_kwargs={"net_arch": [64, 64], "log_std_init": -1.0}, **ppo_kwargs)  # fmt: skip
        model.policy.action_net.weight.data.mul_(0.01)  # the residual starts near 0: the student's walk

        def act_of(m: Any):
            return lambda o: np.clip(
                student.predict(o, deterministic=True)[0]
                + args.residual_scale * np.clip(m.predict(o, deterministic=True)[0], -1, 1),
                -1,
                1,
            )
    else:
        venv = make_vec_env(env_id, args.n_envs, args.seed, env_kwargs=env_kwargs, wrapper_class=WalkingReward,
                            wrapper_kwargs=reward)  # fmt: skip
        model = ppo_from_student(args.student, venv, log_std=args.log_std, learning_rate=args.learning_rate,
                                 **ppo_kwargs)  # fmt: skip
        if args.imitation_coef > 0:
            model.__class__ = ImitationPPO
            model.imitation_coef, model.imitation_steps = args.imitation_coef, args.imitation_steps
            model.imitation_epochs = args.imitation_epochs
            model.student = copy.deepcopy(model.policy).requires_grad_(False)

        def act_of(m: Any):
            return lambda o: m.predict(o, deterministic=True)[0]

    curve = Curve(args.out, args.eval_freq, args.eval_seeds, args.warmup_steps, act_of)
    model.learn(args.steps, callback=curve)
    model.save(args.out / "last_model.zip")


if __name__ == "__main__":
    main()
