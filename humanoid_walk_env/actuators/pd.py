"""``control="pd"``: joint PD servos recomputed at every physics step, plus torque offsets (``pd_servos.py``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk_env.actuators.base import Actuator
from humanoid_walk_env.body import BodyState, Humanoid
from humanoid_walk_env.pd_servos import PDServos


class PDActuator(Actuator):
    """The first ``n_joints`` entries are normalised targets (as in position control), the next ``n_joints``
    torque offsets as fractions of the torque limits; servo and offset together stay within the limit.

    :param body: the humanoid
    :param joint_mid: per joint, the middle of its range (rad)
    :param joint_half: per joint, half its range (rad)
    :param kp: servo stiffness per joint, N*m/rad
    :param kd: servo damping per joint, N*m*s/rad
    :param physics_dt: seconds per physics step
    """

    needs_substeps = True
    per_substep = True

    def __init__(
        self,
        body: Humanoid,
        joint_mid: np.ndarray,
        joint_half: np.ndarray,
        kp: np.ndarray,
        kd: np.ndarray,
        physics_dt: float,
    ) -> None:
        self.body = body
        self._mid, self._half, self._n = joint_mid, joint_half, body.n_joints
        self.servos = PDServos(body.client, body.body_id, body.joint_ids, kp, kd, body.torque_limits, physics_dt)
        self.before_substep = self.servos.apply  # bound once: called before every physics step
        self.command_in_force = np.zeros(body.n_joints)

    @staticmethod
    def action_names(joint_names: Sequence[str]) -> tuple[str, ...]:
        return tuple(joint_names) + tuple(f"{j}_offset" for j in joint_names)  # the targets, then the offsets

    def reset(self, joint_positions: np.ndarray) -> None:
        self.servos.command(joint_positions, np.zeros(self._n))  # hold the start pose until the first action
        self.command_in_force = joint_positions

    def command(self, action: np.ndarray) -> None:
        n = self._n
        self.command_in_force = self._mid + action[:n] * self._half
        self.servos.command(self.command_in_force, action[n:] * self.body.torque_limits)

    def applied_torques(self, state: BodyState) -> np.ndarray:
        return state.joint_torques + self.servos.offsets  # the motors' of the last physics step, plus the offsets

    def joint_powers(self, joint_states) -> list[float]:
        return [abs((s[3] + o) * s[1]) for s, o in zip(joint_states, self.servos.offset_floats)]
