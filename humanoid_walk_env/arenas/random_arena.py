"""A randomising arena: every episode a new ground (friction, slope, maybe a patch of ice) and new pushes, drawn
from the env's generator at ``reset(seed=...)``, so an episode replays from its seed (and after a pickle).

For training under perturbation (``HumanoidWalkPerturbed-v2``). The robustness protocol (``humanoid-walk
robustness``) stays the fixed, comparable test: it sets each perturbation itself on a fixed arena.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from pybullet_utils.bullet_client import BulletClient

from humanoid_walk_env.arenas.arena import Arena, ArenaInWorld
from humanoid_walk_env.arenas.friction_schedule import FrictionScheduleHook
from humanoid_walk_env.arenas.pushes import Push, PushHook
from humanoid_walk_env.arenas.slope import MAX_SLOPE_DEG, plane_orientation, start_lift
from humanoid_walk_env.checks import check_int, check_number

#: How long a push lasts (s): short against a step (about 0.5 s), as a shove or a kick is.
PUSH_SECONDS = 0.2


def _interval(name: str, value: Any, low: float, high: float) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (low, high), got {value!r}") from None
    if not (math.isfinite(a) and math.isfinite(b) and low <= a <= b <= high):
        raise ValueError(f"{name} must satisfy {low:g} <= low <= high <= {high:g}, got {value!r}")
    return a, b


class RandomArena(Arena):
    """Draws each episode's ground and pushes from the env's generator at every reset.

    Per episode: the ground's friction uniform in ``friction``; with probability ``ice_probability`` a patch of
    ice (friction ``ice_friction``) starting uniformly in ``ice_start_s`` and lasting uniformly ``ice_seconds``,
    then the episode's friction again (a ``friction_schedule``); a slope uniform in ``slope_deg``; ``pushes``
    pushes, each at a uniform time in ``push_times_s`` (so at any phase of the gait), horizontal in a uniform
    direction, of a uniform impulse in ``[0, max_push_impulse]`` N s delivered over 0.2 s at the centre of mass.
    ``episode`` holds the draw of the current episode.

    :param friction: (low, high) of the ground's friction, >= 0
    :param ice_probability: chance of an ice patch per episode, in [0, 1]
    :param ice_friction: the ice's friction, >= 0
    :param ice_start_s: (low, high) of its start, s after the reset
    :param ice_seconds: (low, high) of its length, s
    :param slope_deg: (low, high) of the slope, degrees (+x uphill), within +-30
    :param pushes: pushes per episode, >= 0
    :param max_push_impulse: the largest impulse, N s, >= 0
    :param push_times_s: (low, high) of the push times, s after the reset
    """

    options = (
        "friction", "ice_probability", "ice_friction", "ice_start_s", "ice_seconds", "slope_deg", "pushes",
        "max_push_impulse", "push_times_s",
    )  # fmt: skip

    def __init__(
        self,
        friction: Any = (0.1, 1.0),
        ice_probability: float = 0.25,
        ice_friction: float = 0.1,
        ice_start_s: Any = (1.0, 10.0),
        ice_seconds: Any = (1.0, 5.0),
        slope_deg: Any = (-5.0, 5.0),
        pushes: int = 2,
        max_push_impulse: float = 60.0,
        push_times_s: Any = (1.0, 15.0),
    ) -> None:
        super().__init__()  # the level plane of friction 1.0 at build; each episode draws its own
        self.friction = _interval("friction", friction, 0.0, math.inf)
        self.ice_probability = check_number("ice_probability", ice_probability, 0.0)
        if self.ice_probability > 1.0:
            raise ValueError(f"ice_probability must be in [0, 1], got {ice_probability!r}")
        self.ice_friction = check_number("ice_friction", ice_friction, 0.0)
        self.ice_start_s = _interval("ice_start_s", ice_start_s, 0.0, math.inf)
        self.ice_seconds = _interval("ice_seconds", ice_seconds, 0.0, math.inf)
        self.slope_deg = _interval("slope_deg", slope_deg, -MAX_SLOPE_DEG, MAX_SLOPE_DEG)
        self.n_pushes = check_int("pushes", pushes, 0, whole_floats=True)
        self.max_push_impulse = check_number("max_push_impulse", max_push_impulse, 0.0)
        self.push_times_s = _interval("push_times_s", push_times_s, 0.0, math.inf)

    @classmethod
    def of(cls, value: Mapping[str, Any] | None) -> RandomArena:  # type: ignore[override]
        value = dict(value or {})
        unknown = sorted(set(value) - set(cls.options))
        if unknown:
            raise ValueError(f"arena (random): unknown option(s) {unknown}; allowed: {list(cls.options)}")
        return cls(**value)

    @property
    def needs_substeps(self) -> bool:
        return True  # pushes and ice may come in any episode

    def draw(self, rng: np.random.Generator) -> dict[str, Any]:
        """One episode's ground and pushes (the order of the draws is part of the replay: keep it)."""
        friction = float(rng.uniform(*self.friction))
        slope = float(rng.uniform(*self.slope_deg))
        schedule: tuple[tuple[float, float], ...] = ()
        if rng.uniform() < self.ice_probability:
            start = float(rng.uniform(*self.ice_start_s))
            schedule = ((start, self.ice_friction), (start + float(rng.uniform(*self.ice_seconds)), friction))
        pushes = []
        for _ in range(self.n_pushes):
            t = float(rng.uniform(*self.push_times_s))
            angle = float(rng.uniform(-math.pi, math.pi))
            impulse = float(rng.uniform(0.0, self.max_push_impulse))
            force = impulse / PUSH_SECONDS
            pushes.append(Push(t, (force * math.cos(angle), force * math.sin(angle), 0.0), PUSH_SECONDS))
        pushes.sort(key=lambda p: p.time_s)
        return {"ground_friction": friction, "ground_slope": slope, "friction_schedule": schedule,
                "pushes": tuple(pushes)}  # fmt: skip

    def build(self, client: BulletClient, body: Any, ground_id: int, physics_hz: float) -> RandomArenaInWorld:
        return RandomArenaInWorld(self, client, body, ground_id, physics_hz)

    def __repr__(self) -> str:
        names = {"pushes": "n_pushes"}
        args = ", ".join(f"{k}={getattr(self, names.get(k, k))!r}" for k in self.options)
        return f"{type(self).__name__}({args})"


