"""``control="torque"``: joint torques as fractions of the torque limits."""

from __future__ import annotations

import numpy as np

from humanoid_walk_env.actuators.base import Actuator
from humanoid_walk_env.body import BodyState, Humanoid


class TorqueActuator(Actuator):
    """Torques ``a * torque_limit``, held for the whole control step.

    A ``TORQUE_CONTROL`` command lasts one ``stepSimulation`` call, and Bullet adds up the commands sent
    before one physics step. So with one call per control step it is sent at the control step; with one call
    per physics step it is sent before each, once (v0 with the aid also sent it at the control step: its
    first physics step got it twice, frozen as ``BodyQuirks.aided_torque_sent_twice``).

    :param body: the humanoid
    :param per_substep: the physics is stepped one physics step per call: resend before each
    :param send_at_command: also send it at the control step (one-call stepping, or v0's aided quirk)
    """

    def __init__(self, body: Humanoid, per_substep: bool, send_at_command: bool) -> None:
        self.body = body
        self.per_substep = bool(per_substep)
        self._send_at_command = bool(send_at_command)
        self._limits = body.torque_limits
        self._torques: list[float] = []  # the command as a list, converted once per control step
        self._send = body._torque_array  # body.set_torques's call itself: one Python frame less per physics step
        self.command_in_force = np.zeros(body.n_joints)

    def reset(self, joint_positions: np.ndarray) -> None:
        self.command_in_force = np.zeros(self.body.n_joints)  # no torque until the first action
        self._torques = self.command_in_force.tolist()

    def command(self, action: np.ndarray) -> None:
        self.command_in_force = action * self._limits
        self._torques = self.command_in_force.tolist()
        if self._send_at_command:
            self._send(forces=self._torques)

    def before_substep(self) -> None:
        self._send(forces=self._torques)

    def applied_torques(self, state: BodyState) -> np.ndarray:
        # PyBullet reports no applied motor torque under TORQUE_CONTROL (always 0): the commanded torques,
        # which act for the whole control step on either stepping path, are the applied ones.
        return self.command_in_force

    def joint_powers(self, joint_states) -> list[float]:
        return [abs(t * s[1]) for t, s in zip(self._torques, joint_states)]  # the commanded torques, as above
