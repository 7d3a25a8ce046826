"""What every control mode offers the env: one interface, so a new mode is one new file."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk_env.body import BodyState


class Actuator:
    """Turns a checked action (in [-1, 1]) into motor commands.

    The env calls :meth:`command` once per control step, then, when the physics is stepped one physics step
    per call, :meth:`before_substep` before every physics step if ``per_substep`` is True.

    :ivar needs_substeps: the mode must recompute its command at the physics rate, so the env steps the
        physics one step per ``stepSimulation`` call (a class attribute)
    :ivar per_substep: ``before_substep`` runs before every physics step (set by the constructor)
    :ivar command_in_force: the motor command in force: joint targets (rad) or torques (N*m), by mode
    """

    needs_substeps: bool = False
    per_substep: bool = False
    command_in_force: np.ndarray

    @staticmethod
    def action_names(joint_names: Sequence[str]) -> tuple[str, ...]:
        """The name of every action entry: one per joint unless the mode says otherwise."""
        return tuple(joint_names)

    def reset(self, joint_positions: np.ndarray) -> None:
        """Command what holds the reset pose until the first action.

        :param joint_positions: the reset pose's joint angles, rad
        """
        raise NotImplementedError

    def command(self, action: np.ndarray) -> None:
        """Take the control step's action (finite, clipped to [-1, 1], float64).

        :param action: one entry per ``action_names``
        """
        raise NotImplementedError

    def before_substep(self) -> None:
        """Send what the coming physics step needs (only called when ``per_substep``)."""

    def applied_torques(self, state: BodyState) -> np.ndarray:
        """The joint torques of the step just taken (N*m), for the mechanical power.

        :param state: the state read after the step
        """
        return state.joint_torques

    def joint_powers(self, joint_states: Sequence[tuple]) -> list[float]:
        """``|tau * omega|`` per joint (W) from a raw ``getJointStates`` reading, as plain floats: the same
        numbers as ``abs(applied_torques(state) * state.joint_velocities)`` (the physics-rate power hook's path,
        where small numpy arrays cost more than the arithmetic).

        :param joint_states: ``getJointStates`` of the actuated joints: (angle, velocity, reaction forces,
            motor torque) each
        """
        return [abs(s[3] * s[1]) for s in joint_states]
