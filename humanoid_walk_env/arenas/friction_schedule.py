"""``friction_schedule``: the ground's friction changes mid-episode (ice the controller is not told about).

Entries ``[time_s, friction]``, times strictly increasing: from the physics step at ``time_s`` on (rounded to the
physics step) the ground's lateral friction is ``friction``; before the first entry it is the env's
``ground_friction``, which every reset restores. ``env.ground_friction`` keeps the starting value: the change is
not announced to anyone who reads it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from pybullet_utils.bullet_client import BulletClient

from humanoid_walk_env.arenas._checks import entries

SHAPE = "[time_s, friction]"


def check_friction_schedule(value: Any) -> tuple[tuple[float, float], ...]:
    """The ``friction_schedule`` option checked: times >= 0 and strictly increasing, frictions >= 0.

    :param value: a list of ``[time_s, friction]`` (empty or None: the ground never changes)
    :raises ValueError: a bad entry, naming ``friction_schedule`` and the entry
    """
    out: list[tuple[float, float]] = []
    for i, (t, friction) in enumerate(entries("friction_schedule", value, 2, SHAPE)):
        if t < 0.0:
            raise ValueError(f"friction_schedule[{i}]: time_s must be >= 0 s, got {t!r} ({SHAPE})")
        if friction < 0.0:
            raise ValueError(f"friction_schedule[{i}]: friction must be >= 0, got {friction!r} ({SHAPE})")
        if out and t <= out[-1][0]:
            raise ValueError(
                f"friction_schedule[{i}]: times must increase strictly, got {t!r} after {out[-1][0]!r} ({SHAPE})"
            )
        out.append((t, friction))
    return tuple(out)


class FrictionScheduleHook:
    """Sets the ground's friction at the scheduled physics steps (a substep hook: ``reset(env)`` at every env
    reset, ``before_substep(env, k)`` before physics step ``k`` since the reset).

    :param client: the env's physics client
    :param ground_id: the plane
    :param initial: the friction at every reset (the env's ``ground_friction``)
    :param schedule: checked entries (:func:`check_friction_schedule`)
    :param physics_hz: physics steps per second
    """

    def __init__(
        self, client: BulletClient, ground_id: int, initial: float, schedule: Sequence[tuple[float, float]],
        physics_hz: float,
    ) -> None:  # fmt: skip
        self._client = client
        self._ground = ground_id
        self._hz = physics_hz
        self.set_schedule(initial, schedule)
        #: The ground's friction now.
        self.friction = self.initial

    def set_schedule(self, initial: float, schedule: Sequence[tuple[float, float]]) -> None:
        """The starting friction and the changes from the next reset on (a randomising arena draws new ones)."""
        self.initial = float(initial)
        self._changes = {round(t * self._hz): float(f) for t, f in schedule}

    def reset(self, env: Any = None) -> None:
        """A new episode: the starting friction."""
        self._set(self.initial)

    def before_substep(self, env: Any, k: int) -> None:
        """Change the ground before physics step ``k`` if the schedule says so."""
        friction = self._changes.get(k)
        if friction is not None:
            self._set(friction)

    def _set(self, friction: float) -> None:
        self.friction = friction
        self._client.changeDynamics(self._ground, -1, lateralFriction=friction)
