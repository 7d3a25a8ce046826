"""The optional balance aid: a PD torque on the torso that keeps it upright and leaves it free to move.

The paper's tree agent was "constrained to not fall down". This aid reproduces that constraint
so that learning to step can be studied apart from learning to balance. It is a torque, not a
constraint: a fixed constraint strong enough to hold the torso up also blocked forward motion in
the prototype (shared/design/findings.md), while this torque leaves translation free, and a
100 N forward push moves an aided body standing still only about 0.13 m in 3 s: it has to step.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import pybullet
from pybullet_utils.bullet_client import BulletClient


class BalanceAssist:
    """PD torque on the torso, in the world frame, recomputed before every physics step.

    It must run at the physics rate: held over the four physics steps of a 60 Hz control step, the
    damping term overshoots whenever the legs carry little of the body's inertia (a crouch with
    the feet unloaded), and the body was flung metres into the air; recomputed at 240 Hz, it held.

    roll/pitch: ``tau = kp * (up x z_hat) - kd * omega``; yaw: ``tau_z = -kp_yaw * yaw - kd_yaw * omega_z``.

    :param kp: stiffness against tilt, N*m per unit of ``|up x z_hat|`` (sin of the tilt).
    :param kd: damping of roll/pitch rates, N*m*s/rad.
    :param kp_yaw: stiffness against turning away from +x, N*m/rad.
    :param kd_yaw: damping of the yaw rate, N*m*s/rad.
    """

    def __init__(self, kp: float = 1500.0, kd: float = 150.0, kp_yaw: float = 300.0, kd_yaw: float = 30.0) -> None:
        for name, value in (("kp", kp), ("kd", kd), ("kp_yaw", kp_yaw), ("kd_yaw", kd_yaw)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"balance assist {name} must be a finite number >= 0, got {value!r}")
        self.kp, self.kd, self.kp_yaw, self.kd_yaw = float(kp), float(kd), float(kp_yaw), float(kd_yaw)

    def torque(self, orientation, angular_velocity) -> tuple[float, float, float]:
        """The aid's torque for a torso quaternion (x, y, z, w) and angular velocity (world frame)."""
        x, y, z, w = orientation
        wx, wy, wz = angular_velocity
        # Up axis of the torso (third column of its rotation matrix) crossed with z_hat: (uy, -ux, 0).
        ux = 2.0 * (x * z + w * y)
        uy = 2.0 * (y * z - w * x)
        yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
        return (
            self.kp * uy - self.kd * wx,
            -self.kp * ux - self.kd * wy,
            -self.kp_yaw * yaw - self.kd_yaw * wz,
        )

    def hook(self, client: BulletClient, body_id: int) -> Callable[[], None]:
        """A function that reads the torso's state and applies the aid for the coming physics step."""
        cid = client._client
        get_base = functools.partial(pybullet.getBasePositionAndOrientation, body_id, physicsClientId=cid)
        get_velocity = functools.partial(pybullet.getBaseVelocity, body_id, physicsClientId=cid)
        apply = functools.partial(pybullet.applyExternalTorque, body_id, -1, physicsClientId=cid)
        torque, world = self.torque, pybullet.WORLD_FRAME

        def apply_aid() -> None:
            apply(torque(get_base()[1], get_velocity()[1]), world)

        return apply_aid
