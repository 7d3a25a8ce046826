"""Joint PD servos recomputed at every physics step and solved implicitly, plus torque offsets: ``control="pd"``.

A balancing controller needs stiff joint servos that do not chatter *and* direct torques at some joints
(SIMBICON's stance hip holds the torso). PyBullet offers neither together: its position motors are
implicit and stable but have no physical stiffness (they reach ``positionGain`` of the error per step,
as hard as their force allows), its ``PD_CONTROL`` is explicit, and an explicit PD at 240 Hz chatters once
``kd * dt / I > 2`` (findings: kd >= 10 on the ankles, whose foot has I = 0.008 kg m^2 about ankle_x).

So before every physics step each joint's position motor gets:
- the target velocity where the PD torque ``kp * (q* - q) - kd * qd`` is zero, ``qd = kp / kd * (q* - q)``
  (``positionGain = dt * kp / kd``, ``velocityGain = 1``), and
- a force bound equal to that PD torque's size, ``|kp * (q* - q) - kd * qd|`` (at most the torque limit
  less the offset's size).

While the PD torque would not overshoot, the motor applies exactly it: a PD servo of those gains. Where it
would (a light foot, high damping), Bullet's solver applies only what reaching the zero-torque velocity
takes, with the true inertia of the loaded body, contacts included: no chatter at any gains. (A diagonal
"stable PD" with the mass matrix's ``M_ii`` was tried first: stable, but it weakened every stance joint,
whose real load is the whole body, and the body crumpled.) The offsets are plain ``TORQUE_CONTROL``
torques sent beside the motors.

A joint with ``kd < kp * dt`` (``kd = 0`` included) has a zero-torque velocity beyond its target within one
physics step; Bullet's motor cannot aim past it (``positionGain`` over 1 is unstable), so before issue 21
such a joint got gain 1: a deadbeat position servo, aimed at the target within a step, which on a light
link reached it and stopped there (a hidden damper, not the spring asked for). Such joints now get the PD
torque itself, ``kp * (q* - q) - kd * qd`` within the torque limit, as a ``TORQUE_CONTROL`` torque beside
the offsets: the spring-damper of those gains, explicit (stable while ``kp * dt^2 / I`` stays under about
2; low damping is the explicit scheme's easy case). The default and tuned gains have ``kd >= kp / 50``,
far above ``kp * dt``: they are unchanged, bit for bit.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

#: Default servo gains per joint, by the joint name's part (the first that matches): stiffness in
#: N*m/rad; the damping is a tenth of it (N*m*s/rad). About four times the joint's torque limit
#: per radian: the servo saturates 0.25 rad from its target.
DEFAULT_KP: dict[str, float] = {
    "hip_y": 1200.0,
    "knee": 1000.0,
    "hip_x": 800.0,
    "hip_z": 600.0,
    "abdomen": 600.0,
    "ankle_y": 480.0,
    "ankle_x": 320.0,
    "shoulder": 240.0,
    "elbow": 160.0,
}

#: Softer servo gains, found by a local search together with ``baselines.BalancedGait``'s settings on
#: ``HumanoidWalk-v1`` (docs/balanced_gait.md): stiffness (N*m/rad) and damping (N*m*s/rad) by joint-name part.
#: Every BalancedGait setting (both grounds) uses these; ``BalancedGait.env_kwargs()`` passes them to the env.
TUNED_KP: dict[str, float] = {"hip_y": 680.0, "hip_x": 528.9, "hip_z": 226.7, "knee": 871.2, "ankle_y": 218.4,
                              "ankle_x": 145.6, "abdomen": 600.0, "shoulder": 100.0, "elbow": 60.0}  # fmt: skip
TUNED_KD: dict[str, float] = {"hip_y": 45.33, "hip_x": 37.78, "hip_z": 15.11, "knee": 54.45, "ankle_y": 14.56,
                              "ankle_x": 10.92, "abdomen": 40.0, "shoulder": 10.0, "elbow": 6.0}  # fmt: skip


def joint_gains(
    name: str, value: float | Sequence[float] | Mapping[str, float], joint_names: Sequence[str]
) -> np.ndarray:
    """Per-joint gains from one number, one per joint, or a mapping from a part of the joint's name.

    :param name: the argument's name, for the error message
    :param value: a number >= 0 for every joint; a sequence of ``len(joint_names)`` of them in joint
        order; or ``{name part: gain}``, where every joint takes the first key found in its name
        (e.g. ``{"hip": 600, "knee": 500, "ankle": 200, "": 100}``, "" matching any)
    :param joint_names: the joints, in action order
    :raises ValueError: naming ``name``: a negative or non-finite gain, a wrong length, a joint no key matches
    """
    n = len(joint_names)
    if isinstance(value, Mapping):
        gains = []
        for joint in joint_names:
            key = next((k for k in value if k in joint), None)
            if key is None:
                raise ValueError(
                    f'{name}: no key of {sorted(value)} is part of joint {joint!r}; add one ("" matches any)'
                )
            gains.append(value[key])
    elif isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool):
        gains = [value] * n
    else:
        try:
            gains = list(value)
        except TypeError:
            raise ValueError(
                f"{name} must be a number, {n} numbers or a mapping name part -> number, got {value!r}"
            ) from None
        if len(gains) != n:
            raise ValueError(f"{name} must have one gain per joint ({n}), got {len(gains)}")
    for joint, g in zip(joint_names, gains):
        if (
            isinstance(g, bool)
            or not isinstance(g, (int, float, np.integer, np.floating))
            or not math.isfinite(g)
            or g < 0
        ):
            raise ValueError(f"{name}: the gain of {joint} must be a finite number >= 0, got {g!r}")
    return np.asarray(gains, dtype=np.float64)


class PDServos:
    """The servos of one body: gains, the command of the control step, and the motor command of each physics step.

    :param client: the body's physics client
    :param body_id: the body
    :param joint_ids: the actuated joints, in action order
    :param kp: stiffness per joint, N*m/rad
    :param kd: damping per joint, N*m*s/rad
    :param torque_limits: per joint, N*m; the servo's and the offset's torque together stay within it
    :param physics_dt: seconds per physics step
    """

    def __init__(
        self,
        client: BulletClient,
        body_id: int,
        joint_ids: Sequence[int],
        kp: np.ndarray,
        kd: np.ndarray,
        torque_limits: np.ndarray,
        physics_dt: float,
    ) -> None:
        self.kp = np.asarray(kp, dtype=np.float64)
        self.kd = np.asarray(kd, dtype=np.float64)
        self.torque_limits = np.asarray(torque_limits, dtype=np.float64)
        self._torque_floats = self.torque_limits.tolist()
        self.dt = float(physics_dt)
        n = len(joint_ids)
        ids = list(joint_ids)
        cid = client._client
        self._get_joints = functools.partial(pybullet.getJointStates, body_id, ids, physicsClientId=cid)
        self._motors = functools.partial(
            pybullet.setJointMotorControlArray, body_id, ids, pybullet.POSITION_CONTROL, physicsClientId=cid
        )
        self._torques = functools.partial(
            pybullet.setJointMotorControlArray, body_id, ids, pybullet.TORQUE_CONTROL, physicsClientId=cid
        )
        # The motor drives the joint toward the velocity where the PD torque is zero, qd = kp/kd * (q* - q):
        # Bullet's position motor aims at positionGain * (q* - q) / dt, so positionGain = dt * kp / kd
        # (a pure spring, kd = 0, aims at the target in one step: gain 1).
        with np.errstate(divide="ignore"):
            self._position_gains = np.where(self.kd > 0, np.minimum(self.dt * self.kp / self.kd, 1.0), 1.0).tolist()
        # Joints whose zero-torque velocity lies beyond the target within one step: explicit PD torques.
        self._springs = [i for i in range(n) if self.kd[i] < self.kp[i] * self.dt]
        self._velocity_gains = [1.0] * n
        self._targets = np.zeros(n)
        self._target_list = [0.0] * n
        self._offsets = np.zeros(n)
        self._offset_list: list[float] | None = None
        # Lists for the per-physics-step path: 17 Python floats beat small numpy arrays there.
        self._kp_list, self._kd_list = self.kp.tolist(), self.kd.tolist()
        self._limit_list = self.torque_limits.tolist()  # the servos' share of the limits (all of it, no offsets)
        #: The servos' torque bound of the last physics step plus the offsets (N*m): what the motors could
        #: apply; the env reports the motors' actual torque.
        self.offsets = self._offsets
        #: ``offsets`` as plain floats (the physics-rate power hook's hot path reads these).
        self.offset_floats: list[float] = self._offsets.tolist()
        #: The joint states after the last physics step when a hook has read them already (the physics-rate
        #: power hook): the next ``apply`` takes them instead of asking again, once. None: ask.
        self.next_states: tuple | None = None

    def command(self, targets: np.ndarray, offsets: np.ndarray) -> None:
        """Set the control step's targets (rad) and torque offsets (N*m, clipped to the torque limits).

        :param targets: joint targets, radians
        :param offsets: torques added to the servos', N*m
        """
        self._targets = targets
        self._target_list = targets.tolist()
        # In plain floats (17 of them cost less than numpy's calls), the same arithmetic as
        # np.minimum(np.maximum(offsets, -lim), lim) and lim - abs(offset).
        clipped = [
            -lim if o < -lim else (lim if o > lim else o) for o, lim in zip(offsets.tolist(), self._torque_floats)
        ]
        self._offsets = np.array(clipped, dtype=np.float64)
        self.offsets = self._offsets
        self.offset_floats = clipped
        # The offset comes first: the servo has what is left of the limit.
        self._limit_list = [lim - abs(o) for o, lim in zip(clipped, self._torque_floats)]
        self._offset_list = clipped if any(clipped) else None

    def apply(self) -> None:
        """Send the motor command for the coming physics step (a ``before_substep`` hook)."""
        # The explicit PD torque's size bounds the motor: where it would overshoot the zero-torque
        # velocity within the step (light links, high damping), the solver applies only what reaching
        # that velocity takes, with the true inertia of the loaded body (contacts included).
        # (joint state: angle, velocity, reaction forces, motor torque)
        states = self.next_states
        if states is None:
            states = self._get_joints()
        self.next_states = None
        # ``limit if limit < f else f`` is ``min(f, limit)`` (the same float, NaN included) without a call per joint.
        force = [
            limit if limit < f else f
            for f, limit in zip(
                [
                    abs(kp * (target - joint[0]) - kd * joint[1])
                    for kp, kd, target, joint in zip(self._kp_list, self._kd_list, self._target_list, states)
                ],
                self._limit_list,
            )
        ]
        if self._springs:
            self._apply_springs(force, states)
            return
        self._motors(
            targetPositions=self._target_list,
            forces=force,
            positionGains=self._position_gains,
            velocityGains=self._velocity_gains,
        )
        if self._offset_list is not None:
            self._torques(forces=self._offset_list)

    def _apply_springs(self, force: list[float], states: tuple) -> None:
        """``apply`` with some joints (``kd < kp * dt``) driven by their explicit PD torque instead of the motor."""
        torques = self._offsets.copy()
        for i in self._springs:
            q, qd = states[i][0], states[i][1]
            limit = self._limit_list[i]
            torques[i] += min(max(self._kp_list[i] * (self._target_list[i] - q) - self._kd_list[i] * qd, -limit), limit)
            force[i] = 0.0  # the motor lets go of this joint
        self._motors(
            targetPositions=self._target_list,
            forces=force,
            positionGains=self._position_gains,
            velocityGains=self._velocity_gains,
        )
        self.offset_floats = torques.tolist()
        self._torques(forces=self.offset_floats)
        self.offsets = torques  # the env adds these to the motors' reported torques
