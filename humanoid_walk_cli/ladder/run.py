"""The aid ladder: one agent evaluated at a descending list of balance-aid levels, to measure how much
help it needs. At each level (kp in N*m, kd = kp / 10, the yaw aid scaled alike: ``env.set_assist``) it
runs deterministic episodes of up to 1,000 control steps from different seeds and reports distance,
episode length, falls per minute, velocity and the aid's reliance. The *lowest walking level* is the
lowest level of the unbroken run from the top at which every episode lasts the full 1,000 steps
without a fall and the mean velocity is at least 0.5 m/s (falling forward is not walking)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_cli.stats import interval_kind, runs_measured, seed_interval

if TYPE_CHECKING:
    from stable_baselines3.common.vec_env import VecEnv

#: The issue's default levels (N*m): from the aid every walker had down to none.
DEFAULT_LEVELS: tuple[float, ...] = (1500.0, 1000.0, 600.0, 400.0, 200.0, 100.0, 50.0, 0.0)
#: ``compare --quick``'s shorter ladder.
QUICK_LEVELS: tuple[float, ...] = (1500.0, 400.0, 0.0)
#: A level is walked when the mean velocity reaches this (m/s) ...
WALKING_VELOCITY = 0.5
#: ... and every episode lasts this many control steps without a fall.
WALKING_STEPS = 1000


def check_levels(levels: Sequence[Any], argument: str = "--levels") -> list[float]:
    """The levels as floats, highest first, each once.

    :param levels: aid levels, kp in N*m
    :param argument: the option's name, for the message
    :raises UsageError: an empty list, or a level that is negative, NaN, infinite or not a number
    """
    out: list[float] = []
    for level in levels:
        try:
            value = float(level)
        except (TypeError, ValueError):
            raise UsageError(f"{argument}: aid levels must be numbers >= 0 (kp, N m), got {level!r}") from None
        if not math.isfinite(value) or value < 0.0:
            raise UsageError(f"{argument}: aid levels must be finite numbers >= 0 (kp, N m), got {level!r}")
        out.append(value)
    if not out:
        raise UsageError(f"{argument}: give at least one aid level")
    return sorted(set(out), reverse=True)


@dataclass(frozen=True)
class Rung:
    """One aid level's episodes.

    :param level: kp, N*m
    :param distances: per episode, metres
    :param lengths: per episode, control steps
    :param falls: per episode, True if it ended in a fall
    :param velocities: per episode, distance / duration, m/s
    :param reliance: per episode, the aid's mean |roll/pitch torque| / (m g h)
    """

    level: float
    distances: list[float]
    lengths: list[int]
    falls: list[bool]
    velocities: list[float]
    reliance: list[float]

    @property
    def walks(self) -> bool:
        """Every episode full length without a fall, and the mean velocity >= WALKING_VELOCITY."""
        return (
            bool(self.lengths)
            and not any(self.falls)
            and min(self.lengths) >= WALKING_STEPS
            and float(np.mean(self.velocities)) >= WALKING_VELOCITY
        )

    def falls_per_min(self, dt: float) -> float:
        """Falls per minute of simulated time over the level's episodes.

        :param dt: seconds per control step
        """
        minutes = sum(self.lengths) * dt / 60.0
        return sum(self.falls) / minutes if minutes > 0 else math.nan


@dataclass
class Ladder:
    """One agent's ladder.

    :param algo: the algo name
    :param env_id: the env id
    :param dt: seconds per control step
    :param toppling_stiffness: m g h of the body, N*m
    :param rungs: one per level, highest first
    """

    algo: str
    env_id: str
    dt: float
    toppling_stiffness: float
    rungs: list[Rung] = field(default_factory=list)

    @property
    def lowest_walking_level(self) -> float | None:
        """The lowest level of the unbroken walking run from the top; None if it does not walk at the top."""
        lowest = None
        for rung in self.rungs:
            if not rung.walks:
                break
            lowest = rung.level
        return lowest

    def rows(self) -> list[dict[str, Any]]:
        """One dict per level: IQM over the episodes and its interval (``stats.seed_interval``: the episodes' range
        below 5, a 95% bootstrap interval from 5; ``<key>_interval`` says which)."""
        out = []
        for rung in self.rungs:
            row: dict[str, Any] = {
                "algo": self.algo,
                "env_id": self.env_id,
                "level": rung.level,
                "level_mgh": rung.level / self.toppling_stiffness,
                "episodes": len(rung.lengths),
            }
            for key, values in (
                ("distance", rung.distances),
                ("episode_length", rung.lengths),
                ("velocity", rung.velocities),
                ("reliance", rung.reliance),
            ):
                point, low, high = seed_interval([float(v) for v in values])
                row[f"{key}_iqm"], row[f"{key}_low"], row[f"{key}_high"] = float(point), float(low), float(high)
                row[f"{key}_interval"] = interval_kind(runs_measured([float(v) for v in values]))
            row["falls_per_min"] = rung.falls_per_min(self.dt)
            row["walks"] = rung.walks
            out.append(row)
        return out

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON (``summary.json``, ``ladder.json``)."""
        return {
            "algo": self.algo,
            "env_id": self.env_id,
            "dt": self.dt,
            "toppling_stiffness": self.toppling_stiffness,
            "lowest_walking_level": self.lowest_walking_level,
            "rungs": [asdict(r) for r in self.rungs],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Ladder:
        """The inverse of ``to_dict``."""
        rungs = [Rung(**r) for r in data["rungs"]]
        return cls(data["algo"], data["env_id"], float(data["dt"]), float(data["toppling_stiffness"]), rungs)


def first_episodes(agent: Any, venv: VecEnv, n_episodes: int, seed: int) -> list[Any]:
    """The first episode of each env, over as many seeded rounds as ``n_episodes`` needs (env i of round r
    is seeded ``seed + r * n_envs + i``); deterministic actions.

    :param agent: anything with SB3's ``predict``
    :param venv: the VecEnv, its aid already set
    :param n_episodes: episodes wanted
    :param seed: the first seed
    :return: ``EpisodeRecord``s with the aid's account
    """
    from humanoid_walk_env.metrics import WalkingMetrics
    from humanoid_walk_sb3.env_facts import dt_and_mass, reset_infos, toppling_stiffness

    dt, mass = dt_and_mass(venv)
    n = venv.num_envs
    records: list[Any] = []
    for round_index in range(math.ceil(n_episodes / n)):
        metrics = WalkingMetrics(dt, mass, n_envs=n, toppling_stiffness=toppling_stiffness(venv))
        venv.seed(seed + round_index * n)
        obs = venv.reset()
        metrics.start(reset_infos(venv))
        first: list[Any] = [None] * n
        state, episode_start = None, np.ones(n, dtype=bool)
        while any(f is None for f in first):
            action, state = agent.predict(obs, state=state, episode_start=episode_start, deterministic=True)
            obs, _, dones, infos = venv.step(action)
            _, ended = metrics.update(infos, dones, reset_infos(venv))
            ended_iter = iter(ended)
            for i in np.flatnonzero(dones):
                record = next(ended_iter)
                if first[i] is None:
                    first[i] = record
            episode_start = dones
        records.extend(first)
    return records[:n_episodes]


def run_ladder(
    agent: Any,
    venv: VecEnv,
    levels: Sequence[float],
    episodes: int,
    seed: int = 0,
    algo: str = "",
    env_id: str = "",
    prepare: Callable[[VecEnv], Any] | None = None,
) -> Ladder:
    """Evaluate ``agent`` at every level.

    :param agent: anything with SB3's ``predict``
    :param venv: envs built with ``balance_assist=True`` (so every level, 0 included, steps alike)
    :param levels: kp levels (checked by ``check_levels``)
    :param episodes: episodes per level, >= 1 (from seeds ``seed``, ``seed + 1``, ...)
    :param seed: the first seed
    :param algo: the agent's name, for the record
    :param env_id: the env id, for the record
    :param prepare: called with the venv after each level is set (e.g. a learner's ``set_env``)
    """
    if episodes < 1:
        raise UsageError(f"--episodes: must be >= 1, got {episodes}")
    if not venv.has_attr("set_assist"):
        raise UsageError("the ladder needs HumanoidWalkEnv envs (they have set_assist)")
    if not all(venv.get_attr("balance_assist")):
        raise UsageError("the ladder needs envs built with balance_assist=True (so kp can be set)")
    dt = float(venv.get_attr("dt", indices=[0])[0])
    mgh = float(venv.get_attr("toppling_stiffness", indices=[0])[0])
    ladder = Ladder(algo, env_id, dt, mgh)
    for level in check_levels(levels):
        venv.env_method("set_assist", level, level / 10.0)
        if prepare is not None:
            prepare(venv)
        records = first_episodes(agent, venv, episodes, seed)
        ladder.rungs.append(
            Rung(
                level=level,
                distances=[float(r.distance) for r in records],
                lengths=[int(r.length) for r in records],
                falls=[bool(r.fell) for r in records],
                velocities=[float(r.distance) / (r.length * dt) if r.length else math.nan for r in records],
                reliance=[float(r.assist_reliance) for r in records],
            )
        )
    return ladder


def pooled_ladders(dicts: Sequence[dict[str, Any]]) -> list[Ladder]:
    """One ladder per (env, algo) with the episodes of several runs (seeds) pooled level by level.

    :param dicts: ``Ladder.to_dict`` of each run
    """
    pooled: dict[tuple[str, str], Ladder] = {}
    for data in dicts:
        ladder = Ladder.from_dict(data)
        key = (ladder.env_id, ladder.algo)
        if key not in pooled:
            pooled[key] = ladder
            continue
        by_level = {r.level: r for r in pooled[key].rungs}
        for rung in ladder.rungs:
            old = by_level.get(rung.level)
            by_level[rung.level] = rung if old is None else Rung(
                rung.level,
                old.distances + rung.distances,
                old.lengths + rung.lengths,
                old.falls + rung.falls,
                old.velocities + rung.velocities,
                old.reliance + rung.reliance,
            )
        pooled[key].rungs = [by_level[level] for level in sorted(by_level, reverse=True)]
    return list(pooled.values())


def describe_level(level: float | None, toppling_stiffness: float) -> str:
    """``"400 N m (1.12 m g h)"``, or ``"does not walk"``.

    :param level: a lowest walking level, or None
    :param toppling_stiffness: m g h, N*m
    """
    if level is None:
        return "does not walk at any level"
    if level == 0.0:
        return "0 (no aid)"
    return f"{level:.0f} N m ({level / toppling_stiffness:.2f} m g h)"
