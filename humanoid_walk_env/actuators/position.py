"""``control="position"``: normalised joint targets tracked by Bullet's position motors of bounded force."""

from __future__ import annotations

import numpy as np

from humanoid_walk_env.actuators.base import Actuator
from humanoid_walk_env.body import BodyQuirks, Humanoid


def motor_force_scale(quirks: BodyQuirks, frame_skip: int, aided: bool, one_call: bool) -> float:
    """The position motors' force as a multiple of the torque limits, so that their effective cap is what the
    body's version promises on either stepping path (the one place the cap is decided).

    Bullet caps a position motor's impulse per physics step at its force times the time step of the
    ``stepSimulation`` call: with ``numSubSteps`` (one call per control step) that is the whole control step,
    ``frame_skip`` physics steps. The effective cap is the torque limit, except for v0's bodies without the
    aid (``frame_skip`` times it, as v0 was measured).

    :param quirks: the body's version's quirks
    :param frame_skip: physics steps per control step
    :param aided: the balance aid is on (the physics is then stepped one physics step per call)
    :param one_call: a control step is one ``stepSimulation`` call of ``frame_skip`` sub-steps
    """
    effective = frame_skip if quirks.unaided_motor_cap_per_control_step and not aided else 1
    per_call = frame_skip if one_call else 1
    return effective / per_call


class PositionActuator(Actuator):
    """Joint targets ``low + (a + 1) / 2 * (high - low)``, sent once per control step.

    :param body: the humanoid
    :param joint_mid: per joint, the middle of its range (rad)
    :param joint_half: per joint, half its range (rad)
    :param force_scale: the motors' force in torque limits (``motor_force_scale``)
    """

    def __init__(self, body: Humanoid, joint_mid: np.ndarray, joint_half: np.ndarray, force_scale: float) -> None:
        self.body = body
        self._mid, self._half = joint_mid, joint_half
        body.set_motor_force_scale(force_scale)
        self.command_in_force = np.zeros(body.n_joints)

    def reset(self, joint_positions: np.ndarray) -> None:
        self.body.set_position_targets(joint_positions)  # hold the start pose until the first action
        self.command_in_force = joint_positions

    def command(self, action: np.ndarray) -> None:
        self.command_in_force = self._mid + action * self._half
        self.body.set_position_targets(self.command_in_force)
