"""The search for a human stride over BalancedGait's settings: the coordinates it moves, one scored episode at a
commanded speed, the score, and a separable CMA-ES over them (``cmaes.SepCMA``; ``humanoid-walk tune-gait``).

One candidate is run at each commanded speed (default 1.4, 1.1, 0.8 m/s) on two of the search seeds per
generation (in turn); a candidate that falls early at the first speed is not run further (its other runs count as
falls). The score prefers, in order: no fall, the speed on target, a cadence at most 118 steps/min, steps as long
as an adult's at that speed, a low cost of transport, no sideways drift (:func:`score`). The coordinates are in the
search's own units (one unit of :data:`COORDINATES` per setting), 0 at the starting settings, within bounds.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable, Sequence
from typing import Any

import cmaes
import gymnasium as gym
import numpy as np

from baselines._settings import check_number
from baselines.balanced_gait import BalancedGait
from baselines.gait_gains import BalancedGaitGains
from humanoid_walk_env.metrics import GaitCycleRecorder
from humanoid_walk_env.seeds import refuse_held_out
from humanoid_walk_sb3.runner import run_policy

#: What the CMA-ES moves: (setting, index in a tuple or None, one unit of the search, lowest, highest).
COORDINATES = (
    ("swing_seconds", None, 0.03, 0.02, 0.4), ("swing_seconds_per_speed", None, 0.05, -0.1, 0.4),
    ("max_swing_seconds", None, 0.06, 0.35, 0.9), ("swing_hip", 0, 0.06, -1.2, 0.2), ("swing_hip", 1, 0.06, -1.2, 0.2),
    ("swing_hip_per_speed", None, 0.05, -0.2, 0.6), ("c_d", None, 0.05, 0.0, 1.0), ("c_v", None, 0.04, 0.0, 0.6),
    ("c_d_lateral", None, 0.06, 0.0, 1.5), ("c_v_lateral", None, 0.04, 0.0, 1.0), ("swing_knee", 0, 0.1, -2.0, -0.2),
    ("stance_knee", None, 0.04, -0.6, 0.0), ("swing_ankle", 0, 0.08, -0.8, 0.4), ("swing_ankle", 1, 0.08, -0.8, 0.4),
    ("stance_ankle", None, 0.03, -0.3, 0.3), ("lean", None, 0.03, -0.3, 0.3), ("lean_per_speed", None, 0.03, -0.1, 0.4),
    ("k_torso", None, 0.1, 0.3, 3.0), ("kd_torso", None, 5.0, 5.0, 150.0), ("hip_damping_cancel", None, 0.08, 0.0, 1.0),
    ("double_seconds", None, 0.015, 0.0, 0.15), ("push_off", None, 0.04, -0.3, 0.4),
    ("swing_comp", None, 0.05, 0.0, 1.0), ("k_speed_integral", None, 0.1, 0.0, 2.0),
    ("stance_push", None, 0.03, -0.3, 0.3), ("step_width", None, 0.02, 0.0, 0.2),
    ("speed_integral_limit", None, 0.05, 0.02, 1.0), ("speed_integral_behind", None, 0.1, 0.0, 1.0),
    ("swing_knee", 1, 0.05, -0.8, 0.0), ("swing_hip_lateral", 0, 0.02, -0.3, 0.1),
    ("swing_hip_lateral", 1, 0.02, -0.3, 0.1),
)  # fmt: skip

#: Control steps of start-up left out of the steady speed (3 s).
STARTUP_STEPS = 180


def _base(start: BalancedGaitGains, name: str, index: int | None) -> float:
    value = getattr(start, name)
    return float(value if index is None else value[index])


def bounds(start: BalancedGaitGains) -> np.ndarray:
    """The coordinates' bounds around ``start`` (0 there), shape (n, 2), in the search's units (:func:`to_gains`
    clips to them)."""
    return np.array([[(lo - _base(start, n, i)) / u, (hi - _base(start, n, i)) / u] for n, i, u, lo, hi in COORDINATES])


def to_gains(start: BalancedGaitGains, x: np.ndarray) -> BalancedGaitGains:
    """The settings at coordinates ``x`` (0 = ``start``), clipped to :data:`COORDINATES`' bounds."""
    changes: dict[str, Any] = {}
    for (name, index, unit, lo, hi), xi in zip(COORDINATES, x):
        value = float(min(max(_base(start, name, index) + unit * xi, lo), hi))
        if index is None:
            changes[name] = value
        else:
            current = list(changes.get(name, getattr(start, name)))
            current[index] = value
            changes[name] = tuple(current)
    if "stance_push" in changes and changes["stance_push"] != 0.0 and start.stance_push_after == 0.0:
        changes["stance_push_after"] = 0.25  # late stance: a quarter second in (a stance lasts about half a second)
    return dataclasses.replace(start, **changes)


