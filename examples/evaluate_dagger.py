"""A DAgger student alone beside its teacher on the same reset seeds (default: the first 10 held-out seeds), no aid.

The student (a DAgger or PPO model zip) acts on the env's own observation with no controller anywhere in the loop;
the teacher is BalancedGait or a residual walker (``tree_agents.dagger.make_teacher``). Per agent: distance per
episode, falls, episode lengths, the gait lab's word, cadence, step length, step-length symmetry index and the
left/right duty factors, and the student's share of the teacher's distance.

    python examples/evaluate_dagger.py runs/bg/best.zip --teacher balanced-gait
    python examples/evaluate_dagger.py runs/res/best.zip --teacher pretrained/ppo/HumanoidWalk-v1_2

``--residual R.zip --over S.zip --scale 0.15`` adds a residual PPO that ``examples/finetune_student.py
--residual-scale`` trained over a frozen student: ``clip(student + scale * clip(residual, -1, 1), -1, 1)``, two
nets and no controller.
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Any

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from humanoid_walk_env.metrics import WalkingMetrics
from humanoid_walk_env.seeds import held_out_seeds


class StudentPlusResidual:
    """A frozen student plus a residual PPO over it, as ``ResidualActions`` combined them in training.

    :param student: the student (``predict``)
    :param residual: the residual PPO (``predict`` on the same observation)
    :param scale: the residual's reach, in the env's normalised action units
    """

    def __init__(self, student: Any, residual: Any, scale: float) -> None:
        self.student, self.residual, self.scale = student, residual, float(scale)

    def predict(self, obs: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True):
        base = self.student.predict(obs, deterministic=True)[0]
        correction = np.clip(self.residual.predict(obs, deterministic=True)[0], -1.0, 1.0)
        return np.clip(base + self.scale * correction, -1.0, 1.0), state


def play(act: Any, env: gym.Env, seed: int, stateful: bool) -> Any:
    """One greedy episode of ``act`` (a model or a controller); its EpisodeRecord."""
    base = env.unwrapped
    metrics = WalkingMetrics(base.dt, base.total_mass)
    obs, info = env.reset(seed=seed)
    metrics.start([info])
    state, start = None, np.ones(1, dtype=bool)
    while True:
        action, state = act.predict(obs, state=state if stateful else None, episode_start=start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, info = env.step(action)
        _, ended = metrics.update(
            [{**info, "TimeLimit.truncated": truncated and not terminated}], [terminated or truncated]
        )
        if ended:
            return ended[0]


def summary(records: list, dt: float) -> dict[str, Any]:
    """The figures of one agent's episodes; ``dt`` (s per control step) turns distance into speed."""
    gaits = [r.gait for r in records if r.gait is not None]

    def values(name: str) -> list[float]:
        return [float(getattr(g, name)) for g in gaits if getattr(g, name) is not None]

    def si(r: Any) -> float | None:
        value = None if r.gait is None else r.gait.step_length_si
        return None if value is None else round(float(value), 1)

    figures: dict[str, Any] = {
        "distances": [round(r.distance, 2) for r in records],
        "mean_distance": float(np.mean([r.distance for r in records])),
        # Mean forward speed per episode (distance over the episode's own duration), m/s.
        "mean_speed": float(np.mean([r.distance / (r.length * dt) for r in records])),
        "falls": int(sum(r.fell for r in records)),
        "lengths": [int(r.length) for r in records],
        "gaits": [r.gait.gait if r.gait is not None else "n/a" for r in records],
        "step_length_si_each": [si(r) for r in records],
    }
    for name in ("cadence", "step_length", "step_length_si", "duty_factor_left", "duty_factor_right"):
        figures[name] = float(np.mean(values(name))) if values(name) else None
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("students", nargs="*", help="model zips (DAgger, or PPO fine-tuned from a student)")
    parser.add_argument("--teacher", default="balanced-gait", help="balanced-gait, or a residual run folder")
    parser.add_argument("--seeds", type=int, nargs="+", default=held_out_seeds(10))
    parser.add_argument("--env", default="HumanoidWalk-v1")
    parser.add_argument("--json", help="write the figures here too")
    parser.add_argument("--residual", nargs="*", default=[], help="residual PPO zips trained over --over")
    parser.add_argument("--over", help="the frozen student the --residual zips were trained over")
    parser.add_argument("--scale", type=float, default=0.15, help="the residuals' scale")
    args = parser.parse_args()
    from stable_baselines3 import PPO

    from tree_agents.dagger import DAgger, make_teacher

    env = gym.make(args.env, **BalancedGait.env_kwargs())
    dt = float(env.unwrapped.dt)
    spec = "balanced-gait" if args.teacher == "balanced-gait" else {"residual": {"folder": args.teacher}}
    out: dict[str, Any] = {"seeds": args.seeds, "env": args.env, "aid": "no aid"}
    start = time.perf_counter()
    teacher = make_teacher(spec, env)
    out["teacher"] = {"name": args.teacher, **summary([play(teacher, env, s, True) for s in args.seeds], dt)}
    for path in args.students:
        try:
            model = DAgger.load(path, device="cpu")
        except (KeyError, ValueError, TypeError):
            model = PPO.load(path, device="cpu")
        figures = summary([play(model, env, s, False) for s in args.seeds], dt)
        figures["share_of_teacher"] = figures["mean_distance"] / out["teacher"]["mean_distance"]
        out[path] = figures
    if args.residual and not args.over:
        raise ValueError("--over: the student the --residual zips were trained over is needed")
    for path in args.residual:
        agent = StudentPlusResidual(DAgger.load(args.over, device="cpu"), PPO.load(path, device="cpu"), args.scale)
        figures = summary([play(agent, env, s, False) for s in args.seeds], dt)
        figures["share_of_teacher"] = figures["mean_distance"] / out["teacher"]["mean_distance"]
        out[f"{path} over {args.over}"] = figures
    out["wall_s"] = time.perf_counter() - start
    text = json.dumps(out, indent=1)
    print(text)
    if args.json:
        with open(args.json, "w") as stream:
            stream.write(text)


if __name__ == "__main__":
    main()
