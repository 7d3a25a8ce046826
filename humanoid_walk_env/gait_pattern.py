"""The walking pattern as joint targets for any cycle phase: the hand-coded gait's trajectory and the
source of PostureActions' default key postures.

It is a reference trajectory, not an agent, so it lives beside the env; ``baselines.HandCodedGait``
drives it with a cycle counter. The formulas are the ones the prototype measured walking (22 m in
1,000 steps with the balance aid, measured in the prototype that preceded the project), phi = 2 pi phase:

- hip_y = hip_offset + hip_amplitude * sin(phi)            (negative hip_y swings the foot forward)
- knee = knee_offset - knee_amplitude * max(0, -cos(phi))  (the knee bends while the leg swings)
- ankle_y = knee - hip_y + toe_push * max(0, sin(phi))     (foot flat, toe pushes off behind the body)

The left leg runs half a cycle behind the right. Joints the pattern does not drive stay at 0 rad
(clipped into their range), as in the env's start pose.
"""

from __future__ import annotations

import math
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
        return self.bind(joint_names, joint_lower, joint_upper).targets(phase)

    def bind(self, joint_names: Sequence[str], joint_lower: np.ndarray, joint_upper: np.ndarray) -> BoundGait:
        """The pattern for one body, its joint lookups done once (for the per-step path).

        :param joint_names: the env's joint names in action order
        :param joint_lower: lower joint limits, radians
        :param joint_upper: upper joint limits, radians
        """
        return BoundGait(self, joint_names, joint_lower, joint_upper)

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


class BoundGait:
    """A :class:`GaitPattern` bound to one body's joints.

    :param pattern: the pattern's parameters
    :param joint_names: the env's joint names in action order; legs are found by name
    :param joint_lower: lower joint limits, radians
    :param joint_upper: upper joint limits, radians
    """

    def __init__(
        self, pattern: GaitPattern, joint_names: Sequence[str], joint_lower: np.ndarray, joint_upper: np.ndarray
    ) -> None:
        self.pattern = pattern
        self.joint_lower = np.asarray(joint_lower, dtype=np.float64)
        self.joint_upper = np.asarray(joint_upper, dtype=np.float64)
        self.neutral = np.clip(np.zeros(len(joint_names)), self.joint_lower, self.joint_upper)
        self._lags = np.array([lag for _, lag in _SIDES])
        names = list(joint_names)
        # Per driven joint: (columns in the action vector, which sides have it); models without
        # ankles or arms simply lack those columns.
        self._columns: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        for joint in ("hip_y", "knee", "ankle_y", "shoulder1"):
            sides = [k for k, (side, _) in enumerate(_SIDES) if f"{side}_{joint}" in names]
            cols = [names.index(f"{_SIDES[k][0]}_{joint}") for k in sides]
            self._columns[joint] = (np.array(cols, dtype=np.int64), np.array(sides, dtype=np.int64))
        # The same as plain (side, column) pairs for the scalar path, where numpy's per-call overhead
        # on 17 numbers costs more than the arithmetic.
        self._pairs = {
            joint: list(zip(sides.tolist(), cols.tolist())) for joint, (cols, sides) in self._columns.items()
        }

    def targets(self, phase: float | np.ndarray) -> np.ndarray:
        """Joint targets at cycle ``phase``: radians, shape ``phase.shape + (n_joints,)``, in range.

        :param phase: a phase or an array of phases (fraction of a cycle)
        """
        if np.ndim(phase) == 0:
            return self._targets_at(float(phase))
        p = self.pattern
        phase = np.asarray(phase, dtype=np.float64)
        phi = 2.0 * np.pi * (phase[..., None] - self._lags)  # (..., side)
        sin, cos = np.sin(phi), np.cos(phi)
        hip = p.hip_offset + p.hip_amplitude * sin
        knee = p.knee_offset - p.knee_amplitude * np.maximum(0.0, -cos)
        values = {"hip_y": hip, "knee": knee, "ankle_y": knee - hip + p.toe_push * np.maximum(0.0, sin)}
        if p.arm_swing:
            # Against the legs: the arm goes forward while the same side's leg goes back.
            values["shoulder1"] = -p.arm_swing * sin
        out = np.empty((*phase.shape, len(self.neutral)))
        out[...] = self.neutral
        for joint, value in values.items():
            cols, sides = self._columns[joint]
            out[..., cols] = value[..., sides]
        return np.clip(out, self.joint_lower, self.joint_upper, out=out)

    def _targets_at(self, phase: float) -> np.ndarray:
        p = self.pattern
        out = self.neutral.copy()
        for k, lag in enumerate(self._lags.tolist()):
            phi = 2.0 * math.pi * (phase - lag)
            sin, cos = math.sin(phi), math.cos(phi)
            hip = p.hip_offset + p.hip_amplitude * sin
            knee = p.knee_offset - p.knee_amplitude * max(0.0, -cos)
            values = {"hip_y": hip, "knee": knee, "ankle_y": knee - hip + p.toe_push * max(0.0, sin)}
            if p.arm_swing:
                values["shoulder1"] = -p.arm_swing * sin
            for joint, value in values.items():
                for side, col in self._pairs[joint]:
                    if side == k:
                        out[col] = value
        return np.clip(out, self.joint_lower, self.joint_upper, out=out)
