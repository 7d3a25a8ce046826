"""A residual learner over BalancedGait on HumanoidWalk-v1 (no aid): its learning curve, kept by evaluation.

SB3 PPO or SAC learns ``ResidualActions`` over BalancedGait under a ``WalkingReward``, with ``VecNormalize`` on the
observations. Every ``--eval-every`` control steps the policy is evaluated greedy on ``--eval-seeds`` (reset seeds
not used in training), and the model with the farthest mean distance over full episodes (no fall) is kept as
``best_model.zip`` (with its normaliser statistics). Writes, in the rl-zoo layout that ``humanoid-walk enjoy``
reads, ``<out>/<algo>/<env>_<n>/``: ``<env>.zip`` (last), ``best_model.zip``, ``<env>/config.yml``,
``<env>/vecnormalize.pkl`` and ``best_vecnormalize.pkl``, and ``curve.csv`` (one row per evaluation, with
BalancedGait alone on the same seeds as the first row, at 0 steps).

    python examples/residual_learning_curve.py --seed 0 --steps 300000 --out logs/residual
"""

from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
import yaml
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines.balanced_gait import BalancedGait
from baselines.residual import wrap_residual


def make_env(env_id: str, wrapper: dict, seed: int):
    def thunk() -> gym.Env:
        env = gym.make(env_id, **BalancedGait.env_kwargs())
        env = wrap_residual(env, **wrapper)
        env.reset(seed=seed)
        return env

    return thunk


def evaluate(model, env_id: str, wrapper: dict, obs_rms, seeds: list[int], residual: bool = True) -> list[dict]:
    """Greedy episodes on ``seeds``: distance, control steps, fell, mean |residual| (residual False: zero)."""
    rows = []
    for seed in seeds:
        env = make_env(env_id, wrapper, seed)()
        obs, info = env.reset(seed=seed)
        x0 = float(info["x_position"])
        steps, terminated, truncated, info, magnitude = 0, False, False, {}, 0.0
        while not (terminated or truncated):
            if residual:
                norm = np.clip((obs - obs_rms.mean) / np.sqrt(obs_rms.var + 1e-8), -10, 10).astype(np.float32)
                action, _ = model.predict(norm, deterministic=True)
            else:
                action = np.zeros(env.action_space.shape, dtype=np.float32)
            obs, _, terminated, truncated, info = env.step(action)
            magnitude += info["residual_magnitude"]
            steps += 1
        rows.append({
            "seed": seed, "distance": float(info["x_position"]) - x0, "steps": steps, "fell": bool(terminated),
            "residual": magnitude / steps,
        })  # fmt: skip
        env.close()
    return rows


class EvalKeepBest(BaseCallback):
    """Evaluates every ``every`` control steps; keeps the farthest policy whose evaluation episodes all end full."""

    def __init__(self, run: Path, env_id: str, wrapper: dict, seeds: list[int], every: int, writer, t0: float):
        super().__init__()
        self.run, self.env_id, self.wrapper, self.seeds, self.every = run, env_id, wrapper, seeds, every
        self.writer, self.t0, self.best, self.next_eval = writer, t0, -np.inf, every

    def _on_step(self) -> bool:
        if self.num_timesteps < self.next_eval:
            return True
        self.next_eval += self.every
        venv = self.model.get_env()
        rows = evaluate(self.model, self.env_id, self.wrapper, venv.obs_rms, self.seeds)
        dist = float(np.mean([r["distance"] for r in rows]))
        full = not any(r["fell"] for r in rows)
        self.writer.writerow({
            "steps": self.num_timesteps, "wall_s": round(time.time() - self.t0, 1), "mean_distance": round(dist, 3),
            "full_episodes": sum(not r["fell"] for r in rows),
            "distances": " ".join(f"{r['distance']:.2f}" for r in rows),
            "mean_residual": round(float(np.mean([r["residual"] for r in rows])), 4),
        })  # fmt: skip
        self.writer.file.flush()
        self.logger.record("eval/mean_distance", dist)
        self.logger.record("eval/full_episodes", sum(not r["fell"] for r in rows))
        if full and dist > self.best:
            self.best = dist
            self.model.save(self.run / "best_model.zip")
            venv.save(str(self.run / "best_vecnormalize.pkl"))
        return True