class RandomArenaInWorld(ArenaInWorld):
    """A random arena in one env's client: the hooks are built once and given each episode's draw."""

    def __init__(self, arena: RandomArena, client: BulletClient, body: Any, ground_id: int, physics_hz: float):
        super().__init__(arena, client, body, ground_id, physics_hz)
        self.random_arena = arena
        self._body = body
        self._level_start = body.start_position
        links = range(-1, client.getNumJoints(body.body_id))
        self._boxes = [client.getAABB(body.body_id, j) for j in links]  # the level start pose's
        self.pushes = PushHook(client, body.body_id, (), physics_hz)
        self.friction = FrictionScheduleHook(client, ground_id, arena.ground_friction, (), physics_hz)
        self.hooks = [self.pushes, self.friction]
        #: The current episode's draw (``RandomArena.draw``); None before the first reset.
        self.episode: dict[str, Any] | None = None

    def start_episode(self, np_random: np.random.Generator) -> None:
        draw = self.random_arena.draw(np_random)
        self.episode = draw
        slope = draw["ground_slope"]
        self._tan = math.tan(math.radians(slope))
        self.client.resetBasePositionAndOrientation(self.ground_id, (0.0, 0.0, 0.0), plane_orientation(slope))
        x, y, z = self._level_start
        self._body.start_position = (x, y, z + start_lift(self._boxes, slope))
        self.friction.set_schedule(draw["ground_friction"], draw["friction_schedule"])
        self.pushes.set_pushes(draw["pushes"])
