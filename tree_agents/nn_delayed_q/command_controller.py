"""NNDelayedQ over a controller a learner can steer (``ControllerCommandActions``): the nets imitate a
feedback teacher's *actions* (e.g. ``baselines.BalancedGait``'s, in whatever control mode it uses), and
phase 2's Q-learner picks the teacher's command (e.g. its target speed) per decision instead of the
paper's per-joint scales of 0.8 / 1.0 / 1.2.

Why this action set: scaling a feedback controller's torques by 20 % breaks the feedback it balances
with; choosing its command keeps the feedback in the loop and still lets the learner walk faster than
the teacher walks by default (the paper's aim for phase 2).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from humanoid_walk_env.wrappers import COMMAND_PREFIX, PHASE_NAME
from tree_agents.nn_delayed_q.controller import FeatureReader
from tree_agents.nn_delayed_q.nets import JointNets

#: The suffix of a torque offset's action name in ``control="pd"``.
OFFSET_SUFFIX = "_offset"


class CommandFeatures:
    """The nets' inputs in a command env: :class:`FeatureReader`'s (phase, contacts, joint angles,
    balance entries) and then the command's values.

    :param observation_names: the wrapped observation's names (``command_<name>`` entries and
        ``cycle_phase`` appended by ``ControllerCommandActions``)
    :param joints: the action entries the nets drive (``<joint>`` or ``<joint>_offset``: each joint's
        angle is an input once, with ``joint_angles``)
    :param phase_encoding: ``"linear"`` or ``"sincos"``
    :param joint_angles: include the joints' angles
    :param net_inputs: ``"paper"`` or ``"balance"``
    """

    def __init__(
        self,
        observation_names: Sequence[str],
        joints: Sequence[str],
        phase_encoding: str,
        joint_angles: bool = True,
        net_inputs: str = "paper",
    ) -> None:
        names = list(observation_names)
        if PHASE_NAME not in names:
            raise ValueError(f"observation_names lacks {PHASE_NAME!r} (ControllerCommandActions(append_phase=True))")
        # A joint's angle once, whether the nets drive its target, its torque offset or both.
        angles = list(dict.fromkeys(j.removesuffix(OFFSET_SUFFIX) for j in joints))
        self.reader = FeatureReader(names, angles, phase_encoding, joint_angles=joint_angles, net_inputs=net_inputs)
        self._phase = names.index(PHASE_NAME)
        self._command = np.array([i for i, n in enumerate(names) if n.startswith(COMMAND_PREFIX)], dtype=np.int64)
        self.n_inputs = self.reader.n_inputs + len(self._command)

    def features(self, observation: np.ndarray) -> np.ndarray:
        """
        :param observation: wrapped observation(s), shape (obs_dim,) or (batch, obs_dim)
        :return: float32 net inputs, shape (batch, n_inputs)
        """
        obs = np.atleast_2d(np.asarray(observation))
        x = self.reader.features(obs, obs[:, self._phase])
        if len(self._command) == 0:
            return x
        return np.concatenate([x, obs[:, self._command].astype(np.float32)], axis=1)


class NetCommandController:
    """The nets in the teacher's place inside ``ControllerCommandActions``: the teacher still runs its
    state machine (its phase, like the paper's cycle clock, is a net input) and proposes the joints the
    nets do not drive; the nets give the action of every joint in ``joint_index``.

    :param teacher: the imitated controller (``predict``, ``set_command``, ``phase``)
    :param nets: one net per driven joint, in the order of ``joint_index``
    :param features: reads the nets' inputs from the wrapped observation
    :param joint_index: action indices of the joints the nets drive
    :param command_names: the command's names, in the wrapper's order
    :param append_command: whether the wrapper appends the command to its observation
    """

    def __init__(
        self,
        teacher: Any,
        nets: JointNets,
        features: CommandFeatures,
        joint_index: np.ndarray,
        command_names: Sequence[str],
        append_command: bool = True,
    ) -> None:
        self.teacher = teacher
        self.nets = nets
        self.features = features
        self.joint_index = np.asarray(joint_index, dtype=np.int64)
        self.command_names = tuple(command_names)
        self.append_command = bool(append_command)
        self.cycle_steps = getattr(teacher, "cycle_steps", None)
        self._command = np.zeros(len(self.command_names), dtype=np.float32)

    def set_command(self, command: Mapping[str, float]) -> None:
        """Pass the command to the teacher, and keep its values for the nets' inputs."""
        self.teacher.set_command(command)
        for i, name in enumerate(self.command_names):
            if name in command:
                self._command[i] = float(command[name])

    def phase(self, state: Any) -> float:
        """The teacher's cycle phase for its state."""
        return float(self.teacher.phase(state))

    def predict(
        self, observation: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, Any]:
        """The teacher's action with the driven joints' entries from the nets, and the teacher's next state."""
        phase = 0.0 if state is None else self.phase(state) % 1.0
        action, next_state = self.teacher.predict(observation, state, episode_start, deterministic)
        action = np.array(action, dtype=np.float32, copy=True)
        parts = [np.asarray(observation, dtype=np.float32)]
        if self.append_command:
            parts.append(self._command)
        parts.append(np.array([phase], dtype=np.float32))
        x = self.features.features(np.concatenate(parts))
        action[self.joint_index] = np.clip(self.nets.predict_steps(x)[0], -1.0, 1.0)
        return action, next_state
