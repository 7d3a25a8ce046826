"""``pushes``: forces on the whole body's centre of mass, world frame, for set windows of the episode.

An entry ``[time_s, fx, fy, fz, duration_s]`` pushes with ``(fx, fy, fz)`` newtons at every physics step whose
start lies in ``[time_s, time_s + duration_s)`` of the episode (times rounded to the physics step). The force acts
at the centre of mass, so it adds momentum ``F * duration`` and no stray torque (a force at the base's origin
would also twist the body). Overlapping entries add up.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from humanoid_walk_env.arenas._checks import entries

SHAPE = "[time_s, fx, fy, fz, duration_s]"


@dataclass(frozen=True)
class Push:
    """One push. :param time_s: start, s after the reset; :param force: (fx, fy, fz), N, world frame;
    :param duration_s: how long, s"""

    time_s: float
    force: tuple[float, float, float]
    duration_s: float

    @property
    def impulse(self) -> tuple[float, float, float]:
        """The momentum it adds (N*s), before rounding to physics steps."""
        return tuple(f * self.duration_s for f in self.force)  # type: ignore[return-value]


def check_pushes(value: Any) -> tuple[Push, ...]:
    """The ``pushes`` option checked: times >= 0, durations > 0, finite forces.

    :param value: a list of ``[time_s, fx, fy, fz, duration_s]`` (empty or None: no push)
    :raises ValueError: a bad entry, naming ``pushes`` and the entry
    """
    out = []
    for i, (t, fx, fy, fz, d) in enumerate(entries("pushes", value, 5, SHAPE)):
        if t < 0.0:
            raise ValueError(f"pushes[{i}]: time_s must be >= 0 s, got {t!r} ({SHAPE})")
        if d <= 0.0:
            raise ValueError(f"pushes[{i}]: duration_s must be > 0 s, got {d!r} ({SHAPE})")
        out.append(Push(t, (fx, fy, fz), d))
    return tuple(out)


class PushHook:
    """Applies the pushes before every physics step and keeps the mean force of the control step.

    A substep hook: ``reset(env)`` at every env reset, ``before_substep(env, k)`` before physics step ``k`` since
    the reset, ``pop_mean()`` once per control step (the env's ``info["push_force"]``).

    :param client: the env's physics client
    :param body_id: the humanoid
    :param pushes: checked pushes (:func:`check_pushes`)
    :param physics_hz: physics steps per second
    """

    def __init__(self, client: BulletClient, body_id: int, pushes: Sequence[Push], physics_hz: float) -> None:
        self._hz = physics_hz
        self.set_pushes(pushes)
        cid = client._client
        n_links = client.getNumJoints(body_id)
        self._masses = np.array([client.getDynamicsInfo(body_id, j)[0] for j in range(-1, n_links)])
        self._mass = float(self._masses.sum())
        self._get_base = functools.partial(pybullet.getBasePositionAndOrientation, body_id, physicsClientId=cid)
        self._get_links = functools.partial(pybullet.getLinkStates, body_id, list(range(n_links)), physicsClientId=cid)
        self._apply = functools.partial(pybullet.applyExternalForce, body_id, -1, physicsClientId=cid)
        self._sum = [0.0, 0.0, 0.0]
        self._count = 0

    def set_pushes(self, pushes: Sequence[Push]) -> None:
        """The pushes from the next reset on (a randomising arena draws new ones every episode)."""
        self.pushes = tuple(pushes)
        # Physics-step windows [first, last): a push lasts at least one physics step.
        self._windows = []
        for p in self.pushes:
            first = round(p.time_s * self._hz)
            self._windows.append((first, first + max(1, round(p.duration_s * self._hz)), p.force))

    def reset(self, env: Any = None) -> None:
        """A new episode: no force yet."""
        self._sum = [0.0, 0.0, 0.0]
        self._count = 0

    def force_at(self, physics_step: int) -> tuple[float, float, float]:
        """The summed force of the pushes active at a physics step (N, world frame)."""
        fx = fy = fz = 0.0
        for first, last, (px, py, pz) in self._windows:
            if first <= physics_step < last:
                fx, fy, fz = fx + px, fy + py, fz + pz
        return fx, fy, fz

    def centre_of_mass(self) -> np.ndarray:
        """The whole body's centre of mass (world frame, m) from the last physics step's link states."""
        points = [self._get_base()[0]] + [s[0] for s in self._get_links()]  # [0]: each link's centre of mass
        return self._masses @ np.asarray(points) / self._mass

    def before_substep(self, env: Any, k: int) -> None:
        """Push for physics step ``k`` (0: the first after the reset), if a push is active then."""
        force = self.force_at(k)
        self._count += 1
        if force != (0.0, 0.0, 0.0):
            self._apply(force, tuple(self.centre_of_mass()), pybullet.WORLD_FRAME)
            s = self._sum
            s[0], s[1], s[2] = s[0] + force[0], s[1] + force[1], s[2] + force[2]

    def pop_mean(self) -> tuple[float, float, float]:
        """The mean push force over the physics steps since the last call (N, world frame); starts anew."""
        n = self._count
        mean = (0.0, 0.0, 0.0) if n == 0 else (self._sum[0] / n, self._sum[1] / n, self._sum[2] / n)
        self._sum = [0.0, 0.0, 0.0]
        self._count = 0
        return mean
