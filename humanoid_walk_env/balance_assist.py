"""The optional balance aid: a PD torque on the torso that keeps it upright and leaves it free to move.

The paper's tree agent was "constrained to not fall down". This aid reproduces that constraint
so that learning to step can be studied apart from learning to balance. It is a torque, not a
constraint: a fixed constraint strong enough to hold the torso up also blocked forward motion in
the prototype that preceded the project, while this torque leaves translation free, and a
100 N forward push moves an aided body standing still only about 0.13 m in 3 s: it has to step.

The aid is scaffolding to measure and remove, so it also keeps account of what it did: the mean
torque and power over the physics steps since the env last asked (``pop_means``).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import pybullet
from pybullet_utils.bullet_client import BulletClient

from humanoid_walk_env.checks import check_number

#: The yaw gains as a fraction of the roll/pitch gains at the defaults (300 / 1500 and 30 / 150).
#: ``set_gains`` keeps this ratio, so lowering kp lowers the whole aid and kp 0 switches it all off.
YAW_RATIO = 0.2


def _check_gain(name: str, value: float) -> float:
    return check_number(name, value, 0.0)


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
        self.kp = self.kd = self.kp_yaw = self.kd_yaw = 0.0
        self._set(kp=kp, kd=kd, kp_yaw=kp_yaw, kd_yaw=kd_yaw)
        # Sums over the physics steps since the last pop_means: torque x, y, z (N*m), power, positive
        # power (W), physics steps. A list mutated in place: the hook adds to it without attribute lookups.
        self._sums = [0.0] * 6

    def _set(self, **gains: float) -> None:
        checked = {name: _check_gain(f"balance assist {name}", value) for name, value in gains.items()}
        self.__dict__.update(checked)

    def set_gains(self, kp: float, kd: float) -> None:
        """Change the aid between physics steps; the yaw gains follow at ``YAW_RATIO``.

        :param kp: roll/pitch stiffness, N*m, >= 0
        :param kd: roll/pitch damping, N*m*s/rad, >= 0
        :raises ValueError: a negative or non-finite gain, naming it
        """
        kp, kd = _check_gain("assist_kp", kp), _check_gain("assist_kd", kd)
        self._set(kp=kp, kd=kd, kp_yaw=YAW_RATIO * kp, kd_yaw=YAW_RATIO * kd)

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
        """A function that reads the torso's state, applies the aid for the coming physics step and
        adds its torque and power (``tau . omega`` at the step's start) to the running sums."""
        cid = client._client
        get_base = functools.partial(pybullet.getBasePositionAndOrientation, body_id, physicsClientId=cid)
        get_velocity = functools.partial(pybullet.getBaseVelocity, body_id, physicsClientId=cid)
        apply = functools.partial(pybullet.applyExternalTorque, body_id, -1, physicsClientId=cid)
        torque, world, sums = self.torque, pybullet.WORLD_FRAME, self._sums

        def apply_aid(env=None, k=None) -> None:  # (env, k): a substep hook's signature, unused
            w = get_velocity()[1]
            t = torque(get_base()[1], w)
            apply(t, world)
            tx, ty, tz = t
            p = tx * w[0] + ty * w[1] + tz * w[2]
            sums[0] += tx
            sums[1] += ty
            sums[2] += tz
            sums[3] += p
            if p > 0.0:
                sums[4] += p
            sums[5] += 1.0

        return apply_aid

    def pop_means(self) -> tuple[tuple[float, float, float], float, float]:
        """Mean torque (world frame, N*m), mean power and mean positive power (W) over the physics steps
        since the last call (zeros if none), and start new sums."""
        s = self._sums
        n = s[5]
        if n == 0.0:
            return (0.0, 0.0, 0.0), 0.0, 0.0
        means = (s[0] / n, s[1] / n, s[2] / n), s[3] / n, s[4] / n
        s[:] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        return means

    def clear(self) -> None:
        """Forget the sums (an env reset)."""
        self._sums[:] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
