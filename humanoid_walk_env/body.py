"""The humanoid: which asset, its joints (names, limits, torque limits), reading its state, driving it."""

from __future__ import annotations

import functools
import math
import os
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass

import numpy as np
import pybullet
import pybullet_data
from pybullet_utils.bullet_client import BulletClient

_ASSETS = os.path.join(os.path.dirname(__file__), "assets")

#: Selectable bodies: model name -> (MJCF path, whether the file brings a floor of its own).
MODELS: dict[str, str] = {
    "humanoid17": os.path.join(_ASSETS, "humanoid17.xml"),
    "humanoid17_v1": os.path.join(_ASSETS, "humanoid17_v1.xml"),
    "humanoid21": os.path.join(pybullet_data.getDataPath(), "mjcf", "humanoid.xml"),
    "humanoid17_noankle": os.path.join(pybullet_data.getDataPath(), "mjcf", "humanoid_symmetric.xml"),
}

# PyBullet's MJCF import drops the motor gears, so torque limits (N*m) are set here, by the
# joint name's suffix. These let the prototype's gait walk (the prototype that preceded the project).
_TORQUE_LIMITS: tuple[tuple[str, float], ...] = (
    ("hip_y", 300.0),
    ("knee", 250.0),
    ("hip_x", 200.0),
    ("hip_z", 150.0),
    ("abdomen", 150.0),
    ("ankle_y", 120.0),
    ("ankle_x", 80.0),
    ("shoulder", 60.0),
    ("elbow", 40.0),
)

# The head is a sphere of the torso body, 0.19 m above the torso's origin in every asset. The
# head features measure it from the base position PyBullet reports, which is the torso's inertial
# frame: v0's bodies (frozen) take 0.19 from there, although their inertial frame sits 0.12 m
# below the origin (PyBullet put it on the uwaist capsule); humanoid17_v1 has an explicit
# <inertial> and takes the head's true height above it.
_HEAD_OFFSET = 0.19
#: The bodies of v0 and before, whose quirks are frozen with their numbers (``V0_QUIRKS``). Newer bodies have none.
V0_MODELS = frozenset({"humanoid17", "humanoid21", "humanoid17_noankle"})


@dataclass(frozen=True)
class BodyQuirks:
    """What a body's version froze with its numbers (walk_env's Version History); a newer body has none.

    :param head_from_inertial_frame: the head features take the head ``_HEAD_OFFSET`` above the torso's
        inertial frame (v0: PyBullet put that frame 0.12 m below the torso's origin), not above the origin
    :param unaided_motor_cap_per_control_step: without the aid the position motors' effective force cap is
        ``frame_skip`` times the torque limit, as v0's one-call stepping (``numSubSteps``) gave it
    :param aided_torque_sent_twice: with the aid in torque control, the command is also sent at the control
        step, so a control step's first physics step gets it twice (Bullet adds the two up)
    """

    head_from_inertial_frame: bool = False
    unaided_motor_cap_per_control_step: bool = False
    aided_torque_sent_twice: bool = False


V0_QUIRKS = BodyQuirks(True, True, True)
NO_QUIRKS = BodyQuirks()
# Position-motor gains that gave smooth, bounded tracking in the prototype.
POSITION_GAIN = 0.3
VELOCITY_GAIN = 1.0


def torque_limit(joint_name: str) -> float:
    for suffix, limit in _TORQUE_LIMITS:
        if suffix in joint_name:
            return limit
    raise ValueError(f"no torque limit is known for joint {joint_name!r}")


@dataclass(slots=True)
class BodyState:
    """One reading of the humanoid, in world coordinates (SI units)."""

    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]  # quaternion x, y, z, w
    linear_velocity: tuple[float, float, float]
    angular_velocity: tuple[float, float, float]
    joint_positions: np.ndarray
    joint_velocities: np.ndarray
    joint_torques: np.ndarray
    left_contact: bool
    right_contact: bool
    head_forward: float  # head minus centroid of the feet, along +x
    head_lateral: float  # ... along +y


