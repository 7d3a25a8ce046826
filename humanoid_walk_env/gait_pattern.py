"""The walking pattern as joint targets for any cycle phase: the hand-coded gait's trajectory and the
source of PostureActions' default key postures.

It is a reference trajectory, not an agent, so it lives beside the env; ``baselines.HandCodedGait``
drives it with a cycle counter. The formulas are the ones the prototype measured walking (22 m in
1,000 steps with the balance aid, docs in /work/shared/design/findings.md), phi = 2 pi phase:

- hip_y = hip_offset + hip_amplitude * sin(phi)            (negative hip_y swings the foot forward)
- knee = knee_offset - knee_amplitude * max(0, -cos(phi))  (the knee bends while the leg swings)
- ankle_y = knee - hip_y + toe_push * max(0, sin(phi))     (foot flat, toe pushes off behind the body)

The left leg runs half a cycle behind the right. Joints the pattern does not drive stay at 0 rad
(clipped into their range), as in the env's start pose.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

_SIDES = (("right", 0.0), ("left", 0.5))


@dataclass(frozen=True)
class GaitPattern:
    """Parameters of the sagittal walking pattern (radians).

    :param hip_offset: mean hip_y
    :param hip_amplitude: amplitude of the hip_y swing
    :param knee_offset: knee angle of the stance leg (negative is flexion)
    :param knee_amplitude: extra knee flexion at mid-swing
    :param toe_push: extra toe-down ankle angle while the leg is behind the body
    :param arm_swing: amplitude of each shoulder1 swinging against the same side's leg (0: arms still)
    """

    hip_offset: float = -0.15
    hip_amplitude: float = 0.45
    knee_offset: float = -0.1
    knee_amplitude: float = 0.9
    toe_push: float = 0.2
    arm_swing: float = 0.0

    def targets(
        self,
        phase: float | np.ndarray,
        joint_names: Sequence[str],
        joint_lower: np.ndarray,
        joint_upper: np.ndarray,
    ) -> np.ndarray:
        """Joint targets at cycle ``phase`` (fraction of a cycle; any real, taken modulo 1).

        :param phase: a phase or an array of phases (vectorised over its shape)
        :param joint_names: the env's joint names in action order; legs are found by name
        :param joint_lower: lower joint limits, radians
        :param joint_upper: upper joint limits, radians
        :return: radians, shape ``phase.shape + (n_joints,)``, clipped into the joint ranges
        """
        phase = np.asarray(phase, dtype=np.float64)
        index = {name: i for i, name in enumerate(joint_names)}
        out = np.zeros((*phase.shape, len(joint_names)))
        for side, lag in _SIDES:
            phi = 2.0 * np.pi * (phase - lag)
            hip = self.hip_offset + self.hip_amplitude * np.sin(phi)
            knee = self.knee_offset - self.knee_amplitude * np.maximum(0.0, -np.cos(phi))
            ankle = knee - hip + self.toe_push * np.maximum(0.0, np.sin(phi))
            for joint, value in (("hip_y", hip), ("knee", knee), ("ankle_y", ankle)):
                if f"{side}_{joint}" in index:  # models without ankles simply skip them
                    out[..., index[f"{side}_{joint}"]] = value
            if self.arm_swing and f"{side}_shoulder1" in index:
                # Against the legs: the arm goes forward while the same side's leg goes back.
                out[..., index[f"{side}_shoulder1"]] = -self.arm_swing * np.sin(phi)
        return np.clip(out, joint_lower, joint_upper)

    def key_postures(
        self,
        joint_names: Sequence[str],
        joint_lower: np.ndarray,
        joint_upper: np.ndarray,
        n_frames: int = 4,
        neutral: bool = True,
    ) -> np.ndarray:
        """The pattern's key frames at evenly spaced phases, plus the neutral stance.

        :param joint_names: the env's joint names in action order
        :param joint_lower: lower joint limits, radians
        :param joint_upper: upper joint limits, radians
        :param n_frames: key frames per cycle (4: quarter-cycle steps, as the prototype used)
        :param neutral: append the neutral stance (every joint at 0, clipped into its range)
        :return: radians, shape ``(n_frames + neutral, n_joints)``
        """
        if n_frames < 1:
            raise ValueError(f"n_frames must be >= 1, got {n_frames}")
        frames = self.targets(np.arange(n_frames) / n_frames, joint_names, joint_lower, joint_upper)
        if neutral:
            stance = np.clip(np.zeros(len(joint_names)), joint_lower, joint_upper)
            frames = np.vstack((frames, stance))
        return frames
