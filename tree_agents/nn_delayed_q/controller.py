"""The nets as a base controller of ``ScaledControllerActions``: they propose the controlled joints'
changes, the teacher (the hand-coded gait) still proposes the joints the nets do not drive."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk_env.wrappers import JointController
from tree_agents.nn_delayed_q.nets import JointNets, n_phase_features, net_features

#: The nets' input sets: the paper's (phase, foot contacts, joint angles), or those plus what a balance
#: controller's feedback reads (torso tilt and its rate, the torso's velocity, the head over the feet,
#: the observation's stand-in for the centre of mass relative to the support), each scaled to about
#: [-1, 1] in a walk so that no input swamps the sigmoids.
NET_INPUTS = ("paper", "balance")
BALANCE_INPUTS = {
    "torso_roll": 5.0,
    "torso_pitch": 5.0,
    "torso_wx": 1.0,
    "torso_wy": 1.0,
    "torso_vx": 1.0,
    "torso_vy": 1.0,
    "head_forward": 5.0,
    "head_lateral": 5.0,
}


class FeatureReader:
    """
    Reads the nets' inputs (cycle phase, foot contacts, the controlled joints' angles, and with
    ``net_inputs="balance"`` the balance entries of ``BALANCE_INPUTS``) out of observations by name.

    :param observation_names: the env's observation names (a trailing ``cycle_phase`` is fine: the
        indices read here come before it)
    :param joints: the controlled joints, whose ``<joint>_pos`` entries are read
    :param phase_encoding: ``"linear"`` or ``"sincos"``
    :param joint_angles: include the foot contacts and the joints' angles (the paper's inputs), else
        the phase alone. Nets that predict targets go without: a joint's measured angle is nearly its
        last target, so they would learn to copy it and the difference between two phases' outputs
        would vanish; and inputs that change during a cycle break the telescoping of its steps.
    :param net_inputs: ``"paper"`` or ``"balance"`` (adds the foot contacts, whatever ``joint_angles``,
        and the balance entries: the feedback a teacher that balances acts on)
    """

    def __init__(
        self,
        observation_names: Sequence[str],
        joints: Sequence[str],
        phase_encoding: str,
        joint_angles: bool = True,
        net_inputs: str = "paper",
    ) -> None:
        if net_inputs not in NET_INPUTS:
            raise ValueError(f"net_inputs must be one of {NET_INPUTS}, got {net_inputs!r}")
        names = list(observation_names)
        wanted = ["left_foot_contact", "right_foot_contact", *(f"{j}_pos" for j in joints)]
        balance = list(BALANCE_INPUTS) if net_inputs == "balance" else []
        missing = [n for n in [*wanted, *balance] if n not in names]
        if missing:
            raise ValueError(f"observation_names lacks {missing}")
        self.phase_encoding = phase_encoding
        self.joint_angles = bool(joint_angles)
        self.net_inputs = net_inputs
        self._n_phase = n_phase_features(phase_encoding)
        self._left, self._right = names.index(wanted[0]), names.index(wanted[1])
        self._pos = np.array([names.index(n) for n in wanted[2:]], dtype=np.int64)
        self._balance = np.array([names.index(n) for n in balance], dtype=np.int64)
        self._balance_scale = np.array([BALANCE_INPUTS[n] for n in balance], dtype=np.float64)
        if self.joint_angles:
            base = 2 + len(joints)
        else:
            base = 2 if balance else 0  # contacts come with the balance inputs
        self.n_inputs = self._n_phase + base + len(balance)

    def features(self, observation: np.ndarray, phase: np.ndarray | float) -> np.ndarray:
        """
        :param observation: shape (obs_dim,) or (batch, obs_dim)
        :param phase: cycle phase(s) in [0, 1) of the same steps
        :return: float32 net inputs, shape (batch, n_inputs)
        """
        obs = np.atleast_2d(np.asarray(observation))
        phase = np.broadcast_to(np.asarray(phase, dtype=np.float64).reshape(-1), (len(obs),))
        x = net_features(phase, obs[:, self._left], obs[:, self._right], obs[:, self._pos], self.phase_encoding)
        if not self.joint_angles:
            x = x[:, : self._n_phase + (2 if len(self._balance) else 0)]
        if len(self._balance) == 0:
            return x
        extra = (obs[:, self._balance].astype(np.float64) * self._balance_scale).astype(np.float32)
        return np.concatenate([x, extra], axis=1)


NET_OUTPUTS = ("step", "target")


class NetController:
    """
    ``propose(observation, phase)``: the teacher's proposal for every joint, with the controlled
    joints' entries replaced by the nets' steps.

    With ``net_output="step"`` (the paper's) a net's output is the step itself. With ``"target"`` a
    net gives the joint's target at a phase and the step is its difference between this step's phase
    and the next one, f(phase + 1/cycle, x) - f(phase, x): the steps of a cycle then add up to about
    zero whatever the net's error, so the targets cannot drift away cycle after cycle.

    :param teacher: the controller the nets imitate (``baselines.HandCodedGait``)
    :param nets: the per-joint nets, in the order of ``joint_index``
    :param reader: reads the nets' inputs from an observation
    :param joint_index: action indices of the joints the nets drive
    :param net_output: ``"step"`` or ``"target"``
    :param cycle_steps: control steps per cycle (for ``"target"``); default: the teacher's
    """

    def __init__(
        self,
        teacher: JointController,
        nets: JointNets,
        reader: FeatureReader,
        joint_index: np.ndarray,
        net_output: str = "step",
        cycle_steps: int | None = None,
    ) -> None:
        if net_output not in NET_OUTPUTS:
            raise ValueError(f"net_output must be one of {NET_OUTPUTS}, got {net_output!r}")
        self.teacher = teacher
        self.nets = nets
        self.reader = reader
        self.joint_index = np.asarray(joint_index, dtype=np.int64)
        self.net_output = net_output
        # ScaledControllerActions reads the cycle length from its controller.
        self.cycle_steps = cycle_steps if cycle_steps is not None else getattr(teacher, "cycle_steps", None)

    def propose(self, observation: np.ndarray, phase: float) -> np.ndarray:
        """
        :param observation: the env's observation, without the wrapper's phase entry
        :param phase: the cycle phase in [0, 1) of this control step
        :return: radians, one per env joint in action order
        """
        proposal = np.array(self.teacher.propose(observation, phase), dtype=np.float64)
        if self.net_output == "step":
            proposal[self.joint_index] = self.nets.predict_steps(self.reader.features(observation, phase))[0]
        else:
            both = self.reader.features(
                np.stack([observation, observation]), [(phase + 1.0 / self.cycle_steps) % 1.0, phase]
            )
            next_and_now = self.nets.predict_steps(both)
            proposal[self.joint_index] = next_and_now[0] - next_and_now[1]
        return proposal
