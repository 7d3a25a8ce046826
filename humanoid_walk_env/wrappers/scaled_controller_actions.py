"""ScaledControllerActions: a base controller proposes each joint's change, the action scales it
(the paper's NN + Q action set: the nets' outputs scaled down or up by 20 %)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from humanoid_walk_env.wrappers.target_stepper import TargetStepper, check_positive_int, joint_indices

#: The paper's six controlled joints: the sagittal hips, knees and ankles.
SAGITTAL_LEG_JOINTS = (
    "right_hip_y",
    "right_knee",
    "right_ankle_y",
    "left_hip_y",
    "left_knee",
    "left_ankle_y",
)
PHASE_NAME = "cycle_phase"


@runtime_checkable
class JointController(Protocol):
    """A base controller: the hand-coded gait (``baselines.HandCodedGait``) or the imitation nets."""

    def propose(self, observation: np.ndarray, phase: float) -> np.ndarray:
        """Each joint's target change for this control step.

        :param observation: the env's observation (without the wrapper's phase entry)
        :param phase: the cycle phase in [0, 1) of this control step
        :return: radians, one per env joint in action order
        """
        ...


class ScaledControllerActions(TargetStepper, gym.utils.RecordConstructorArgs):
    """Each control step the controller proposes a change per joint; the action picks a scale for each of
    ``joints`` (the other joints take the proposal unscaled) and the targets move by scale * proposal.

    - ``coordinated=False``: ``MultiDiscrete([len(scales)] * len(joints))``, each joint scaled on its own
      (the paper's agent, whose Q-values per joint are "learned in a vacuum");
    - ``coordinated=True``: ``Discrete(len(scales) ** len(joints))``, one joint action over all joints
      (the paper's proposed fix: 3 ** 6 = 729 actions).

    The wrapper owns the cycle phase: it starts at 0 on reset and advances by 1 / ``cycle_steps`` per
    control step; ``phase`` holds the next step's phase, ``info["cycle_phase"]`` reports it and, with
    ``append_phase``, it is the observation's last entry (named ``cycle_phase`` in
    ``observation_names``) so that an agent's discrete state can bin it.

    :param env: a HumanoidWalkEnv (possibly wrapped) in position control
    :param controller: proposes target changes, see :class:`JointController`
    :param scales: the scale factors an action chooses among, each > 0
    :param joints: the joint names whose proposals are scaled (default: the six sagittal leg joints)
    :param coordinated: one Discrete action over all joints instead of MultiDiscrete
    :param cycle_steps: control steps per cycle; None: ``controller.cycle_steps`` if it has one, else 1 s
    :param initial_targets: targets (radians, action order) to start each episode from; None: the start
        pose. A controller proposing differences of a trajectory (the gait) needs the trajectory's start,
        e.g. ``gait.targets_at(0.0)``.
    :param decision_interval: control steps per agent decision
    :param append_phase: append the cycle phase to the observation
    """

    def __init__(
        self,
        env: gym.Env,
        controller: JointController,
        scales: Sequence[float] = (0.8, 1.0, 1.2),
        joints: Sequence[str] | None = SAGITTAL_LEG_JOINTS,
        coordinated: bool = False,
        cycle_steps: int | None = None,
        initial_targets: np.ndarray | None = None,
        decision_interval: int = 1,
        append_phase: bool = True,
    ) -> None:
        # Recorded so that gymnasium can re-create the wrapped env from its spec (check_env does).
        gym.utils.RecordConstructorArgs.__init__(
            self, controller=controller, scales=scales, joints=joints, coordinated=coordinated,
            cycle_steps=cycle_steps, initial_targets=initial_targets, decision_interval=decision_interval,
            append_phase=append_phase,
        )  # fmt: skip
        super().__init__(env, decision_interval)
        if not callable(getattr(controller, "propose", None)):
            raise ValueError(f"controller must have propose(observation, phase), got {controller!r}")
        self.controller = controller
        self.scales = np.asarray(scales, dtype=np.float64)
        if self.scales.ndim != 1 or len(self.scales) < 1 or not np.all(np.isfinite(self.scales)):
            raise ValueError(f"scales must be a non-empty sequence of finite numbers, got {scales!r}")
        if np.any(self.scales <= 0):
            raise ValueError(f"scales must all be > 0, got {list(scales)}")
        self.joint_index = joint_indices(self.joint_names, joints, "joints")
        self.controlled_joints = tuple(self.joint_names[i] for i in self.joint_index)
        self.coordinated = bool(coordinated)
        if cycle_steps is None:
            cycle_steps = getattr(controller, "cycle_steps", None) or round(1.0 / self._base.dt)
        self.cycle_steps = check_positive_int("cycle_steps", cycle_steps)
        if initial_targets is not None:
            initial_targets = np.asarray(initial_targets, dtype=np.float64)
            if initial_targets.shape != (len(self.joint_names),) or not np.all(np.isfinite(initial_targets)):
                raise ValueError(
                    f"initial_targets must be {len(self.joint_names)} finite radians, got {initial_targets!r}"
                )
        self.initial_targets = initial_targets
        self.append_phase = bool(append_phase)

        k, n = len(self.scales), len(self.joint_index)
        if self.coordinated:
            self.action_space = spaces.Discrete(k**n)
        else:
            self.action_space = spaces.MultiDiscrete([k] * n)
        names = tuple(env.get_wrapper_attr("observation_names"))
        inner = env.observation_space
        if self.append_phase:
            self.observation_names = (*names, PHASE_NAME)
            self.observation_space = spaces.Box(
                np.append(inner.low, 0.0).astype(np.float32),
                np.append(inner.high, 1.0).astype(np.float32),
                dtype=np.float32,
            )
        else:
            self.observation_names = names
        self._step_count = 0
        self.phase = 0.0
        self._scale = np.ones(len(self.joint_names))

    def joint_scales(self, action: Any) -> np.ndarray:
        """The scale of every joint (action order) that ``action`` picks; 1.0 for the uncontrolled ones.

        :param action: an element of the action space
        """
        if self.coordinated:
            # Flat action a is the base-len(scales) number whose digits are the joints' scale indices.
            choice = np.array(np.unravel_index(int(action), (len(self.scales),) * len(self.joint_index)))
        else:
            choice = np.asarray(action, dtype=np.int64)
        scale = np.ones(len(self.joint_names))
        scale[self.joint_index] = self.scales[choice]
        return scale

    def _on_reset(self, obs: np.ndarray) -> None:
        super()._on_reset(obs)
        if self.initial_targets is not None:
            self.targets = self.initial_targets.copy()
        self._step_count = 0
        self.phase = 0.0

    def _move_targets(self, action: Any, obs: np.ndarray) -> None:
        proposal = np.asarray(self.controller.propose(obs, self.phase), dtype=np.float64)
        if proposal.shape != (len(self.joint_names),):
            raise ValueError(
                f"controller.propose must return {len(self.joint_names)} radians, got shape {proposal.shape}"
            )
        self.targets += self.joint_scales(action) * proposal

    def _after_control_step(self, obs: np.ndarray) -> None:
        super()._after_control_step(obs)
        self._step_count += 1
        self.phase = (self._step_count % self.cycle_steps) / self.cycle_steps

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        if not self.append_phase:
            return obs
        return np.append(obs, np.float32(self.phase)).astype(np.float32)

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = super().step(action)
        return obs, reward, terminated, truncated, {**info, PHASE_NAME: self.phase}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        obs, info = super().reset(seed=seed, options=options)
        return obs, {**info, PHASE_NAME: self.phase}
