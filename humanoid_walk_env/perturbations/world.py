"""The env's side of the perturbations: the three options checked, their substep hooks built, and heights
measured from the sloped ground. With every option at its default nothing is built and nothing changes."""

from __future__ import annotations

import math
from typing import Any

from pybullet_utils.bullet_client import BulletClient

from humanoid_walk_env.perturbations.friction_schedule import FrictionScheduleHook, check_friction_schedule
from humanoid_walk_env.perturbations.pushes import PushHook, check_pushes
from humanoid_walk_env.perturbations.slope import check_ground_slope, plane_orientation, start_lift

_NO_FORCE = (0.0, 0.0, 0.0)


class PerturbationOptions:
    """The checked options, before any client exists (the env checks its arguments first).

    :param pushes: ``[[time_s, fx, fy, fz, duration_s], ...]`` (``pushes.py``)
    :param ground_slope: degrees, +x uphill when positive (``slope.py``)
    :param friction_schedule: ``[[time_s, friction], ...]`` (``friction_schedule.py``)
    :raises ValueError: a bad value, naming its option
    """

    def __init__(self, pushes: Any = (), ground_slope: Any = 0.0, friction_schedule: Any = ()) -> None:
        self.pushes = check_pushes(pushes)
        self.ground_slope = check_ground_slope(ground_slope)
        self.friction_schedule = check_friction_schedule(friction_schedule)

    @property
    def needs_substeps(self) -> bool:
        """Whether a hook must run before every physics step (so the physics is stepped one step per call)."""
        return bool(self.pushes or self.friction_schedule)

    @property
    def ground_orientation(self) -> tuple[float, float, float, float] | None:
        """The plane's quaternion, or None for the level plane (loaded exactly as before the option existed)."""
        return None if self.ground_slope == 0.0 else plane_orientation(self.ground_slope)


class WorldPerturbations:
    """The built hooks of one env's client.

    :param options: the checked options
    :param client: the env's physics client
    :param body: the humanoid (``body.Humanoid``); on a slope its start is raised clear of the ground here
    :param ground_id: the plane
    :param ground_friction: the plane's friction at every reset
    :param physics_hz: physics steps per second
    """

    def __init__(
        self, options: PerturbationOptions, client: BulletClient, body: Any, ground_id: int, ground_friction: float,
        physics_hz: float,
    ) -> None:  # fmt: skip
        self.options = options
        self._tan = math.tan(math.radians(options.ground_slope))
        if options.ground_slope != 0.0:
            links = range(-1, client.getNumJoints(body.body_id))
            lift = start_lift([client.getAABB(body.body_id, j) for j in links], options.ground_slope)
            x, y, z = body.start_position
            body.start_position = (x, y, z + lift)
        self.pushes = PushHook(client, body.body_id, options.pushes, physics_hz) if options.pushes else None
        self.friction = None
        if options.friction_schedule:
            self.friction = FrictionScheduleHook(
                client, ground_id, ground_friction, options.friction_schedule, physics_hz
            )
        #: The substep hooks, in the order they run (the env's substep loop resets them and calls them).
        self.hooks = [h for h in (self.pushes, self.friction) if h is not None]

    def push_force(self) -> tuple[float, float, float]:
        """The mean push force over the control step just taken (N, world frame); zeros without pushes."""
        return self.pushes.pop_mean() if self.pushes is not None else _NO_FORCE

    def height(self, position: tuple[float, float, float]) -> float:
        """A point's height above the ground under it (m): ``z`` on the level plane."""
        if self._tan == 0.0:
            return position[2]
        return position[2] - position[0] * self._tan
