"""PostureActions: Discrete(K), each action moves the joint targets toward one of K key postures."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from humanoid_walk_env.gait_pattern import GaitPattern
from humanoid_walk_env.wrappers.target_stepper import TargetStepper, check_positive_float

PostureSpec = Mapping[str, float] | Sequence[float] | np.ndarray


class PostureActions(TargetStepper, gym.utils.RecordConstructorArgs):
    """``Discrete(K)``: action k moves every joint target toward posture k by at most ``step_size``
    radians per control step, and the choice is held for ``decision_interval`` control steps.

    The prototype found both halves essential for tabular Q-learning: targets that jump straight to the
    posture make the body hop backwards, and deciding at every 60 Hz control step learns 5x slower than
    deciding every 5-10 steps (measured in the prototype that preceded the project).

    :param env: a HumanoidWalkEnv (possibly wrapped) in position control
    :param postures: K postures, each a mapping joint name -> radians (joints left out stay at 0 rad,
        clipped into their range) or a full vector of ``n_joints`` radians in action order; values are
        clipped into the joint ranges. None: the hand-coded gait's 4 key frames at quarter-cycle phases,
        then the neutral stance (5 actions; action 4 is neutral).
    :param step_size: the most a target moves per control step, radians
    :param decision_interval: control steps per agent decision
    """

    def __init__(
        self,
        env: gym.Env,
        postures: Sequence[PostureSpec] | np.ndarray | None = None,
        step_size: float = 0.05,
        decision_interval: int = 5,
    ) -> None:
        # Recorded so that gymnasium can re-create the wrapped env from its spec (check_env does).
        gym.utils.RecordConstructorArgs.__init__(
            self, postures=postures, step_size=step_size, decision_interval=decision_interval
        )
        super().__init__(env, decision_interval)
        self.step_size = check_positive_float("step_size", step_size)
        if postures is None:
            self.postures = GaitPattern().key_postures(self.joint_names, self.joint_lower, self.joint_upper)
        else:
            self.postures = self._posture_array(postures)
        self.action_space = spaces.Discrete(len(self.postures))

    def _posture_array(self, postures: Sequence[PostureSpec] | np.ndarray) -> np.ndarray:
        if isinstance(postures, (str, Mapping)) or len(postures) == 0:
            raise ValueError(f"postures must be a non-empty sequence of postures, got {postures!r}")
        n = len(self.joint_names)
        rows = []
        for k, posture in enumerate(postures):
            if isinstance(posture, Mapping):
                unknown = [name for name in posture if name not in self.joint_names]
                if unknown:
                    raise ValueError(
                        f"postures[{k}] has unknown joint names {unknown}; allowed: {list(self.joint_names)}"
                    )
                row = np.zeros(n)
                for name, value in posture.items():
                    row[self.joint_names.index(name)] = value
            else:
                row = np.asarray(posture, dtype=np.float64)
                if row.shape != (n,):
                    raise ValueError(
                        f"postures[{k}] must be a mapping joint name -> radians or {n} radians, got shape {row.shape}"
                    )
            if not np.all(np.isfinite(row)):
                raise ValueError(f"postures[{k}] must be finite radians, got {row.tolist()}")
            rows.append(row)
        return np.clip(np.array(rows), self.joint_lower, self.joint_upper)

    def _move_targets(self, action: Any, obs: np.ndarray) -> None:
        goal = self.postures[int(action)]
        self.targets += np.clip(goal - self.targets, -self.step_size, self.step_size)
