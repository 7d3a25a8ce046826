"""What BalancedGait's parts read from one observation of the v1 body: joint angles and speeds, the torso's
attitude, rates and velocity, the feet's contacts (nothing of the simulator a robot lacks)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from baselines._joint_space import JointSpace
from baselines.kinematics import SIDES, rotation
from humanoid_walk_env.walk_env import JOINT_VELOCITY_SCALE

#: The observation entries the controller reads, beside the joints' angles and speeds.
NEEDED_OBSERVATIONS = (
    "torso_roll", "torso_pitch", "torso_yaw", "torso_vx", "torso_vy", "torso_wx", "torso_wy", "torso_wz",
    "left_foot_contact", "right_foot_contact",
)  # fmt: skip
LEG_JOINTS = ("hip_x", "hip_z", "hip_y", "knee", "ankle_y", "ankle_x")


@dataclass(frozen=True)
class BodyReading:
    """One observation, in physical units (rad, rad/s, m/s; world frame).

    :param q: joint angles in action order
    :param qd: joint speeds in action order
    :param joints: joint angles by name (the kinematics' input)
    :param roll: the torso's roll
    :param pitch: its pitch
    :param yaw: its yaw
    :param rotation: its rotation matrix (:func:`baselines.kinematics.rotation`)
    :param rates: its angular velocity (3,)
    :param velocity: its centre of mass's horizontal velocity, z set to 0 (3,)
    :param contact: (right, left) foot touches the ground
    """

    q: np.ndarray
    qd: np.ndarray
    joints: dict[str, float]
    roll: float
    pitch: float
    yaw: float
    rotation: np.ndarray
    rates: np.ndarray
    velocity: np.ndarray
    contact: tuple[bool, bool]


class BodyObservation:
    """Where the body's facts stand in the env's observation, and how to read them.

    :param joints: the env's joint facts (:meth:`baselines._joint_space.JointSpace.of`)
    :raises ValueError: an observation without the v1 body's entries, naming what is missing
    """

    def __init__(self, joints: JointSpace) -> None:
        names, obs = joints.joint_names, joints.observation_names
        missing = [f"{s}_{j}" for s in SIDES for j in LEG_JOINTS if f"{s}_{j}" not in names]
        missing += [n for n in NEEDED_OBSERVATIONS if n not in obs]
        if missing or "abdomen_y" not in names:
            raise ValueError(f"BalancedGait needs the humanoid17_v1 body (HumanoidWalk-v1); missing {missing}")
        self.joint_names = names
        self.mid = 0.5 * (joints.joint_upper + joints.joint_lower)
        self.half = 0.5 * (joints.joint_upper - joints.joint_lower)
        self.n = len(names)
        self._index = {name: obs.index(name) for name in NEEDED_OBSERVATIONS}
        self._q0 = _block(obs, [f"{name}_pos" for name in names])
        self._qd0 = _block(obs, [f"{name}_vel" for name in names])

    def read(self, o: np.ndarray) -> BodyReading:
        """The body's state in one observation ``o`` (the env's, float64)."""
        ix = self._index
        q = self.mid + o[self._q0 : self._q0 + self.n] * self.half
        qd = o[self._qd0 : self._qd0 + self.n] * (1.0 / JOINT_VELOCITY_SCALE)  # the env scales joint speeds
        roll, pitch, yaw = o[ix["torso_roll"]], o[ix["torso_pitch"]], o[ix["torso_yaw"]]
        return BodyReading(
            q=q,
            qd=qd,
            joints=dict(zip(self.joint_names, q)),
            roll=roll,
            pitch=pitch,
            yaw=yaw,
            rotation=rotation(roll, pitch, yaw),
            rates=np.array([o[ix["torso_wx"]], o[ix["torso_wy"]], o[ix["torso_wz"]]], dtype=np.float64),
            velocity=np.array([o[ix["torso_vx"]], o[ix["torso_vy"]], 0.0], dtype=np.float64),
            contact=(bool(o[ix["right_foot_contact"]] > 0.5), bool(o[ix["left_foot_contact"]] > 0.5)),
        )


def _block(names: tuple[str, ...], wanted: list[str]) -> int:
    """Where ``wanted`` starts in the observation (its names in a row, as the env lays them out)."""
    start = names.index(wanted[0]) if wanted[0] in names else -1
    if start < 0 or list(names[start : start + len(wanted)]) != wanted:
        raise ValueError(f"BalancedGait needs the observation to hold {wanted[0]} .. {wanted[-1]} in a row")
    return start
