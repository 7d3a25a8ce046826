"""The arena: the ground and what the world does to the body (friction, slope, a friction schedule, pushes).

An :class:`Arena` is the checked description, made before any physics client exists; :meth:`Arena.build` puts it
into one env's client as an :class:`ArenaInWorld`: the plane's friction and tilt, the substep hooks that push and
change the friction, and heights measured from the ground. With every option at its default nothing is built and
nothing changes (the level plane of friction 1.0 that v0 was measured on).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from pybullet_utils.bullet_client import BulletClient

from humanoid_walk_env.arenas.friction_schedule import FrictionScheduleHook, check_friction_schedule
from humanoid_walk_env.arenas.pushes import PushHook, check_pushes
from humanoid_walk_env.arenas.slope import check_ground_slope, plane_orientation, start_lift
from humanoid_walk_env.checks import check_number

_NO_FORCE = (0.0, 0.0, 0.0)


class Arena:
    """A fixed arena: the same ground and perturbations every episode.

    :param ground_friction: the plane's lateral friction, >= 0 (Bullet combines it with the foot's to about
        their product)
    :param ground_slope: degrees, +x uphill when positive (``slope.py``)
    :param friction_schedule: ``[[time_s, friction], ...]``: the ground's friction from that time on
        (``friction_schedule.py``)
    :param pushes: ``[[time_s, fx, fy, fz, duration_s], ...]``: world-frame N at the body's centre of mass
        (``pushes.py``)
    :raises ValueError: a bad value, naming its option
    """

    #: The keyword arguments, in order (``HumanoidWalkEnv`` takes them flat too: ``ground_friction=0.1``).
    options = ("ground_friction", "ground_slope", "friction_schedule", "pushes")

    def __init__(
        self, ground_friction: float = 1.0, ground_slope: float = 0.0, friction_schedule: Any = (), pushes: Any = ()
    ) -> None:
        self.ground_friction = check_number("ground_friction", ground_friction, 0.0)
        self.ground_slope = check_ground_slope(ground_slope)
        self.friction_schedule = check_friction_schedule(friction_schedule)
        self.pushes = check_pushes(pushes)

    @classmethod
    def of(cls, value: Arena | Mapping[str, Any] | None) -> Arena:
        """An arena from an instance, a mapping of its keyword arguments (``--env-kwargs`` YAML) or None."""
        if isinstance(value, Arena):
            return value
        if value is None:
            return cls()
        if not isinstance(value, Mapping):
            raise ValueError(f"arena must be an Arena, a mapping of {list(cls.options)} or None, got {value!r}")
        unknown = sorted(set(value) - set(cls.options))
        if unknown:
            raise ValueError(f"arena: unknown option(s) {unknown}; allowed: {list(cls.options)}")
        return cls(**value)

    @property
    def needs_substeps(self) -> bool:
        """Whether a hook must run before every physics step (so the physics is stepped one step per call)."""
        return bool(self.pushes or self.friction_schedule)

    @property
    def ground_orientation(self) -> tuple[float, float, float, float] | None:
        """The plane's quaternion, or None for the level plane (loaded exactly as before the option existed)."""
        return None if self.ground_slope == 0.0 else plane_orientation(self.ground_slope)

    def build(
        self, client: BulletClient, body: Any, ground_id: int, physics_hz: float
    ) -> ArenaInWorld:
        """Put the arena into a client whose plane (``ground_id``, made with ``ground_orientation`` and
        ``ground_friction``) and body exist; on a slope the body's start is raised clear of the ground."""
        return ArenaInWorld(self, client, body, ground_id, physics_hz)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={getattr(self, k)!r}" for k in self.options)
        return f"{type(self).__name__}({args})"


class ArenaInWorld:
    """An arena built into one env's client.

    :param arena: the description
    :param client: the env's physics client
    :param body: the humanoid (``body.Humanoid``)
    :param ground_id: the plane
    :param physics_hz: physics steps per second
    """

    def __init__(self, arena: Arena, client: BulletClient, body: Any, ground_id: int, physics_hz: float) -> None:
        self.arena = arena
        self.client = client
        self.ground_id = ground_id
        self._tan = math.tan(math.radians(arena.ground_slope))
        if arena.ground_slope != 0.0:
            links = range(-1, client.getNumJoints(body.body_id))
            lift = start_lift([client.getAABB(body.body_id, j) for j in links], arena.ground_slope)
            x, y, z = body.start_position
            body.start_position = (x, y, z + lift)
        self.pushes = PushHook(client, body.body_id, arena.pushes, physics_hz) if arena.pushes else None
        self.friction = None
        if arena.friction_schedule:
            self.friction = FrictionScheduleHook(
                client, ground_id, arena.ground_friction, arena.friction_schedule, physics_hz
            )
        #: The substep hooks, in the order they run (the env's substep loop resets them and calls them).
        self.hooks = [h for h in (self.pushes, self.friction) if h is not None]

    def start_episode(self, np_random: np.random.Generator) -> None:
        """Before the body's reset pose is set: a fixed arena draws nothing and changes nothing."""

    def push_force(self) -> tuple[float, float, float]:
        """The mean push force over the control step just taken (N, world frame); zeros without pushes."""
        return self.pushes.pop_mean() if self.pushes is not None else _NO_FORCE

    def height(self, position: tuple[float, float, float]) -> float:
        """A point's height above the ground under it (m): ``z`` on the level plane."""
        if self._tan == 0.0:
            return position[2]
        return position[2] - position[0] * self._tan
