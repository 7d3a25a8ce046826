"""Push recovery for :class:`~baselines.balanced_gait.BalancedGait`: capture-point stepping that acts only when
the body's velocity leaves the unperturbed walk's envelope (docs/balanced_gait.md).

The linear inverted pendulum's capture point lies ``v / omega`` ahead of the centre of mass, with
``omega = sqrt(g / com_height)``: a foot set down there stops the body. Inside the envelope nothing here acts
(:meth:`PushRecovery.assess` returns None), so the controller's actions stay bit for bit. It acts once the lateral
speed passes ``lateral_above`` (0.8 m/s; the unperturbed walk stays under 0.35 on the seeds measured) or, if
enabled, the forward speed passes the target by ``forward_above`` (off by default: it trades 20 N s forward pushes
for 40 N s ones). Then, per control step, with ``e`` the speed beyond the walk's own range (``*_nominal``, m/s):

- **placement**: the swing foot moves by ``placement_gain * e / omega`` (the capture point's shift), laterally
  and sagittally, as an angle of the swing thigh over ``hip_height`` (forward reach capped at ``max_reach``);
- **timing, sideways**: when the capture point lies beyond the stance ankle, away from the swing foot (the swing
  foot cannot cross over: hip_x adducts at most 0.26 rad), the swing foot is set down at once
  (``quick_touchdown``) so the other leg, now free, steps out next: a two-step recovery; otherwise the lift is
  ``lateral_lift`` s per m/s of ``e`` shorter than the nominal law's (which lengthens it), a quick wide step;
- **forward** (when enabled): the torso leans back by ``lean_back`` per m/s (the hip strategy) and steps are
  ``forward_lift`` s per m/s longer (negative: quicker);
- **torso**: the stance hip's torso correction is ``torso_gain`` times the nominal, keeping the pelvis level so
  the hip's range still reaches the capture point.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from baselines._settings import check_fields, settings_of
from humanoid_walk_env.walk_env import GRAVITY


@dataclass(frozen=True)
class Adjustment:
    """What the recovery changes for one control step (rad, s), from :meth:`PushRecovery.assess`.

    :param sagittal: added to the swing thigh's sagittal world angle (negative: further forward)
    :param lateral: added to its coronal world angle (positive: toward +y, the left)
    :param lift: seconds added to swing state 0 (negative: shorter)
    :param touchdown: end swing state 0 now (set the swing foot down)
    :param lean: added to the torso's pitch target (negative: back)
    :param torso_gain: multiplies the torso's pitch and roll errors at the stance hip
    :param max_reach: the swing thigh's sagittal world angle reaches forward at most this far (rad): further, the
        straightened leg would not come down in time
    """

    sagittal: float = 0.0
    lateral: float = 0.0
    lift: float = 0.0
    touchdown: bool = False
    lean: float = 0.0
    torso_gain: float = 1.0
    max_reach: float = math.inf


@dataclass(frozen=True)
class PushRecovery:
    """Settings of the push recovery (m/s, m, s, rad). Bad values raise ``ValueError`` naming the setting.

    :param forward_above: it acts when the forward speed exceeds the target by more than this (m/s)
    :param backward_above: ... or falls short of it by more than this (m/s; ``inf``: never on backward pushes)
    :param lateral_above: ... or the lateral speed's magnitude exceeds this (m/s)
    :param com_height: the centre of mass's height for the capture point's ``omega`` (m); None: the body's, which
        BalancedGait reads from its env (``env.com_height``, 0.891 m for humanoid17_v1 standing)
    :param hip_height: the hip's height over the ground, to turn a foot shift into a thigh angle (m)
    :param placement_gain: share of the capture point's shift beyond the envelope the swing foot follows, sagittal
    :param placement_gain_lateral: the same, lateral
    :param max_angle: bound on each placement change (rad)
    :param quick_touchdown: set the swing foot down at once when the capture point lies beyond the stance foot
    :param lateral_lift: extra lift per m/s of lateral excess when no quick touch-down is due (s/(m/s); negative:
        shorter, a quick wide step)
    :param forward_lift: extra lift per m/s of forward excess (s/(m/s); negative: quicker steps)
    :param lean_back: backward torso lean per m/s of forward excess (rad/(m/s))
    :param max_lean_back: bound on that lean (rad)
    :param torso_gain: the stance hip's torso correction while it acts, times the nominal (>= 1 stiffer)
    :param touchdown_margin: the quick touch-down comes when the capture point lies this far (m) beyond the stance
        ankle, on the side away from the swing foot (negative: still inside it)
    :param max_reach: while it acts, the swing thigh's sagittal world angle reaches forward at most this far (rad)
    :param lateral_nominal: the placement and timing changes grow with the lateral speed beyond this (m/s; at
        most ``lateral_above``): it acts only past ``lateral_above``, but as far as the push has moved the body past
        the walk's own range
    :param forward_nominal: the same, forward (at most ``forward_above``)
    :param touchdown_after: the quick touch-down waits until the swing has lasted this long (s), so a foot just
        lifting is not counted as landed
    """

    forward_above: float = math.inf
    backward_above: float = math.inf
    lateral_above: float = 0.8
    com_height: float | None = None
    hip_height: float = 0.85
    # Tuned as 0.86 and 1.78 with a 1 m pendulum; times sqrt(1 m / 0.891 m) the same foot placement with the body's.
    placement_gain: float = 0.9111
    placement_gain_lateral: float = 1.886
    max_angle: float = 0.6
    quick_touchdown: bool = True
    lateral_lift: float = -0.23
    forward_lift: float = -0.03
    lean_back: float = 0.43
    max_lean_back: float = 0.5
    torso_gain: float = 2.12
    touchdown_after: float = 0.04
    touchdown_margin: float = 0.05
    max_reach: float = 0.64
    lateral_nominal: float = 0.36
    forward_nominal: float = 0.73

    def __post_init__(self) -> None:
        ranges: dict[str, tuple] = {"torso_gain": (1.0, None)}
        for name in ("forward_above", "backward_above", "lateral_above", "com_height", "hip_height", "max_angle",
                     "max_reach", "lateral_nominal", "forward_nominal"):  # fmt: skip
            ranges[name] = (0.0, None, True)
        for name in ("placement_gain", "placement_gain_lateral", "lean_back", "max_lean_back", "touchdown_after"):
            ranges[name] = (0.0, None)
        check_fields(self, ranges, flags=("quick_touchdown",), optional=("com_height",),
                     infinite=("forward_above", "backward_above", "lateral_above"))  # fmt: skip
        if self.lateral_nominal > self.lateral_above or self.forward_nominal > self.forward_above:
            raise ValueError("PushRecovery.lateral_nominal and forward_nominal must be at most lateral_above and "
                             "forward_above")

    @property
    def omega(self) -> float:
        """The pendulum's rate sqrt(g / com_height), 1/s.

        :raises ValueError: ``com_height`` is None (not yet given the body's: :meth:`for_body`)
        """
        if self.com_height is None:
            raise ValueError("PushRecovery.com_height is None: give the body's, PushRecovery.for_body(env.com_height)")
        return math.sqrt(GRAVITY / self.com_height)

    def for_body(self, com_height: float) -> PushRecovery:
        """These settings with the body's centre-of-mass height where ``com_height`` is None (m)."""
        return self if self.com_height is not None else dataclasses.replace(self, com_height=float(com_height))

    def assess(self, speed_error: float, v_lat: float, d_lat: float, stance_left: bool) -> Adjustment | None:
        """What to change this control step, or None inside the envelope (the controller acts as without it).

        :param speed_error: forward speed minus the target, heading frame (m/s)
        :param v_lat: lateral speed, heading frame, positive to the left (m/s)
        :param d_lat: the centre of mass's offset to the left of the stance ankle (m)
        :param stance_left: the left leg stands (the right swings)
        """
        e_fwd = _beyond(speed_error, self.forward_above, self.backward_above)
        e_lat = _beyond(v_lat, self.lateral_above, self.lateral_above)
        if e_fwd == 0.0 and e_lat == 0.0:
            return None
        # Past the thresholds, the changes grow with the speed beyond the walk's own range.
        if e_fwd != 0.0:
            e_fwd = _beyond(speed_error, self.forward_nominal, self.backward_above)
        if e_lat != 0.0:
            e_lat = _beyond(v_lat, self.lateral_nominal, self.lateral_nominal)
        # The capture point moves by e / omega beyond where the envelope's would be: the foot follows it.
        sagittal = -self._angle(self.placement_gain * e_fwd / self.omega)
        lateral = self._angle(self.placement_gain_lateral * e_lat / self.omega)
        lift = self.forward_lift * max(e_fwd, 0.0)
        touchdown = False
        if e_lat != 0.0:
            # The capture point beyond the stance ankle, away from the swing foot: the swing foot cannot cross
            # over to it, so it is set down at once and the other leg steps out next.
            xi = d_lat + v_lat / self.omega
            beyond = xi if stance_left else -xi
            toward_stance = e_lat > 0.0 if stance_left else e_lat < 0.0
            if toward_stance and beyond > self.touchdown_margin:
                touchdown = self.quick_touchdown
            else:
                lift += self.lateral_lift * abs(e_lat)
        lean = -min(self.lean_back * max(e_fwd, 0.0), self.max_lean_back)
        return Adjustment(sagittal, lateral, lift, touchdown, lean, self.torso_gain, self.max_reach)

    def _angle(self, shift: float) -> float:
        a = math.atan2(shift, self.hip_height)
        return min(max(a, -self.max_angle), self.max_angle)


def _beyond(value: float, above: float, below: float) -> float:
    """How far ``value`` lies outside ``[-below, above]`` (signed; 0 inside)."""
    if value > above:
        return value - above
    if value < -below:
        return value + below
    return 0.0


def recovery_of(value: PushRecovery | Mapping[str, Any] | bool | None) -> PushRecovery | None:
    """A ``recovery`` argument made a :class:`PushRecovery` (or None: off).

    :param value: a PushRecovery, a mapping of its settings, True (its defaults), or None / False (off)
    :raises ValueError: anything else, or a mapping with an unknown setting, naming ``recovery``
    """
    return settings_of(value, PushRecovery, "recovery")
