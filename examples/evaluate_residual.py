"""Residual learners over BalancedGait beside BalancedGait alone (residual 0), on the same fresh reset seeds, no aid.

Each run folder is one that ``examples/residual_learning_curve.py`` wrote; its ``best_model.zip`` (kept by the
evaluation seeds during training) is played greedy, with its ``best_vecnormalize.pkl``, on ``--seeds`` (use seeds
not used in training or in the model's selection). One Markdown row per run and one for BalancedGait alone:
distance, speed, full episodes, the gait lab's word, cadence, step length and cost of transport (joint work).

    python examples/evaluate_residual.py logs/residual/ppo/HumanoidWalk-v1_1 logs/residual/ppo/HumanoidWalk-v1_2 \
        --seeds 2001 2002 2003 2004 2005
"""

from __future__ import annotations

import argparse
import pickle
from pathlib import Path

import gymnasium as gym
import numpy as np
import yaml

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines.residual import wrap_residual
from humanoid_walk_env.metrics import WalkingMetrics


def play(run: Path | None, env_id: str, wrapper: dict, env_kwargs: dict, seed: int, model_name: str):
    """One greedy episode; ``run`` None plays residual 0 (BalancedGait alone). Returns its EpisodeRecord."""
    from stable_baselines3 import PPO, SAC

    env = wrap_residual(gym.make(env_id, **env_kwargs), **wrapper)
    model = norm = None
    if run is not None:
        algo = PPO if run.parent.name == "ppo" else SAC
        model = algo.load(run / f"{model_name}.zip", device="cpu")
        stats = run / ("best_vecnormalize.pkl" if model_name == "best_model" else f"{env_id}/vecnormalize.pkl")
        with open(stats, "rb") as f:
            norm = pickle.load(f)
    base = env.unwrapped
    metrics = WalkingMetrics(base.dt, base.total_mass)
    obs, info = env.reset(seed=seed)
    metrics.start([info])
    while True:
        if model is None:
            action = np.zeros(env.action_space.shape, dtype=np.float32)
        else:
            action, _ = model.predict(norm.normalize_obs(obs), deterministic=True)
        obs, _, terminated, truncated, info = env.step(action)
        end = {**info, "TimeLimit.truncated": truncated and not terminated}
        _, ended = metrics.update([end], [terminated or truncated])
        if ended:
            env.close()
            return ended[0]


def row(label: str, records: list) -> str:
    dt = 1.0 / 60.0
    distance = np.array([r.distance for r in records])
    seconds = sum(r.length for r in records) * dt
    full = sum(not r.fell for r in records)
    gaits = [r.gait for r in records if r.gait is not None]
    words = sorted({g.gait for g in gaits})

    def mean(name: str) -> float:
        values = [getattr(g, name) for g in gaits if isinstance(getattr(g, name), (int, float))]
        return float(np.nanmean(values)) if values else float("nan")

    cot = float(np.nanmean([r.cost_of_transport for r in records]))
    return (
        f"| {label} | {' '.join(f'{d:.1f}' for d in distance)} | {distance.sum() / seconds:.2f} | "
        f"{full} / {len(records)} | {'/'.join(words) or '-'} | {mean('cadence'):.0f} | {mean('step_length'):.2f} | "
        f"{cot:.2f} |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", type=Path, nargs="+", help="run folders <out>/<algo>/<env>_<n>")
    parser.add_argument("--seeds", type=int, nargs="+", default=[2001, 2002, 2003, 2004, 2005])
    parser.add_argument("--model", default="best_model", help="best_model (default) or the env id (the last)")
    args = parser.parse_args()
    first = args.runs[0]
    env_id = first.name.rsplit("_", 1)[0]
    config = yaml.safe_load((first / env_id / "config.yml").read_text())
    wrapper = config["env_wrapper"][0]["baselines.residual.wrap_residual"]
    print(f"{env_id}, no aid, greedy, reset seeds {args.seeds}, episodes of at most 1,000 control steps (16.7 s)\n")
    print("| agent | distance per episode (m) | m/s | full episodes | gait | cadence (steps/min) | step (m) | CoT |")
    print("|---|---|---|---|---|---|---|---|")
    alone = [play(None, env_id, wrapper, config["env_kwargs"], s, args.model) for s in args.seeds]
    print(row("BalancedGait alone (residual 0)", alone), flush=True)
    for run in args.runs:
        run_config = yaml.safe_load((run / env_id / "config.yml").read_text())
        run_wrapper = run_config["env_wrapper"][0]["baselines.residual.wrap_residual"]
        records = [play(run, env_id, run_wrapper, run_config["env_kwargs"], s, args.model) for s in args.seeds]
        print(row(f"{run.parent.name} residual, seed {run_config.get('seed')} ({run.name})", records), flush=True)


if __name__ == "__main__":
    main()