class _Writer(csv.DictWriter):
    def __init__(self, file, fields):
        super().__init__(file, fields)
        self.file = file


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="HumanoidWalk-v1")
    parser.add_argument("--algo", choices=("ppo", "sac"), default="ppo")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--target-speed", type=float, default=1.5)
    parser.add_argument("--scale", type=float, default=0.15)
    parser.add_argument("--smoothing", type=float, default=0.0)
    parser.add_argument("--fall-penalty", type=float, default=5.0)
    parser.add_argument("--energy-weight", type=float, default=0.0)
    parser.add_argument("--eval-every", type=int, default=20_000)
    parser.add_argument("--eval-seeds", type=int, nargs="+", default=[1001, 1002, 1003])
    parser.add_argument("--out", type=Path, default=Path("logs/residual"))
    parser.add_argument(
        "--gains", default=None,
        help="BalancedGait's named gains (default, slippery, human_stride), told by the configuration, or 'sense' "
        "(its ground-sensing law); default: 'slippery' on HumanoidWalkSlippery-v1, 'default' elsewhere (as the "
        "shipped walkers were trained)",
    )  # fmt: skip
    args = parser.parse_args()
    torch.set_num_threads(1)

    wrapper = {
        "scale": args.scale, "smoothing": args.smoothing,
        "reward": {"target_speed": args.target_speed, "fall_penalty": args.fall_penalty,
                   "energy_weight": args.energy_weight},
    }  # fmt: skip
    gains = args.gains if args.gains is not None else ("slippery" if "Slippery" in args.env else "default")
    if gains != "sense":
        wrapper["controller_kwargs"] = {"gains": gains, "sensing": False}
    run = args.out / args.algo / f"{args.env}_{args.seed + 1}"
    (run / args.env).mkdir(parents=True, exist_ok=True)
    venv = VecNormalize(
        DummyVecEnv([make_env(args.env, wrapper, 10 * args.seed + i) for i in range(2)]),
        norm_obs=True, norm_reward=False,
    )  # fmt: skip
    if args.algo == "ppo":
        hyper = {"n_steps": 1024, "batch_size": 256, "n_epochs": 5,
                 "policy_kwargs": {"net_arch": [64, 64], "log_std_init": -1.0}}  # fmt: skip
        model = PPO("MlpPolicy", venv, seed=args.seed, verbose=0, tensorboard_log=str(run / "tb"), **hyper)
    else:
        hyper = {"learning_starts": 5000, "batch_size": 256, "train_freq": 2, "gradient_steps": 1,
                 "policy_kwargs": {"net_arch": [64, 64], "log_std_init": -1.0}}  # fmt: skip
        model = SAC("MlpPolicy", venv, seed=args.seed, verbose=0, tensorboard_log=str(run / "tb"), **hyper)
    config = {
        "algo": args.algo, "env_id": args.env, "policy": "MlpPolicy", "n_timesteps": float(args.steps), "n_envs": 2,
        "seed": args.seed, "env_wrapper": [{"baselines.residual.wrap_residual": wrapper}],
        "env_kwargs": BalancedGait.env_kwargs(), "normalize": {"norm_obs": True, "norm_reward": False}, **hyper,
    }  # fmt: skip
    (run / args.env / "config.yml").write_text(yaml.safe_dump(config, sort_keys=False))
    t0 = time.time()
    fields = ["steps", "wall_s", "mean_distance", "full_episodes", "distances", "mean_residual"]
    with open(run / "curve.csv", "w", newline="") as f:
        writer = _Writer(f, fields)
        writer.writeheader()
        base = evaluate(None, args.env, wrapper, None, args.eval_seeds, residual=False)
        writer.writerow({
            "steps": 0, "wall_s": 0.0, "mean_distance": round(float(np.mean([r["distance"] for r in base])), 3),
            "full_episodes": sum(not r["fell"] for r in base),
            "distances": " ".join(f"{r['distance']:.2f}" for r in base),
            "mean_residual": 0.0,
        })  # fmt: skip
        f.flush()
        callback = EvalKeepBest(run, args.env, wrapper, args.eval_seeds, args.eval_every, writer, t0)
        model.learn(args.steps, callback=callback)
    model.save(run / f"{args.env}.zip")
    venv.save(str(run / args.env / "vecnormalize.pkl"))
    summary = {"wall_s": round(time.time() - t0, 1), "best_mean_distance": callback.best}
    (run / "summary.json").write_text(json.dumps(summary))


if __name__ == "__main__":
    main()
