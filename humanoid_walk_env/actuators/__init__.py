"""One actuator per control mode: it takes the action at the control step and commands the motors before each
physics step. ``make_actuator`` builds the one an env's arguments ask for."""

from __future__ import annotations

import numpy as np

from humanoid_walk_env.actuators.base import Actuator
from humanoid_walk_env.actuators.pd import PDActuator
from humanoid_walk_env.actuators.position import PositionActuator, motor_force_scale
from humanoid_walk_env.actuators.torque import TorqueActuator
from humanoid_walk_env.body import Humanoid

#: Actuator class per ``control`` argument.
ACTUATORS: dict[str, type[Actuator]] = {"position": PositionActuator, "torque": TorqueActuator, "pd": PDActuator}
CONTROL_MODES = tuple(ACTUATORS)


def make_actuator(
    control: str,
    body: Humanoid,
    joint_mid: np.ndarray,
    joint_half: np.ndarray,
    *,
    frame_skip: int,
    physics_dt: float,
    one_call: bool,
    aided: bool,
    pd_kp: np.ndarray,
    pd_kd: np.ndarray,
) -> Actuator:
    """The actuator of a control mode for a body.

    :param control: one of ``CONTROL_MODES``
    :param body: the humanoid
    :param joint_mid: per joint, the middle of its range (rad)
    :param joint_half: per joint, half its range (rad)
    :param frame_skip: physics steps per control step
    :param physics_dt: seconds per physics step
    :param one_call: a control step is one ``stepSimulation`` call (else one call per physics step)
    :param aided: the balance aid is on
    :param pd_kp: the pd servos' stiffness per joint (used by ``"pd"`` only)
    :param pd_kd: their damping per joint
    """
    if control == "position":
        scale = motor_force_scale(body.quirks, frame_skip, aided, one_call)
        return PositionActuator(body, joint_mid, joint_half, scale)
    if control == "torque":
        send_at_command = one_call or (aided and body.quirks.aided_torque_sent_twice)
        return TorqueActuator(body, per_substep=not one_call, send_at_command=send_at_command)
    if control == "pd":
        return PDActuator(body, joint_mid, joint_half, pd_kp, pd_kd, physics_dt)
    raise ValueError(f"control must be one of {list(CONTROL_MODES)}, got {control!r}")


__all__ = [
    "ACTUATORS",
    "CONTROL_MODES",
    "Actuator",
    "PDActuator",
    "PositionActuator",
    "TorqueActuator",
    "make_actuator",
    "motor_force_scale",
]