class SteadySpeed(gym.Wrapper):
    """Keeps the torso's x at ``after`` control steps of each episode, to measure the speed after the start-up;
    hands every step's joint angles to a gait-cycle recorder when given one. A reset starts the count again."""

    def __init__(self, env: gym.Env, after: int, recorder: GaitCycleRecorder | None = None) -> None:
        super().__init__(env)
        self.after, self.steps, self.x_after, self.recorder = after, 0, None, recorder

    def reset(self, **kwargs):
        self.steps, self.x_after = 0, None
        return self.env.reset(**kwargs)

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.steps += 1
        if self.steps == self.after:
            self.x_after = info["x_position"]
        if self.recorder is not None:
            self.recorder.record(self.env.unwrapped.joint_positions(), info)
        return obs, reward, terminated, truncated, info


def evaluate(gains: BalancedGaitGains, speed: float, seed: int, steps: int = 600,
             recorder: GaitCycleRecorder | None = None, physics_rate_power: bool = False) -> dict:  # fmt: skip
    """One episode of ``steps`` control steps at ``speed`` from reset ``seed`` on HumanoidWalk-v1, no aid: what
    the search scores. ``velocity`` is the distance over the time after the start-up, for an episode that did not
    fall (else the distance over the episode's time).

    :param gains: the settings
    :param speed: target speed, m/s
    :param seed: reset seed
    :param steps: control steps (60 per second)
    :param recorder: records the joint angles (the gait-cycle figure)
    :param physics_rate_power: the cost of transport from the power at every physics step (the honest one; the
        default samples it at the end of each control step, which reads lower)
    """
    kwargs = BalancedGait.env_kwargs(gains) | ({"physics_rate_power": True} if physics_rate_power else {})
    env = SteadySpeed(gym.make("HumanoidWalk-v1", max_episode_steps=steps, **kwargs), STARTUP_STEPS, recorder)
    gait = BalancedGait(env, gains=gains, target_speed=speed, sensing=False)  # the nominal ground, told
    metrics = run_policy(gait, env, n_steps=steps, seed=seed)
    env.close()
    ep, dt = metrics.episodes[0], env.unwrapped.dt
    steady = None
    if not ep.fell and env.x_after is not None and ep.length > STARTUP_STEPS:
        steady = (ep.distance - env.x_after) / ((ep.length - STARTUP_STEPS) * dt)
    out = {"speed": speed, "seed": seed, "fell": ep.fell, "steps": ep.length, "distance": ep.distance,
           "velocity": steady if steady is not None else ep.distance / (ep.length * dt),
           "cot": ep.cost_of_transport}  # fmt: skip
    for name in ("gait", "cadence", "step_length", "step_width", "duty_factor", "flight", "heading_drift"):
        out[name] = None if ep.gait is None else getattr(ep.gait, name)
    return out


def score(runs: list[dict], steps: int, stride_per_speed: float | None = None, cadence_weight: float = 0.2) -> float:
    """Higher is better: no fall first, then speed on target, cadence <= 118, long steps, cost, no sideways drift.

    :param runs: :func:`evaluate`'s results
    :param steps: the episodes' control steps
    :param stride_per_speed: the step length asked for, metres per m/s of command (None: 0.22 + 0.32 v)
    :param cadence_weight: the cost of each step/min above 118
    """
    total = 0.0
    for r in runs:
        if r["fell"] or r["cadence"] is None:
            total += -100.0 + 50.0 * r["steps"] / steps
            continue
        total -= 20.0 * abs(r["velocity"] / r["speed"] - 1.0)
        total -= cadence_weight * max(0.0, r["cadence"] - 118.0)
        wanted = 0.22 + 0.32 * r["speed"] if stride_per_speed is None else stride_per_speed * r["speed"]
        total -= 30.0 * max(0.0, wanted - (r["step_length"] or 0.0))  # 0.67 m (0.63 m) at 1.4 m/s
        total -= 2.0 * max(0.0, (r["cot"] if math.isfinite(r["cot"]) else 5.0) - 0.7)
        total -= 0.0 if r["gait"] == "walk" else 5.0
        total -= 100.0 * max(0.0, abs(r["heading_drift"] or 0.0) - 0.02)  # 0.1 m per 5 m is free
    return total / len(runs)


def as_json(gains: BalancedGaitGains) -> dict[str, Any]:
    """The settings as JSON (the servo gains left out: one set for every stride)."""
    return {f.name: getattr(gains, f.name) for f in dataclasses.fields(gains) if f.name not in ("kp", "kd")}


def from_json(line: str) -> BalancedGaitGains:
    """The settings of one JSON line of a search (its ``"gains"``), over the human stride's.

    :raises ValueError: a line that is not such JSON, or a setting BalancedGaitGains refuses
    """
    try:
        d = json.loads(line)["gains"]
    except (json.JSONDecodeError, KeyError, TypeError) as error:
        raise ValueError(f"not a search line with 'gains': {line[:80]!r} ({error})") from None
    return dataclasses.replace(
        BalancedGaitGains.human_stride(), **{k: tuple(v) if isinstance(v, list) else v for k, v in d.items()}
    )


