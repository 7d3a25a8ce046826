"""BalancedGait's balance feedback, leg by leg: the stance leg turns the torso through its hip (pitch, roll,
heading), the swing leg sets the placement law's thigh angles with a level foot, and the servo targets and
torque offsets become the env's action."""

from __future__ import annotations

from typing import Any

import numpy as np

from baselines.body_reading import BodyReading
from baselines.kinematics import RIGHT, SIDES, heading_frame

_ARMS = ("right_shoulder1", "left_shoulder1", "right_elbow", "left_elbow")


class Legs:
    """Joint targets and torque offsets for the v1 body's legs, by joint name.

    :param joint_names: the joints in action order
    :param kp: the env's servo stiffness per joint, N*m/rad (for the stance hip's share of the swing hip's torque)
    :param kd: its damping per joint, N*m*s/rad (cancelled at the stance hip)
    :param torque_limits: per joint, N*m (offsets are normalised by them)
    :param mid: the joints' mid-range, rad (targets are normalised around it)
    :param half: their half-range, rad
    """

    def __init__(self, joint_names, kp, kd, torque_limits, mid, half) -> None:
        self._j = {name: i for i, name in enumerate(joint_names)}
        self._kp, self._kd, self._limits, self._mid, self._half = kp, kd, torque_limits, mid, half
        self._n = len(joint_names)

    def hold(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The targets and offsets a step starts from: every joint held where it is, the waist and arms at 0."""
        targets = q.copy()  # a joint not set below keeps its angle (the servo holds it where it is)
        targets[self._j["abdomen_y"]] = 0.0
        for arm in _ARMS:
            if arm in self._j:
                targets[self._j[arm]] = 0.0
        return targets, np.zeros(self._n)

    def stance(self, targets, offsets, body: BodyReading, side: int, g: Any, errors: tuple, heading: float) -> None:
        """The stance leg turns the torso (``errors``: roll, pitch, heading, rad) through its hip; knee and foot
        hold (SIMBICON's joint targets: the ankle's stiffness holds the leg over the foot)."""
        j, name = self._j, SIDES[side]
        mirror = 1.0 if side == RIGHT else -1.0
        hy, hx, hz = j[f"{name}_hip_y"], j[f"{name}_hip_x"], j[f"{name}_hip_z"]
        # The torso's pitch is the stance thigh's minus the hip's: moving the hip by the error turns the torso.
        targets[hy] = body.q[hy] + g.k_torso * errors[1]
        targets[hx] = body.q[hx] + mirror * g.k_torso * errors[0]
        targets[hz] = body.q[hz] + mirror * g.k_heading * errors[2]
        wx, wy, wz = body.rates
        if heading != 0.0:
            # The errors are in the heading frame (the torso's yaw follows the heading); the observed rates are in
            # the world frame: turn them, or roll and pitch damping swap at 90 degrees (at 0: used as they are).
            wx, wy = heading_frame(heading, wx, wy)
        # The servo damps the hip's motion, which is mostly the leg turning under the body: cancel that, damp the
        # torso's rotation instead. (A hip torque turns the pelvis the other way: +tau on hip_y pitches it back.)
        c, qd = g.hip_damping_cancel, body.qd
        offsets[hy] = c * self._kd[hy] * qd[hy] + g.kd_torso * wy
        offsets[hx] = c * self._kd[hx] * qd[hx] + mirror * g.kd_torso * wx
        offsets[hz] = c * self._kd[hz] * qd[hz] + mirror * g.kd_heading * wz
        self.bear(targets, side, g)

    def bear(self, targets, side: int, g: Any, push_off: float | None = None) -> None:
        """A leg that bears weight: knee at the stance target, the foot level; ``push_off`` (rad, toe down) added
        for the trailing leg in double support."""
        name = SIDES[side]
        ankle = g.stance_knee + g.stance_ankle
        targets[self._j[f"{name}_knee"]] = g.stance_knee
        targets[self._j[f"{name}_ankle_y"]] = ankle if push_off is None else ankle + push_off
        targets[self._j[f"{name}_ankle_x"]] = 0.0

    def push_off(self, targets, side: int, amount: float) -> None:
        """Late stance: the stance ankle pushes off (toe down) by ``amount`` rad."""
        targets[self._j[f"{SIDES[side]}_ankle_y"]] += amount

    def swing(self, targets, body: BodyReading, side: int, g: Any, angles: tuple, k: int, heading_error: float):
        """The swing leg: its thigh at the placement law's world ``angles`` (sagittal, coronal), the knee at the
        swing state ``k``'s, the foot at the state's world pitch and level sideways."""
        j, name = self._j, SIDES[side]
        sagittal, lateral = angles
        mirror = 1.0 if side == RIGHT else -1.0
        pelvis_pitch = body.pitch + body.q[j["abdomen_y"]]
        targets[j[f"{name}_hip_y"]] = sagittal - pelvis_pitch
        targets[j[f"{name}_hip_x"]] = mirror * (lateral - body.roll)
        targets[j[f"{name}_hip_z"]] = -mirror * heading_error
        knee = g.swing_knee[k]
        targets[j[f"{name}_knee"]] = knee
        targets[j[f"{name}_ankle_y"]] = g.swing_ankle[k] - sagittal + knee  # from the thigh's target and the knee's
        targets[j[f"{name}_ankle_x"]] = -lateral  # the foot level: thigh roll plus ankle roll = 0

    def take_back_swing(self, targets, offsets, q, swing: int, share: float) -> None:
        """The stance hip takes back ``share`` of the swing hip's servo torque (SIMBICON's tau_stance = -tau_torso
        - tau_swing)."""
        hip, other = self._j[f"{SIDES[swing]}_hip_y"], self._j[f"{SIDES[1 - swing]}_hip_y"]
        offsets[other] -= share * (self._kp[hip] * (targets[hip] - q[hip]))

    def action(self, g: Any, targets: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """The env's action (targets then offsets, normalised); without hip yaw (``use_hip_yaw=False``) hip_z
        holds 0."""
        if not g.use_hip_yaw:
            for name in ("right_hip_z", "left_hip_z"):
                targets[self._j[name]] = offsets[self._j[name]] = 0.0
        action = np.empty(2 * self._n, dtype=np.float32)
        action[: self._n] = np.clip((targets - self._mid) / self._half, -1.0, 1.0)
        action[self._n :] = np.clip(offsets / self._limits, -1.0, 1.0)
        return action


def lean_target(g: Any, speed: float) -> float:
    """The torso's pitch target at ``speed`` m/s (positive leans forward), rad."""
    return g.lean + g.lean_per_speed * speed