class Humanoid:
    """A humanoid loaded into a client: joint table, reset, motor commands and state reads.

    :param client: the physics client that owns the body.
    :param model: one of ``MODELS``.
    :param ground_id: the ground's body id, for foot contacts.
    :param foot_friction: lateral friction of the feet; the contact's friction is about the
        product of the ground's and the foot's coefficients.
    """

    def __init__(self, client: BulletClient, model: str, ground_id: int, foot_friction: float = 1.0) -> None:
        self.client = client
        self.model = model
        self.ground_id = ground_id
        bodies = client.loadMJCF(MODELS[model])
        # humanoid.xml brings its own floor: keep only the body that has joints.
        self.body_id = next(b for b in bodies if client.getNumJoints(b) > 0)
        for b in bodies:
            if b != self.body_id:
                client.removeBody(b)

        names, ids, lower, upper = [], [], [], []
        self.link_index: dict[str, int] = {}
        for j in range(client.getNumJoints(self.body_id)):
            info = client.getJointInfo(self.body_id, j)
            self.link_index[info[12].decode()] = j
            if info[2] == pybullet.JOINT_REVOLUTE:
                names.append(info[1].decode())
                ids.append(j)
                lower.append(info[8])
                upper.append(info[9])
        self.joint_names: tuple[str, ...] = tuple(names)
        self.joint_ids: list[int] = ids
        self.joint_lower = np.asarray(lower, dtype=np.float64)
        self.joint_upper = np.asarray(upper, dtype=np.float64)
        self.torque_limits = np.asarray([torque_limit(n) for n in names], dtype=np.float64)
        self.left_foot = self.link_index["left_foot"]
        self.right_foot = self.link_index["right_foot"]
        links = range(-1, client.getNumJoints(self.body_id))
        _apply_explicit_inertia(client, self.body_id, MODELS[model], self.link_index)
        self.total_mass = float(sum(client.getDynamicsInfo(self.body_id, j)[0] for j in links))
        #: Each hinge's position (m) in the torso's frame with every joint at 0, from the asset
        #: (:func:`joint_origins`); the torso's inertial frame (the base position PyBullet reports) in the same frame.
        self.joint_origins: dict[str, np.ndarray] = joint_origins(MODELS[model])
        # (The asset's own figure where it gives one: PyBullet keeps it in single precision.)
        self.base_inertial_position = _root_inertial(MODELS[model])
        if self.base_inertial_position is None:
            self.base_inertial_position = np.asarray(client.getDynamicsInfo(self.body_id, -1)[3], dtype=np.float64)
        #: What this body's version froze with its numbers.
        self.quirks = V0_QUIRKS if model in V0_MODELS else NO_QUIRKS
        self.head_offset = _HEAD_OFFSET
        if not self.quirks.head_from_inertial_frame:
            self.head_offset = _HEAD_OFFSET - client.getDynamicsInfo(self.body_id, -1)[3][2]
        for foot in (self.left_foot, self.right_foot):
            client.changeDynamics(self.body_id, foot, lateralFriction=float(foot_friction))

        # The assets stand with the feet 0.15-0.23 m in the air; start with the lowest point on the ground.
        lowest = min(client.getAABB(self.body_id, j)[0][2] for j in links)
        base_z = client.getBasePositionAndOrientation(self.body_id)[0][2]
        self.start_position = (0.0, 0.0, base_z - lowest + 0.002)
        client.resetBasePositionAndOrientation(self.body_id, self.start_position, (0.0, 0.0, 0.0, 1.0))

        # Bullet's default velocity motors would brake every joint: switch them off once.
        n = len(ids)
        client.setJointMotorControlArray(
            self.body_id, ids, pybullet.VELOCITY_CONTROL, targetVelocities=[0.0] * n, forces=[0.0] * n
        )
        self._forces = self.torque_limits.tolist()
        self._pgains = [POSITION_GAIN] * n
        self._vgains = [VELOCITY_GAIN] * n

        # The hot path calls pybullet's functions bound once: BulletClient builds a new partial on
        # every attribute access, which costs more than some of the calls themselves.
        cid, b = client._client, self.body_id
        self._get_base = functools.partial(pybullet.getBasePositionAndOrientation, b, physicsClientId=cid)
        self._get_velocity = functools.partial(pybullet.getBaseVelocity, b, physicsClientId=cid)
        self._get_joints = functools.partial(pybullet.getJointStates, b, ids, physicsClientId=cid)
        self._get_feet = functools.partial(
            pybullet.getLinkStates, b, [self.left_foot, self.right_foot], physicsClientId=cid
        )
        self._get_contacts = functools.partial(
            pybullet.getContactPoints, bodyA=b, bodyB=ground_id, physicsClientId=cid
        )
        self._motor_array = functools.partial(pybullet.setJointMotorControlArray, b, ids, physicsClientId=cid)
        self._torque_array = functools.partial(
            pybullet.setJointMotorControlArray, b, ids, pybullet.TORQUE_CONTROL, physicsClientId=cid
        )
        self._reset_base = functools.partial(pybullet.resetBasePositionAndOrientation, b, physicsClientId=cid)
        self._reset_velocity = functools.partial(pybullet.resetBaseVelocity, b, physicsClientId=cid)
        self._reset_joint = functools.partial(pybullet.resetJointState, b, physicsClientId=cid)
        self._collide = functools.partial(pybullet.performCollisionDetection, physicsClientId=cid)

    @property
    def n_joints(self) -> int:
        return len(self.joint_ids)

    def centre_of_mass(self) -> np.ndarray:
        """The whole body's centre of mass now (world frame, m), from each link's mass and inertial frame."""
        c = self.client
        mass = c.getDynamicsInfo(self.body_id, -1)[0]
        total = mass * np.asarray(c.getBasePositionAndOrientation(self.body_id)[0])  # the base's inertial frame
        for j in range(c.getNumJoints(self.body_id)):
            m = c.getDynamicsInfo(self.body_id, j)[0]
            total += m * np.asarray(c.getLinkState(self.body_id, j)[0])  # [0]: the link's centre of mass
            mass += m
        return total / mass

    def reset(self, joint_positions: np.ndarray, joint_velocities: np.ndarray) -> None:
        """Put the body back at its start pose with the given joint state.

        Bullet keeps a contact manifold per touching pair (its points and their warm-start
        impulses) across ``restoreState``; where the last episode ended near the ground, stale
        points seeded the solver and torque-mode episodes diverged by ~1e-5 after another episode
        ran. Lifting the body clear and running collision detection drops those manifolds, so an
        episode depends on its seed and actions only.
        """
        reset_base, reset_joint = self._reset_base, self._reset_joint
        reset_base((0.0, 0.0, 100.0), (0.0, 0.0, 0.0, 1.0))
        self._collide()
        reset_base(self.start_position, (0.0, 0.0, 0.0, 1.0))
        self._reset_velocity((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        for j, q, v in zip(self.joint_ids, joint_positions.tolist(), joint_velocities.tolist()):
            reset_joint(j, q, v)

    def set_position_targets(self, targets: np.ndarray) -> None:
        """Drive every joint toward ``targets`` (radians) with position motors of bounded force."""
        self._motor_array(
            pybullet.POSITION_CONTROL,
            targetPositions=targets.tolist(),
            forces=self._forces,
            positionGains=self._pgains,
            velocityGains=self._vgains,
        )

    def set_motor_force_scale(self, scale: float) -> None:
        """Set the position motors' force at ``scale`` times the torque limits: Bullet caps a motor's impulse
        per physics step at that force times the ``stepSimulation`` call's whole time step, so the scale
        sets the effective cap for a stepping path (``actuators.position.motor_force_scale``)."""
        self._forces = (self.torque_limits * float(scale)).tolist()

    def set_torques(self, torques: list[float]) -> None:
        """Apply joint torques (N*m, a list in joint order) for the next ``stepSimulation`` call only."""
        self._torque_array(forces=torques)

    def feet_pressing(self) -> tuple[bool, bool]:
        """Whether the (left, right) foot presses on the ground after the last physics step."""
        left = right = False
        for point in self._get_contacts():
            # Bullet also reports near-contacts with zero force: a foot touches only when pushed.
            if point[9] > 0.0:
                if point[3] == self.left_foot:
                    left = True
                elif point[3] == self.right_foot:
                    right = True
        return left, right

    def read(self, feet_pressing: tuple[bool, bool] | None = None, joint_states: tuple | None = None) -> BodyState:
        """Read the whole state with as few client calls as the API allows (this is the hot path).

        :param feet_pressing: the feet's contacts after the last physics step when the caller has
            already read them (the foot-contact counter has); None: read them here
        :param joint_states: ``getJointStates`` of the actuated joints after the last physics step when the
            caller has already read them (the physics-rate power hook has); None: read them here
        """
        pos, orn = self._get_base()
        lin, ang = self._get_velocity()
        states = self._get_joints() if joint_states is None else joint_states
        q, dq, _, tau = zip(*states)  # (angle, velocity, reaction forces, motor torque)
        q, dq, tau = np.array(q), np.array(dq), np.array(tau)
        left, right = self.feet_pressing() if feet_pressing is None else feet_pressing

        feet = self._get_feet()
        fx = 0.5 * (feet[0][0][0] + feet[1][0][0])
        fy = 0.5 * (feet[0][0][1] + feet[1][0][1])
        x, y, z, w = orn
        # The head sits _HEAD_OFFSET along the torso's up axis (third column of its rotation).
        head_x = pos[0] + self.head_offset * 2.0 * (x * z + w * y)
        head_y = pos[1] + self.head_offset * 2.0 * (y * z - w * x)
        return BodyState(pos, orn, lin, ang, q, dq, tau, left, right, head_x - fx, head_y - fy)


def _apply_explicit_inertia(client: BulletClient, body_id: int, path: str, link_index: dict[str, int]) -> None:
    """Set the ``diaginertia`` of the MJCF's ``<inertial>`` elements, which PyBullet's importer ignores
    (it keeps their mass, pos and quat but computes the inertia from the geoms about the wrong
    point). Bodies without an ``<inertial>`` (all of v0's) are left as PyBullet loads them."""
    root = ElementTree.parse(path).getroot()
    for body in root.iter("body"):
        inertial = body.find("inertial")
        if inertial is None or "diaginertia" not in inertial.attrib:
            continue
        name = body.get("name")
        link = -1 if name == root.find("worldbody/body").get("name") else link_index[name]
        diagonal = [float(v) for v in inertial.get("diaginertia").split()]
        client.changeDynamics(body_id, link, localInertiaDiagonal=diagonal)


def joint_origins(path: str) -> dict[str, np.ndarray]:
    """Every hinge's position (m) in the root body's frame with every joint at 0: the sums of the MJCF's body
    and joint ``pos`` down the tree, rounded to 1 nm (the assets give lengths to 0.1 mm; the rounding drops
    the float sums' last bits, so ``-0.165 - 0.04 - 0.065`` is the -0.27 it means).

    The bodies' ``quat`` rotations are left out: in humanoid17_v1 the waist and the pelvis each turn by
    0.004 rad about y, which moves the ankle about 7 mm, and controllers were tuned with the straight chain.

    :param path: the MJCF file
    """
    out: dict[str, np.ndarray] = {}

    def walk(body: ElementTree.Element, origin: np.ndarray) -> None:
        for joint in body.findall("joint"):
            if joint.get("type", "hinge") == "hinge":
                out[joint.get("name")] = np.round(origin + _vector(joint.get("pos", "0 0 0")), 9)
        for child in body.findall("body"):
            walk(child, origin + _vector(child.get("pos", "0 0 0")))

    walk(_root_body(path), np.zeros(3))
    return out


def _root_body(path: str) -> ElementTree.Element:
    root = ElementTree.parse(path).getroot()
    return next(b for b in root.iter("body") if b.find("joint") is None and b.find("body") is not None)


def _root_inertial(path: str) -> np.ndarray | None:
    """The root body's ``<inertial pos>`` (m, its own frame), or None where the asset gives none."""
    inertial = _root_body(path).find("inertial")
    return None if inertial is None else _vector(inertial.get("pos", "0 0 0"))


def _vector(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.split()], dtype=np.float64)


def euler_from_quaternion(q: tuple[float, float, float, float]) -> tuple[float, float, float]:
    """Roll, pitch, yaw (radians) of a quaternion (x, y, z, w), as pybullet.getEulerFromQuaternion."""
    x, y, z, w = q
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw
