"""BalancedGait's ground-sensing law: it senses a slippery ground from its own observation and chooses its
settings itself, where it was told them before (``BalancedGaitGains.for_friction(env.ground_friction)``).

The cue is the **stance foot's velocity over the ground**, from what a robot measures: the torso's velocity
and rates plus the leg's joint velocities through the body's forward kinematics (the Jacobian of
``_ankle_from_com``, evaluated along the joint velocities), sampled only while the foot is *flat* (its sole
within ``max_tilt`` of level, from the same chain) and *loaded* (it touches, the other foot does not, and it
has stood ``min_stance_seconds``). A foot that grips does not move then; one that slides does. Two tests:

- **the first step** (the gait's first stance, the swing foot just lifted, ``probe_window`` seconds into it):
  the quietest moment of the walk, when the weight shift has put the whole body over one foot. On friction
  1.0-0.2 the foot's speed is below 1 mm/s there; on 0.1 the foot slides outward (and a little back) at
  0.05-0.25 m/s (probed on reset seeds 0-9), so ``probe_speed`` can be low; ``probe_samples`` in a row, and
  only outward or backward, so that a twitch of the leg is not a slip;
- **every later stance**: the forward speed of the sole's bearing corner (a heel rolls onto the sole, it does
  not slide) above ``slip_speed`` for ``slip_samples`` samples in a row within one stance, the landing's
  impact left out (``min_stance_seconds``): a foot set down ahead on ice keeps going. On friction 1.0 no more
  than one sample in a row passes 0.2 m/s (reset seeds 0-9 but seed 8, whose foot slides 6 cm 1.3 s before
  the default gait falls there); on the ice it fires 0.1-0.8 s after the ice begins.

When it senses slip in the first step it takes ``slip_gains`` (``SLIPPERY_GAINS``; the target speed scaled by
their default speed over the grip settings', 1.0 -> 0.5 m/s) and, with ``restart=True``, starts the gait again
from standing (both feet down, the weight shift, the first step), as a person stops on ice before walking on. In
mid-walk it takes ``ice_gains`` (``ICE_GAINS``) and brings the target speed down at ``slow_down``. After
``grip_seconds`` in which no loaded flat sample passed ``grip_speed`` it takes the grip settings back
(hysteresis: the thresholds to return are lower than those to leave).

It reads nothing a robot lacks: no friction, no contact forces, no positions in the world. The law's memory
is :data:`SENSE_ROWS` rows of BalancedGait's per-env state (SB3 ``state``), so batches and replays work.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from baselines._settings import settings_of

#: Rows the law adds to BalancedGait's state per env: the mode (0 grip settings, 1 slip settings after a slip in
#: the first step, 2 ice settings after one in mid-walk), the slip samples in a row, the seconds of grip so far in
#: slip mode, how often it has switched to slip, and the seconds since it last did.
SENSE_ROWS = 5
MODE, SLIP_RUN, GRIP_TIME, FIRES, SINCE = range(SENSE_ROWS)


@dataclass(frozen=True)
class GroundSensing:
    """The law's settings (m/s, s, rad).

    :param probe_speed: the first step's test: the stance foot's speed outward or backward above which it slips
    :param probe_samples: ... for this many samples in a row
    :param probe_window: ... measured from ``min_stance_seconds`` until this many seconds into the first stance
    :param slip_speed: later stances: the stance foot's backward speed (against the heading) that is a slip
        (None: no test in later stances)
    :param slip_speed_lateral: ... and its sideways speed (either way) that is one (None: not tested)
    :param slip_samples: samples in a row past ``slip_speed`` or ``slip_speed_lateral`` that switch to slip
    :param min_stance_seconds: a stance is sampled from this time after touch-down (the landing's impact)
    :param max_tilt: the sole's tilt from level (rad) up to which the foot counts as flat
    :param grip_speed: in slip mode, a loaded flat sample above this horizontal speed restarts the grip clock
    :param grip_seconds: seconds of grip (no such sample) after which the grip settings come back
    :param restart: on a slip in the first step, start the gait again from standing with the slip settings
        (False: switch the settings in mid-stride)
    :param restart_walking: the same on a slip in a later stance
    :param max_lateral_speed: the mid-walk test waits while the torso moves sideways faster than this (m/s): a
        foot that slides under a sideways push slides because of the push, not the ground
    :param slow_down: after a slip in a later stance, the target speed comes down from the commanded one to the
        slip settings' at this rate, m/s per s (None: at once)
    """

    probe_speed: float = 0.05
    probe_samples: int = 2
    probe_window: float = 0.1
    slip_speed: float | None = 0.2
    slip_speed_lateral: float | None = None
    slip_samples: int = 3
    min_stance_seconds: float = 0.03
    max_tilt: float = 0.15
    grip_speed: float = 0.15
    grip_seconds: float = 3.0
    restart: bool = True
    restart_walking: bool = False
    slow_down: float | None = 0.3
    max_lateral_speed: float = 0.5

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("restart", "restart_walking"):
                if not isinstance(value, bool):
                    raise ValueError(f"GroundSensing.{f.name} must be True or False, got {value!r}")
                continue
            if f.name in ("slip_speed", "slip_speed_lateral", "slow_down") and value is None:
                continue
            if f.name in ("slip_samples", "probe_samples"):
                if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                    raise ValueError(f"GroundSensing.{f.name} must be an integer >= 1, got {value!r}")
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"GroundSensing.{f.name} must be a finite number, got {value!r}")
            if value <= 0 and f.name != "min_stance_seconds":
                raise ValueError(f"GroundSensing.{f.name} must be > 0, got {value!r}")
            if value < 0:
                raise ValueError(f"GroundSensing.{f.name} must be >= 0, got {value!r}")

    @classmethod
    def of(cls, value: GroundSensing | Mapping[str, Any] | bool | None) -> GroundSensing | None:
        """The law from BalancedGait's ``sensing`` argument: an instance, a mapping of its settings, True (the
        defaults) or False / None (no law).

        :raises ValueError: anything else, or an unknown setting, naming ``sensing``
        """
        return settings_of(value, cls, "sensing")


@dataclass(frozen=True)
class FootReading:
    """What the law reads from one observation (world frame, heading frame for the speeds).

    :param forward: the stance ankle's velocity along the heading, m/s
    :param lateral: ... to the heading's left, m/s
    :param sole_forward: the velocity of the stance sole's lowest corner along the heading, m/s
    :param sole_lateral: ... to the heading's left, m/s
    :param tilt: the stance sole's tilt from level, rad
    :param loaded: the stance foot touches and the other does not
    """

    forward: float
    lateral: float
    sole_forward: float
    sole_lateral: float
    tilt: float
    loaded: bool


def read_stance_foot(
    ankle_from_com: Callable[[np.ndarray, Mapping[str, float], int], np.ndarray],
    rotation: np.ndarray,
    joint_names: tuple[str, ...],
    q: np.ndarray,
    qd: np.ndarray,
    velocity: np.ndarray,
    rates: np.ndarray,
    contact: tuple[bool, bool],
    stance: int,
    heading: float,
) -> FootReading:
    """The velocities of the stance ankle and of the stance sole's lowest corner (where it bears on the ground)
    from the observation: the torso centre of mass's velocity, plus the torso's rotation carrying the leg (rates
    x the point's offset), plus the leg's own motion (the chain's Jacobian times the joint velocities, by a
    central difference of the chain along them: exact for the kinematics to O(eps^2), with no differencing over
    time). A heel that rolls onto the sole does not move, though the ankle does; one that slides moves.

    :param ankle_from_com: the chain: (torso rotation, joint angles by name, side) -> ankle minus COM, m
    :param rotation: the torso's rotation, world
    :param joint_names: the names of ``q`` and ``qd``
    :param q: joint angles, rad
    :param qd: joint velocities, rad/s
    :param velocity: the torso centre of mass's velocity, world, m/s (3,)
    :param rates: the torso's angular velocity, world, rad/s (3,)
    :param contact: (right, left) foot contact
    :param stance: the stance side (0 right, 1 left)
    :param heading: the heading, rad
    """
    eps = 1e-4
    identity = np.eye(3)
    ahead = dict(zip(joint_names, q + 0.5 * eps * qd))
    behind = dict(zip(joint_names, q - 0.5 * eps * qd))
    now = dict(zip(joint_names, q))
    ankle = ankle_from_com(identity, now, stance)  # torso frame
    corners = sole_from_com(ankle_from_com, identity, now, stance)
    low = int(np.argmin((corners @ rotation.T)[:, 2]))  # the corner nearest the ground
    ankle_motion = (ankle_from_com(identity, ahead, stance) - ankle_from_com(identity, behind, stance)) / eps
    sole_motion = (
        sole_from_com(ankle_from_com, identity, ahead, stance)[low]
        - sole_from_com(ankle_from_com, identity, behind, stance)[low]
    ) / eps
    v = velocity + np.cross(rates, rotation @ ankle) + rotation @ ankle_motion
    vs = velocity + np.cross(rates, rotation @ corners[low]) + rotation @ sole_motion
    ch, sh = math.cos(heading), math.sin(heading)
    tilt = math.acos(min(1.0, max(-1.0, float(foot_frames(rotation, now, stance)[1][2, 2]))))
    return FootReading(
        forward=float(ch * v[0] + sh * v[1]),
        lateral=float(-sh * v[0] + ch * v[1]),
        sole_forward=float(ch * vs[0] + sh * vs[1]),
        sole_lateral=float(-sh * vs[0] + ch * vs[1]),
        tilt=tilt,
        loaded=bool(contact[stance] and not contact[1 - stance]),
    )


def sense(
    law: GroundSensing,
    rows: np.ndarray,
    reading: FootReading,
    walking_time: float,
    first_stance: bool,
    stance_time: float,
    dt: float,
    stance: int = 1,
    lateral_speed: float = 0.0,
) -> bool:
    """One control step of the law: update ``rows`` (its :data:`SENSE_ROWS` of the state) in place.

    :param law: the settings
    :param rows: the law's state rows of one env (changed in place)
    :param reading: this step's reading of the stance foot
    :param walking_time: seconds since the gait began walking (< 0 while it stands and shifts its weight)
    :param first_stance: the gait is in its first stance
    :param stance_time: seconds into the current stance
    :param dt: the control step, s
    :param stance: the stance side (0 right, 1 left): which way is outward
    :param lateral_speed: the torso's sideways speed in the heading frame, m/s
    :return: whether it switched to slip at this step (the gait restarts when ``law.restart``)
    """
    if walking_time < 0.0:
        return False
    settled = reading.loaded and stance_time >= law.min_stance_seconds
    sampled = settled and reading.tilt <= law.max_tilt
    speed = math.hypot(reading.forward, reading.lateral)
    if rows[MODE] == 0.0:
        probing = first_stance and stance_time <= law.probe_window
        if probing:
            if not sampled:
                return False
            # The weight shift drives the foot outward (and back): a slide that way, not a twitch of the leg.
            outward = reading.lateral if stance == 1 else -reading.lateral
            slipping = max(outward, -reading.forward) > law.probe_speed
        else:
            if not reading.loaded:
                rows[SLIP_RUN] = 0.0  # a slide counts within one stance
                return False
            if not settled or abs(lateral_speed) > law.max_lateral_speed:
                return False
            # The sole's bearing corner (a heel rolls, it does not slide), forward: a foot set down ahead on ice
            # keeps going; on friction 1.0 no more than one sample in a row passes 0.3 m/s (seeds 0-9).
            forward = law.slip_speed is not None and reading.sole_forward > law.slip_speed
            sideways = law.slip_speed_lateral is not None and abs(reading.sole_lateral) > law.slip_speed_lateral
            slipping = forward or sideways
        rows[SLIP_RUN] = rows[SLIP_RUN] + 1.0 if slipping else 0.0
        if slipping and rows[SLIP_RUN] >= (law.probe_samples if probing else law.slip_samples):
            rows[MODE], rows[SLIP_RUN], rows[GRIP_TIME] = (1.0 if probing else 2.0), 0.0, 0.0
            rows[FIRES] += 1.0
            rows[SINCE] = 0.0 if not probing else 1e6  # a first-step slip restarts from standing: no slowing down
            return True
        return False
    rows[SINCE] += dt
    # In slip mode: the grip clock runs while no settled sample's bearing corner slides forward past grip_speed
    # (the mid-walk test's measure, below its threshold when grip_speed <= slip_speed) and, in the first-step mode,
    # no flat sample's ankle moves past it.
    sliding = settled and reading.sole_forward > law.grip_speed
    if rows[MODE] == 1.0:
        sliding = sliding or (sampled and speed > law.grip_speed)
    rows[GRIP_TIME] = 0.0 if sliding else rows[GRIP_TIME] + dt
    if rows[GRIP_TIME] >= law.grip_seconds:
        rows[MODE], rows[GRIP_TIME], rows[SLIP_RUN] = 0.0, 0.0, 0.0
    return False


#: humanoid17_v1's foot (humanoid_walk_env/assets/humanoid17_v1.xml): the sole's four corners from the ankle_y
#: joint, in the foot's frame (the box at x 0.0417 +- 0.125, y +- 0.045; its bottom 0.145 m below the joint as
#: PyBullet loads the asset: the corners come within 1.2 cm of PyBullet's over a walk), and the ankle_x joint's
#: offset from the ankle_y joint (m).
SOLE_CORNERS = np.array([[x, y, -0.145] for x in (-0.0833, 0.1667) for y in (-0.045, 0.045)])
ANKLE_X_OFFSET = np.array([0.0, 0.0, -0.04])


def foot_frames(torso_rotation: np.ndarray, q: Mapping[str, float], side: int) -> tuple[np.ndarray, np.ndarray]:
    """The shin's and the foot's rotations, world frame, from the torso's and the leg's joint angles (the chain of
    ``_ankle_from_com`` continued through ankle_y, then ankle_x: both ankle axes point the same way on both legs).

    :param torso_rotation: the torso's rotation, world
    :param q: joint angles by name, rad
    :param side: 0 right, 1 left
    """
    from baselines.balanced_gait import _SIDES, _rx, _ry, _rz  # here: balanced_gait imports this module

    name = _SIDES[side]
    mirror = 1.0 if side == 0 else -1.0  # the left hip_x and hip_z axes point the other way
    r = torso_rotation @ _ry(q["abdomen_y"])
    r = r @ _rx(mirror * q[f"{name}_hip_x"]) @ _rz(mirror * q[f"{name}_hip_z"]) @ _ry(q[f"{name}_hip_y"])
    shin = r @ _ry(-q[f"{name}_knee"])
    return shin, shin @ _ry(q[f"{name}_ankle_y"]) @ _rx(q[f"{name}_ankle_x"])


def sole_from_com(
    ankle_from_com: Callable[[np.ndarray, Mapping[str, float], int], np.ndarray],
    torso_rotation: np.ndarray,
    q: Mapping[str, float],
    side: int,
) -> np.ndarray:
    """The sole's four corners minus the torso's centre of mass, world frame (4, 3), m."""
    from baselines.balanced_gait import _ry

    shin, foot = foot_frames(torso_rotation, q, side)
    after_y = shin @ _ry(q[f"{_side_name(side)}_ankle_y"])
    ankle_x = after_y @ ANKLE_X_OFFSET
    return ankle_from_com(torso_rotation, q, side) + ankle_x + (SOLE_CORNERS - ANKLE_X_OFFSET) @ foot.T


def _side_name(side: int) -> str:
    return "right" if side == 0 else "left"


def gains_of(gait: Any, mode: float) -> Any:
    """The settings of a mode: the grip settings (0), the slip settings (1), the ice settings (2)."""
    return gait.gains if mode == 0.0 else (gait.slip_gains if mode == 1.0 else gait.ice_gains)


def act_sensing(gait: Any, o: np.ndarray, s: np.ndarray, core: int) -> tuple[np.ndarray, np.ndarray]:
    """One control step of a BalancedGait with the law: sense, then act with the settings of the mode.

    :param gait: the ``BalancedGait`` (its ``sensing`` set)
    :param o: one observation
    :param s: that env's state (the gait's ``core`` rows, then :data:`SENSE_ROWS`)
    :param core: how many rows are the gait's own
    :return: the action and the next state
    """
    from baselines.balanced_gait import _ankle_from_com, _rotation

    law: GroundSensing = gait.sensing
    rows = s[core:].copy()
    gait_state = s[:core].copy()
    ix = gait._o
    grip = gait.gains
    g = gains_of(gait, rows[MODE])
    t, stance, stance_time = float(gait_state[0]), int(gait_state[1]), float(gait_state[2])
    walking_time = t - (g.stand_seconds + g.shift_seconds)
    if walking_time >= 0.0:
        q = gait._mid + o[gait._q0 : gait._q0 + gait._n] * gait._half
        qd = o[gait._qd0 : gait._qd0 + gait._n] * gait._qd_scale
        rotation = _rotation(o[ix["torso_roll"]], o[ix["torso_pitch"]], o[ix["torso_yaw"]])
        velocity = np.array([o[ix["torso_vx"]], o[ix["torso_vy"]], 0.0], dtype=np.float64)  # horizontal is read
        rates = np.array([o[ix["torso_wx"]], o[ix["torso_wy"]], o[ix["torso_wz"]]], dtype=np.float64)
        contact = (bool(o[ix["right_foot_contact"]] > 0.5), bool(o[ix["left_foot_contact"]] > 0.5))
        reading = read_stance_foot(
            lambda r, qn, side: _ankle_from_com(gait._chain, r, qn, side), rotation,
            gait.joint_names, q, qd, velocity, rates, contact, stance, gait.heading,
        )  # fmt: skip
        # The first stance (the left, as the gait begins): no swap since walking began.
        first = stance == 1 and abs(stance_time - walking_time) < 2.0 * gait.dt
        ch, sh = math.cos(gait.heading), math.sin(gait.heading)
        lateral_speed = -sh * velocity[0] + ch * velocity[1]
        if sense(law, rows, reading, walking_time, first, stance_time, gait.dt, stance, lateral_speed) and (
            law.restart if first else law.restart_walking
        ):
            gait_state[:] = 0.0  # stand again, both feet down, then the weight shift and the first step
    speed = gait.target_speed
    if rows[MODE]:
        # The slip settings, the commanded speed scaled by their default speed over the grip settings' (1.0 ->
        # 0.5 m/s): a learner's commands keep their order on either ground. After a slip in mid-walk the speed
        # comes down at ``slow_down``: braking hard on ice is what throws the body.
        slip = gains_of(gait, rows[MODE])
        slow = speed * slip.default_speed / grip.default_speed
        if law.slow_down is not None:
            slow = max(slow, speed - law.slow_down * rows[SINCE])
        gait.gains, gait.target_speed = slip, slow
    try:
        action, gait_next = gait._act(o, gait_state)
    finally:
        gait.gains, gait.target_speed = grip, speed
    return action, np.concatenate([gait_next, rows])
