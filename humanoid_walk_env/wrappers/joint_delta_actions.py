"""JointDeltaActions: each joint target moves by -delta, 0 or +delta per control step."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from humanoid_walk_env.wrappers.target_stepper import (
    TargetStepper,
    check_positive_float,
    joint_indices,
)


class JointDeltaActions(TargetStepper, gym.utils.RecordConstructorArgs):
    """Per-joint target steps.

    - ``flat=False``: ``MultiDiscrete([3] * n)``, entry j in {0, 1, 2} moves joint j by -delta, 0, +delta
      (every joint at once; for PPO).
    - ``flat=True``: ``Discrete(2 n + 1)``, action 0 holds every target, action 1 + 2 j lowers joint j by
      delta and 2 + 2 j raises it (one joint per decision; for DQN and the tree agent).

    The move repeats at every control step of the decision; targets stay inside the joint ranges.

    :param env: a HumanoidWalkEnv (possibly wrapped) in position control
    :param delta: target change per control step, radians
    :param joints: the joint names the actions move (None: all, in action order); the rest hold
    :param flat: one Discrete action space instead of MultiDiscrete
    :param decision_interval: control steps per agent decision
    """

    def __init__(
        self,
        env: gym.Env,
        delta: float = 0.05,
        joints: Sequence[str] | None = None,
        flat: bool = False,
        decision_interval: int = 1,
    ) -> None:
        # Recorded so that gymnasium can re-create the wrapped env from its spec (check_env does).
        gym.utils.RecordConstructorArgs.__init__(
            self, delta=delta, joints=joints, flat=flat, decision_interval=decision_interval
        )
        super().__init__(env, decision_interval)
        self.delta = check_positive_float("delta", delta)
        self.joint_index = joint_indices(self.joint_names, joints, "joints")
        self.controlled_joints = tuple(self.joint_names[i] for i in self.joint_index)
        self.flat = bool(flat)
        n = len(self.joint_index)
        self.action_space = spaces.Discrete(2 * n + 1) if self.flat else spaces.MultiDiscrete([3] * n)
        self._step = np.zeros(len(self.joint_names))

    def direction(self, action: Any) -> np.ndarray:
        """The -1/0/+1 move of every joint (action order) that ``action`` makes.

        :param action: an element of the action space
        """
        direction = np.zeros(len(self.joint_names))
        if self.flat:
            a = int(action)
            if a > 0:
                direction[self.joint_index[(a - 1) // 2]] = 1.0 if a % 2 == 0 else -1.0
        else:
            direction[self.joint_index] = np.asarray(action, dtype=np.float64) - 1.0
        return direction

    def _move_targets(self, action: Any, obs: np.ndarray) -> None:
        self.targets += self.delta * self.direction(action)
