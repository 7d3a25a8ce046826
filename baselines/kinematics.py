"""The v1 body's kinematics from its asset: rotations, the heading frame, and the leg chain's forward kinematics
(ankle, shin and foot frames, the sole's corners) relative to the torso's centre of mass.

Every controller part that needs where a foot is (BalancedGait's placement law, its ground sensing, push recovery)
reads it here, so there is one chain and one heading rotation. The chain's lengths come from the env
(``joint_origins``, ``base_inertial_position``), not from numbers typed in; the foot's box is the asset's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

#: The legs by index, as the controllers' state rows store them: 0 right, 1 left.
RIGHT, LEFT = 0, 1
SIDES = ("right", "left")

#: humanoid17_v1's foot (humanoid_walk_env/assets/humanoid17_v1.xml): the sole's four corners from the ankle_y
#: joint, in the foot's frame (the box at x 0.0417 +- 0.125, y +- 0.045; its bottom 0.145 m below the joint as
#: PyBullet loads the asset: the corners come within 1.2 cm of PyBullet's over a walk), and the ankle_x joint's
#: offset from the ankle_y joint (m).
SOLE_CORNERS = np.array([[x, y, -0.145] for x in (-0.0833, 0.1667) for y in (-0.045, 0.045)])
ANKLE_X_OFFSET = np.array([0.0, 0.0, -0.04])


def rx(a: float) -> np.ndarray:
    """The rotation by ``a`` rad about x."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def ry(a: float) -> np.ndarray:
    """The rotation by ``a`` rad about y."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rz(a: float) -> np.ndarray:
    """The rotation by ``a`` rad about z."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """The torso's rotation in the world from its Euler angles (PyBullet's convention: yaw, then pitch, then roll)."""
    return rz(yaw) @ ry(pitch) @ rx(roll)


def heading_frame(heading: float, x: float, y: float) -> tuple[float, float]:
    """A world-frame horizontal vector in the heading frame: (along the heading, to its left)."""
    ch, sh = math.cos(heading), math.sin(heading)
    return ch * x + sh * y, -sh * x + ch * y


def wrap_angle(a: float) -> float:
    """``a`` wrapped into [-pi, pi), rad."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@dataclass(frozen=True)
class LegChain:
    """The frames of the forward kinematics (humanoid17_v1: torso origin -> abdomen joint -> hip joint -> knee
    joint -> ankle_y joint), metres, from the env's ``joint_origins`` and ``base_inertial_position``.

    :param torso_com: the torso's inertial frame (the observed base position), torso frame
    :param abdomen: the abdomen joint, torso frame
    :param hip: the hip joints from the abdomen joint, per side
    :param knee: the knee from the hip, per side
    :param ankle: the ankle_y joint from the knee (the same on both sides)
    """

    torso_com: np.ndarray
    abdomen: np.ndarray
    hip: dict[int, np.ndarray]
    knee: dict[int, np.ndarray]
    ankle: np.ndarray

    @classmethod
    def of(cls, origins: Mapping[str, np.ndarray], torso_com: np.ndarray) -> LegChain:
        """The chain of a body from its joint origins (torso frame) and the torso's centre of mass.

        :raises ValueError: a body whose two shins differ
        """

        def link(a: str, b: str) -> np.ndarray:
            # Rounded as the origins are (the asset's lengths are given to 0.1 mm): no float-difference bits.
            return np.round(np.asarray(origins[b], dtype=np.float64) - np.asarray(origins[a], dtype=np.float64), 9)

        ankles = {link(f"{side}_knee", f"{side}_ankle_y").tobytes() for side in SIDES}
        if len(ankles) != 1:
            raise ValueError("BalancedGait needs a body whose shins are alike (joint_origins of the knees and ankles)")
        return cls(
            torso_com=np.asarray(torso_com, dtype=np.float64),
            abdomen=np.asarray(origins["abdomen_y"], dtype=np.float64),
            hip={side: link("abdomen_y", f"{name}_hip_x") for side, name in enumerate(SIDES)},
            knee={side: link(f"{name}_hip_x", f"{name}_knee") for side, name in enumerate(SIDES)},
            ankle=link("right_knee", "right_ankle_y"),
        )

    @property
    def leg_length(self) -> float:
        """Hip to ankle with the knee straight, m."""
        return float(np.linalg.norm(self.knee[RIGHT] + self.ankle))

    def thigh(self, torso_rotation: np.ndarray, q: Mapping[str, float], side: int) -> np.ndarray:
        """The thigh's rotation in the world (after the abdomen and the three hip joints)."""
        name = SIDES[side]
        mirror = 1.0 if side == RIGHT else -1.0  # the left hip_x and hip_z axes point the other way
        r = torso_rotation @ ry(q["abdomen_y"])
        return r @ rx(mirror * q[f"{name}_hip_x"]) @ rz(mirror * q[f"{name}_hip_z"]) @ ry(q[f"{name}_hip_y"])

    def ankle_from_com(self, torso_rotation: np.ndarray, q: Mapping[str, float], side: int) -> np.ndarray:
        """The ankle_y joint minus the torso's centre of mass, world frame (m), from the joint angles.

        :param torso_rotation: the torso's rotation, world (:func:`rotation`)
        :param q: joint angles by name, rad
        :param side: 0 right, 1 left
        """
        p = torso_rotation @ (self.abdomen - self.torso_com)
        p = p + torso_rotation @ ry(q["abdomen_y"]) @ self.hip[side]
        r = self.thigh(torso_rotation, q, side)
        p = p + r @ self.knee[side]
        r = r @ ry(-q[f"{SIDES[side]}_knee"])
        return p + r @ self.ankle

    def foot_frames(self, torso_rotation: np.ndarray, q: Mapping[str, float], side: int) -> tuple[np.ndarray, ...]:
        """The shin's and the foot's rotations, world frame (the chain continued through ankle_y, then ankle_x:
        both ankle axes point the same way on both legs)."""
        name = SIDES[side]
        shin = self.thigh(torso_rotation, q, side) @ ry(-q[f"{name}_knee"])
        return shin, shin @ ry(q[f"{name}_ankle_y"]) @ rx(q[f"{name}_ankle_x"])

    def sole_from_com(self, torso_rotation: np.ndarray, q: Mapping[str, float], side: int) -> np.ndarray:
        """The sole's four corners minus the torso's centre of mass, world frame (4, 3), m."""
        shin, foot = self.foot_frames(torso_rotation, q, side)
        ankle_x = shin @ ry(q[f"{SIDES[side]}_ankle_y"]) @ ANKLE_X_OFFSET
        return self.ankle_from_com(torso_rotation, q, side) + ankle_x + (SOLE_CORNERS - ANKLE_X_OFFSET) @ foot.T
