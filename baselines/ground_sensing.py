"""BalancedGait's ground-sensing law: it senses a slippery ground from its own observation and chooses its
settings itself, where it was told them before (``BalancedGaitGains.for_friction(env.ground_friction)``).

The cue is the **stance foot's velocity over the ground**, from what a robot measures: the torso's velocity
and rates plus the leg's joint velocities through the body's forward kinematics (the Jacobian of the leg
chain, ``baselines.kinematics``, evaluated along the joint velocities), sampled only while the foot is *flat* (its
sole within ``max_tilt`` of level, from the same chain) and *loaded* (it touches, the other foot does not, and it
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
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from baselines._settings import check_fields, settings_of
from baselines.body_reading import BodyReading
from baselines.kinematics import LegChain, heading_frame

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
    :param slip_speed: later stances: the forward speed (along the heading) of the stance sole's bearing corner
        that is a slip: a foot set down ahead on ice keeps going (None: no test in later stances)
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
        ranges = {f: (0.0, None, True) for f in self.__dataclass_fields__ if f != "min_stance_seconds"}
        ranges["min_stance_seconds"] = (0.0, None)
        check_fields(self, ranges, flags=("restart", "restart_walking"),
                     optional=("slip_speed", "slip_speed_lateral", "slow_down"),
                     integers=("slip_samples", "probe_samples"))  # fmt: skip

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


def read_stance_foot(chain: LegChain, body: BodyReading, stance: int, heading: float) -> FootReading:
    """The velocities of the stance ankle and of the stance sole's lowest corner (where it bears on the ground)
    from the observation: the torso centre of mass's velocity, plus the torso's rotation carrying the leg (rates
    x the point's offset), plus the leg's own motion (the chain's Jacobian times the joint velocities, by a
    central difference of the chain along them: exact for the kinematics to O(eps^2), with no differencing over
    time). A heel that rolls onto the sole does not move, though the ankle does; one that slides moves.

    :param chain: the body's leg chain
    :param body: this observation's reading (joint angles and speeds, the torso's rotation, velocity and rates)
    :param stance: the stance side (0 right, 1 left)
    :param heading: the heading, rad
    """
    eps, identity, now, rotation = 1e-4, np.eye(3), body.joints, body.rotation
    ahead = dict(zip(now, body.q + 0.5 * eps * body.qd))
    behind = dict(zip(now, body.q - 0.5 * eps * body.qd))
    ankle = chain.ankle_from_com(identity, now, stance)  # torso frame
    corners = chain.sole_from_com(identity, now, stance)
    low = int(np.argmin((corners @ rotation.T)[:, 2]))  # the corner nearest the ground
    ankle_motion = (
        chain.ankle_from_com(identity, ahead, stance) - chain.ankle_from_com(identity, behind, stance)
    ) / eps
    sole_motion = (
        chain.sole_from_com(identity, ahead, stance)[low] - chain.sole_from_com(identity, behind, stance)[low]
    ) / eps
    v = body.velocity + np.cross(body.rates, rotation @ ankle) + rotation @ ankle_motion
    vs = body.velocity + np.cross(body.rates, rotation @ corners[low]) + rotation @ sole_motion
    forward, lateral = heading_frame(heading, v[0], v[1])
    sole_forward, sole_lateral = heading_frame(heading, vs[0], vs[1])
    tilt = math.acos(min(1.0, max(-1.0, float(chain.foot_frames(rotation, now, stance)[1][2, 2]))))
    return FootReading(
        forward=float(forward),
        lateral=float(lateral),
        sole_forward=float(sole_forward),
        sole_lateral=float(sole_lateral),
        tilt=tilt,
        loaded=bool(body.contact[stance] and not body.contact[1 - stance]),
    )


def sense(law: GroundSensing, rows: np.ndarray, reading: FootReading, walking_time: float, first_stance: bool,
          stance_time: float, dt: float, stance: int = 1, lateral_speed: float = 0.0) -> bool:  # fmt: skip
    """One control step of the law: update ``rows`` (its :data:`SENSE_ROWS` of the state) in place; return whether
    it switched to slip at this step (the gait then restarts where ``law.restart``).

    :param law: the settings
    :param rows: the law's state rows of one env (changed in place)
    :param reading: this step's reading of the stance foot
    :param walking_time: seconds since the gait began walking (< 0 while it stands and shifts its weight)
    :param first_stance: the gait is in its first stance
    :param stance_time: seconds into the current stance; ``dt``: the control step, s
    :param stance: the stance side (0 right, 1 left): which way is outward
    :param lateral_speed: the torso's sideways speed in the heading frame, m/s
    """
    if walking_time < 0.0:
        return False
    settled = reading.loaded and stance_time >= law.min_stance_seconds
    sampled = settled and reading.tilt <= law.max_tilt
    if rows[MODE] != 0.0:
        _watch_grip(law, rows, reading, settled, sampled, dt)
        return False
    probing = first_stance and stance_time <= law.probe_window
    if probing:
        if not sampled:
            return False
        # The weight shift drives the foot outward (and back): a slide that way, not a twitch of the leg.
        slipping = max(reading.lateral if stance == 1 else -reading.lateral, -reading.forward) > law.probe_speed
    else:
        if not reading.loaded:
            rows[SLIP_RUN] = 0.0  # a slide counts within one stance
        if not settled or abs(lateral_speed) > law.max_lateral_speed:  # (settled needs loaded)
            return False
        slipping = _slides(law, reading)
    rows[SLIP_RUN] = rows[SLIP_RUN] + 1.0 if slipping else 0.0
    fired = bool(slipping and rows[SLIP_RUN] >= (law.probe_samples if probing else law.slip_samples))
    if fired:
        rows[MODE], rows[SLIP_RUN], rows[GRIP_TIME] = (1.0 if probing else 2.0), 0.0, 0.0
        rows[FIRES] += 1.0
        rows[SINCE] = 0.0 if not probing else 1e6  # a first-step slip restarts from standing: no slowing down
    return fired


def _slides(law: GroundSensing, reading: FootReading) -> bool:
    """The later stances' test: the sole's bearing corner (a heel rolls, it does not slide) moves forward past
    ``slip_speed`` (a foot set down ahead on ice keeps going; on friction 1.0 no more than one sample in a row
    passes 0.2 m/s, seeds 0-9), or sideways past ``slip_speed_lateral``."""
    forward = law.slip_speed is not None and reading.sole_forward > law.slip_speed
    sideways = law.slip_speed_lateral is not None and abs(reading.sole_lateral) > law.slip_speed_lateral
    return forward or sideways


def _watch_grip(law: GroundSensing, rows: np.ndarray, reading: FootReading, settled: bool, sampled: bool,
                dt: float) -> None:  # fmt: skip
    """In slip mode: the grip clock runs while no settled sample's bearing corner slides forward past grip_speed
    (the mid-walk test's measure, below its threshold when grip_speed <= slip_speed) and, in the first-step mode,
    no flat sample's ankle moves past it; after ``grip_seconds`` of grip the grip settings come back."""
    rows[SINCE] += dt
    sliding = settled and reading.sole_forward > law.grip_speed
    if rows[MODE] == 1.0:
        sliding = sliding or (sampled and math.hypot(reading.forward, reading.lateral) > law.grip_speed)
    rows[GRIP_TIME] = 0.0 if sliding else rows[GRIP_TIME] + dt
    if rows[GRIP_TIME] >= law.grip_seconds:
        rows[MODE], rows[GRIP_TIME], rows[SLIP_RUN] = 0.0, 0.0, 0.0


def observe(law: GroundSensing, rows: np.ndarray, chain: LegChain, body: BodyReading, clock: tuple[float, int, float],
            g: Any, heading: float, dt: float) -> bool:  # fmt: skip
    """The law's control step on one observation: read the stance foot and update ``rows`` in place.

    :param law: the settings
    :param rows: the law's state rows of one env (changed in place)
    :param chain: the body's leg chain
    :param body: this observation's reading
    :param clock: the gait's (seconds since it began, stance side, seconds since the legs swapped)
    :param g: the gait's settings of the moment (when it stops standing)
    :param heading: the heading, rad
    :param dt: the control step, s
    :return: whether the gait should start again from standing (a slip, with ``restart`` or ``restart_walking``)
    """
    t, stance, stance_time = clock
    walking_time = t - (g.stand_seconds + g.shift_seconds)
    if walking_time < 0.0:
        return False
    reading = read_stance_foot(chain, body, stance, heading)
    # The first stance (the left, as the gait begins): no swap since walking began.
    first = stance == 1 and abs(stance_time - walking_time) < 2.0 * dt
    lateral_speed = heading_frame(heading, body.velocity[0], body.velocity[1])[1]
    fired = sense(law, rows, reading, walking_time, first, stance_time, dt, stance, lateral_speed)
    return fired and (law.restart if first else law.restart_walking)


def settings(law: GroundSensing, rows: np.ndarray, modes: tuple[Any, Any, Any], speed: float) -> tuple[Any, float]:
    """The gait's settings and target speed for the law's mode: the grip settings and the commanded speed in grip
    mode; else the slip (mode 1) or ice (mode 2) settings, the commanded speed scaled by their default speed over
    the grip settings' (1.0 -> 0.5 m/s), so a learner's commands keep their order on either ground. After a slip in
    mid-walk the speed comes down at ``slow_down``: braking hard on ice is what throws the body.

    :param law: the settings
    :param rows: the law's state rows of one env
    :param modes: the (grip, slip, ice) gait settings
    :param speed: the commanded target speed, m/s
    """
    if not rows[MODE]:
        return modes[0], speed
    slip = modes[int(rows[MODE])]
    slow = speed * slip.default_speed / modes[0].default_speed
    if law.slow_down is not None:
        slow = max(slow, speed - law.slow_down * rows[SINCE])
    return slip, slow