@dataclasses.dataclass(frozen=True)
class StrideSearch:
    """A search's settings.

    :param seeds: reset seeds to score on (two per generation, in turn); never the held-out ones
    :param speeds: commanded speeds each candidate walks at, m/s (the first decides an early stop)
    :param steps: control steps per episode
    :param generations: CMA-ES generations
    :param popsize: candidates per generation
    :param sigma: the first step size, in the coordinates' units
    :param rng: the CMA-ES's seed
    :param cadence_weight: score lost per step/min above 118
    """

    seeds: tuple[int, ...] = (100, 101, 102, 103, 104)
    speeds: tuple[float, ...] = (1.4, 1.1, 0.8)
    steps: int = 600
    generations: int = 12
    popsize: int = 10
    sigma: float = 0.6
    rng: int = 0
    cadence_weight: float = 0.2

    def __post_init__(self) -> None:
        refuse_held_out(self.seeds, "seeds")
        if not self.seeds or not self.speeds:
            raise ValueError("seeds and speeds must each name at least one value")
        for name, low in (("steps", STARTUP_STEPS + 1), ("generations", 1), ("popsize", 2)):
            check_number(getattr(self, name), name, low=low, integer=True)
        check_number(self.sigma, "sigma", low=0.0, above=True)
        for v in self.speeds:
            check_number(v, "speeds", low=0.0, high=3.0, above=True)

    def generation_seeds(self, generation: int) -> list[int]:
        """The (up to two) seeds of one generation: the search's seeds in turn."""
        return [self.seeds[(2 * generation + i) % len(self.seeds)] for i in range(min(2, len(self.seeds)))]


def score_candidate(gains: BalancedGaitGains, search: StrideSearch, seeds: Sequence[int]) -> tuple[float, list]:
    """A candidate's score over the search's speeds and ``seeds``, and its runs: one that falls in the first half
    of an episode at the first speed is stopped there, and the runs not made count as early falls."""
    runs: list[dict] = []
    for speed in search.speeds:
        for seed in seeds:
            runs.append(evaluate(gains, speed, seed, search.steps))
            if speed == search.speeds[0] and runs[-1]["fell"] and runs[-1]["steps"] < search.steps // 2:
                n_runs = len(search.speeds) * len(seeds)
                made = score(runs, search.steps, 0.45, search.cadence_weight) * len(runs) / n_runs
                return made - 100.0 * (n_runs - len(runs)) / n_runs, runs
    return score(runs, search.steps, 0.45, search.cadence_weight), runs


def search_stride(start: BalancedGaitGains, search: StrideSearch, log: Callable[[dict], None] = lambda line: None,
                  evaluate_candidate: Callable | None = None) -> tuple[BalancedGaitGains, float]:  # fmt: skip
    """A separable CMA-ES (``cmaes.SepCMA``, Ros and Hansen 2008) over :data:`COORDINATES` from ``start``.

    :param start: the settings at coordinates 0
    :param search: the search's settings
    :param log: called with every candidate's line (``generation``, ``candidate``, ``seeds``, ``score``, ``runs``,
        ``gains``) and each generation's (``"mean": true``, the mean's ``gains``, the ``best`` score)
    :param evaluate_candidate: ``(gains, search, seeds) -> (score, runs)``; default :func:`score_candidate`
    :return: the best candidate's settings and score (each on its own generation's seeds)
    """
    scored = evaluate_candidate or score_candidate
    # No bounds for the CMA-ES itself: a candidate beyond a setting's bound is clipped to it (to_gains), so a
    # setting that starts at its bound (swing_comp, step_width, the integral term: 0) stays there for about half
    # the candidates. Bounds passed to SepCMA resample inside them instead, which moved every candidate off those.
    es = cmaes.SepCMA(mean=np.zeros(len(COORDINATES)), sigma=search.sigma, seed=search.rng,
                      population_size=search.popsize)  # fmt: skip
    best, best_score = start, -math.inf
    for generation in range(search.generations):
        seeds, told = search.generation_seeds(generation), []
        for k in range(es.population_size):
            x = es.ask()
            gains = to_gains(start, x)
            value, runs = scored(gains, search, seeds)
            told.append((x, -value))  # the CMA-ES minimises
            if value > best_score:
                best, best_score = gains, value
            log({"generation": generation, "candidate": k, "seeds": seeds, "score": value, "runs": runs,
                 "gains": as_json(gains)})  # fmt: skip
        es.tell(told)
        log({"generation": generation, "mean": True, "best": -min(c for _, c in told),
             "gains": as_json(to_gains(start, es.mean))})  # fmt: skip
    return best, best_score
