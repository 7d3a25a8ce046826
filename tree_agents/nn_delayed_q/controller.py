"""The nets as a base controller of ``ScaledControllerActions``: they propose the controlled joints'
changes, the teacher (the hand-coded gait) still proposes the joints the nets do not drive."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk_env.wrappers import JointController
from tree_agents.nn_delayed_q.nets import JointNets, n_phase_features, net_features


class FeatureReader:
    """
    Reads the nets' inputs (cycle phase, foot contacts, the controlled joints' angles) out of
    observations by name.

    :param observation_names: the env's observation names (a trailing ``cycle_phase`` is fine: the
        indices read here come before it)
    :param joints: the controlled joints, whose ``<joint>_pos`` entries are read
    :param phase_encoding: ``"linear"`` or ``"sincos"``
    """

    def __init__(self, observation_names: Sequence[str], joints: Sequence[str], phase_encoding: str) -> None:
        names = list(observation_names)
        wanted = ["left_foot_contact", "right_foot_contact", *(f"{j}_pos" for j in joints)]
        missing = [n for n in wanted if n not in names]
        if missing:
            raise ValueError(f"observation_names lacks {missing}")
        self.phase_encoding = phase_encoding
        self.n_inputs = n_phase_features(phase_encoding) + 2 + len(joints)
        self._left, self._right = names.index(wanted[0]), names.index(wanted[1])
        self._pos = np.array([names.index(n) for n in wanted[2:]], dtype=np.int64)

    def features(self, observation: np.ndarray, phase: np.ndarray | float) -> np.ndarray:
        """
        :param observation: shape (obs_dim,) or (batch, obs_dim)
        :param phase: cycle phase(s) in [0, 1) of the same steps
        :return: float32 net inputs, shape (batch, n_inputs)
        """
        obs = np.atleast_2d(np.asarray(observation))
        phase = np.broadcast_to(np.asarray(phase, dtype=np.float64).reshape(-1), (len(obs),))
        return net_features(phase, obs[:, self._left], obs[:, self._right], obs[:, self._pos], self.phase_encoding)


class NetController:
    """
    ``propose(observation, phase)``: the teacher's proposal for every joint, with the controlled
    joints' entries replaced by the nets' steps.

    :param teacher: the controller the nets imitate (``baselines.HandCodedGait``)
    :param nets: the per-joint nets, in the order of ``joint_index``
    :param reader: reads the nets' inputs from an observation
    :param joint_index: action indices of the joints the nets drive
    """

    def __init__(
        self, teacher: JointController, nets: JointNets, reader: FeatureReader, joint_index: np.ndarray
    ) -> None:
        self.teacher = teacher
        self.nets = nets
        self.reader = reader
        self.joint_index = np.asarray(joint_index, dtype=np.int64)
        # ScaledControllerActions reads the cycle length from its controller.
        self.cycle_steps = getattr(teacher, "cycle_steps", None)

    def propose(self, observation: np.ndarray, phase: float) -> np.ndarray:
        """
        :param observation: the env's observation, without the wrapper's phase entry
        :param phase: the cycle phase in [0, 1) of this control step
        :return: radians, one per env joint in action order
        """
        proposal = np.array(self.teacher.propose(observation, phase), dtype=np.float64)
        proposal[self.joint_index] = self.nets.predict_steps(self.reader.features(observation, phase))[0]
        return proposal
