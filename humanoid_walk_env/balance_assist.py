"""The optional balance aid: a PD torque on the torso that keeps it upright and leaves it free to move.

The paper's tree agent was "constrained to not fall down". This aid reproduces that constraint
so that learning to step can be studied apart from learning to balance. It is a torque, not a
constraint: a fixed constraint strong enough to hold the torso up also blocked forward motion in
the prototype (shared/design/findings.md), while this torque leaves translation free, and a
100 N forward push moves an aided body standing still only about 0.13 m in 3 s: it has to step.
"""

from __future__ import annotations

import math

import pybullet
from pybullet_utils.bullet_client import BulletClient


class BalanceAssist:
    """PD torque on the torso, in the world frame, recomputed every control step and held over its physics steps.

    The prototype recomputed it at every 240 Hz physics step; holding it over the 4 physics steps of
    a 60 Hz control step stood the passive body just as well (torso z 1.218 m after 1,000 steps in
    both) and costs one Python round trip per control step instead of four.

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

    def apply(self, client: BulletClient, body_id: int) -> None:
        """Read the torso's state and apply the aid for the coming control step."""
        _, orn = client.getBasePositionAndOrientation(body_id)
        _, ang = client.getBaseVelocity(body_id)
        client.applyExternalTorque(body_id, -1, self.torque(orn, ang), pybullet.WORLD_FRAME)
