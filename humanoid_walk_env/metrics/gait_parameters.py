"""Gait parameters from a tally of foot contacts and heel strikes: cadence, step and stride length, duty
factor, double support, flight, left/right symmetry, step width, heading drift, and the biomechanical word
for the gait (walk, run, hop, skip). Pure arithmetic: :mod:`gait_events` builds the tallies.

What is undefined (no contact, fewer than one stride, no alternating steps) is ``None``, never NaN, and
``GaitParameters.reason`` says why; tables print it as "n/a".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

# Tensorboard keys: ``gait/<name>`` for every numeric field of GaitParameters that is defined.
KEY_PREFIX = "gait/"

#: Flight fraction (of the time) at or below which a gait has "no flight phase". Debounced stance already
#: ignores contact gaps under 50 ms, so this only forgives a stray few physics steps.
FLIGHT_TOLERANCE = 0.01
#: Duty factor at or above which a gait can be a walk (Alexander 1989: walking > 0.5, running < 0.5).
WALK_DUTY_FACTOR = 0.5
#: Share of successive heel strikes that must be by the other foot for a gait to be a walk: a no-flight
#: gait whose one foot steps again and again while the other stays down is a shuffle, not a walk.
#: (BalancedGait: 0.94 over an episode; a stray repeat or a two-footed landing is forgiven.)
WALK_ALTERNATION = 0.75
#: A walk is called a limp (an asymmetric walk) when the step-length or step-time symmetry index is beyond
#: this many percent either way. Healthy adults stay within about 10%: Patterson et al. (2008) set the
#: normative range of the left/right ratio at 0.9-1.1 (the 95% interval of 24 healthy adults walking
#: overground), i.e. a symmetry index within about 9.5%; 20% is twice that, so only a clear limp is named.
LIMP_SYMMETRY_INDEX = 20.0
#: ... or when the two feet's duty factors differ by more than this (healthy stance: about 0.6 each side).
LIMP_DUTY_DIFFERENCE = 0.1
GAIT_WORDS = ("walk", "limp", "run", "hop", "skip", "shuffle", "n/a")
#: Strides of each foot a window (an episode, or its part in an interval) needs to show a steady gait: a
#: body that falls within a second kicks its feet a few times on the way down, which is no gait.
MIN_STRIDES = 2
#: ... while its torso moves at least this fast (m/s, either way): a falling body's kicks go nowhere.
MIN_SPEED = 0.1


@dataclass(frozen=True)
class Reference:
    """Typical adult human walking at its preferred speed (about 1.3 m/s), for the results tables.

    Sources: J. Perry and J. M. Burnfield, *Gait Analysis: Normal and Pathological Function*, 2nd ed.,
    SLACK 2010 (ch. 1-2: cadence about 113 steps/min, stride about 1.4 m, stance 60% and two periods of
    double support of about 10% each of the gait cycle); M. W. Whittle, *Gait Analysis: an Introduction*,
    4th ed., 2007 (adult cadence about 100-120 steps/min); R. McN. Alexander, Optimization and gaits in the
    locomotion of vertebrates, *Physiol. Rev.* 69, 1989 (walking: duty factor > 0.5, no flight; running:
    < 0.5); R. O. Robinson, W. Herzog and B. M. Nigg, Use of force platform variables to quantify the
    effects of chiropractic manipulation on gait symmetry, *J. Manipulative Physiol. Ther.* 10, 1987 (the
    symmetry index; healthy gait within a few percent); K. K. Patterson et al., Gait asymmetry in
    community-ambulating stroke survivors, *Arch. Phys. Med. Rehabil.* 89, 2008 (normative left/right
    ratio 0.9-1.1; the limp bound :data:`LIMP_SYMMETRY_INDEX`).
    """

    speed: str = "about 1.3 m/s"
    cadence: str = "100-120"
    step_length: str = "0.6-0.8"
    stride_length: str = "1.2-1.6"
    duty_factor: str = "about 0.6"
    double_support: str = "about 0.2"
    flight: str = "0"
    symmetry: str = "within a few %"
    gait: str = "walk"


REFERENCE = Reference()


@dataclass
class GaitTally:
    """Additive counts over one window (an interval, an episode, a whole run), pooled over envs.

    Times are in physics steps of ``step_seconds``; stance is debounced (``foot_contacts``), the
    ``contact_*`` counts are the raw physics-rate contacts (normal force > 0). Per-foot pairs are (left, right).

    A tally of one window (``window_tally``) is *raw*. Pooled with :meth:`add`, a raw window with fewer
    than ``MIN_STRIDES`` strides of each foot, or (where the torso's displacement is known) whose torso moved
    slower than ``MIN_SPEED``, is set aside as unsteady (only its time and contacts are counted, in
    ``unsteady_*``), so the figures describe the steady gait only.
    """

    physics_steps: int = 0
    step_seconds: float = 0.0
    sample_steps: int = 1
    stance_steps: list[int] = field(default_factory=lambda: [0, 0])
    double_steps: int = 0
    joint_stance_steps: int = 0
    flight_steps: int = 0
    contact_steps: list[int] = field(default_factory=lambda: [0, 0])
    contact_double_steps: int = 0
    contact_flight_steps: int = 0
    heel_strikes: list[int] = field(default_factory=lambda: [0, 0])
    #: Alternating steps, by the foot that strikes: its time since the other foot's strike (s), its
    #: length (m, along +x from the other foot's strike) and the width between the two strikes (m, |dy|).
    step_times: tuple[list[float], list[float]] = field(default_factory=lambda: ([], []))
    step_lengths: tuple[list[float], list[float]] = field(default_factory=lambda: ([], []))
    step_widths: list[float] = field(default_factory=list)
    stride_times: list[float] = field(default_factory=list)
    stride_lengths: list[float] = field(default_factory=list)
    #: Successive heel strikes: by the other foot (alternations), by the same foot (repeats), or by the
    #: other foot within the debounce time (together: both feet land at once).
    alternations: int = 0
    repeats: int = 0
    together: int = 0
    dx: float = 0.0
    dy: float = 0.0
    displacement_known: bool = False
    missed_events: int = 0
    strides_per_foot: list[int] = field(default_factory=lambda: [0, 0])
    steady_windows: int = 0
    unsteady_windows: int = 0
    unsteady_steps: int = 0
    unsteady_contact_steps: int = 0

    @property
    def raw(self) -> bool:
        """True for one window's tally, False for a pool."""
        return self.steady_windows == 0 and self.unsteady_windows == 0

    def add(self, other: GaitTally) -> None:
        """Pool ``other`` into this tally (an unsteady raw window: only its time and contacts)."""
        self.step_seconds = self.step_seconds or other.step_seconds
        self.sample_steps = max(self.sample_steps, other.sample_steps)
        if other.raw:
            seconds = other.physics_steps * other.step_seconds
            still = other.displacement_known and abs(other.dx) < MIN_SPEED * seconds
            if min(other.strides_per_foot) < MIN_STRIDES or still:
                self.unsteady_windows += 1
                self.unsteady_steps += other.physics_steps
                self.unsteady_contact_steps += sum(other.contact_steps) + sum(other.heel_strikes)
                return
            self.steady_windows += 1
        else:
            self.steady_windows += other.steady_windows
            self.unsteady_windows += other.unsteady_windows
            self.unsteady_steps += other.unsteady_steps
            self.unsteady_contact_steps += other.unsteady_contact_steps
        self.physics_steps += other.physics_steps
        for k in (0, 1):
            self.strides_per_foot[k] += other.strides_per_foot[k]
            self.stance_steps[k] += other.stance_steps[k]
            self.contact_steps[k] += other.contact_steps[k]
            self.heel_strikes[k] += other.heel_strikes[k]
            self.step_times[k].extend(other.step_times[k])
            self.step_lengths[k].extend(other.step_lengths[k])
        self.double_steps += other.double_steps
        self.joint_stance_steps += other.joint_stance_steps
        self.flight_steps += other.flight_steps
        self.contact_double_steps += other.contact_double_steps
        self.contact_flight_steps += other.contact_flight_steps
        self.step_widths.extend(other.step_widths)
        self.stride_times.extend(other.stride_times)
        self.stride_lengths.extend(other.stride_lengths)
        self.alternations += other.alternations
        self.repeats += other.repeats
        self.together += other.together
        self.dx += other.dx
        self.dy += other.dy
        self.displacement_known = self.displacement_known or other.displacement_known
        self.missed_events += other.missed_events


@dataclass(frozen=True)
class GaitParameters:
    """The gait of one window. ``None`` where undefined; ``reason`` says why (empty when all is measured).

    :param gait: "walk" (no flight phase, duty factor >= 0.5 and alternating heel strikes), "limp" (a walk
        whose step-length or step-time symmetry index is beyond ``LIMP_SYMMETRY_INDEX`` percent, or whose
        feet's duty factors differ by more than ``LIMP_DUTY_DIFFERENCE``: an asymmetric walk), "shuffle"
        (no flight phase, but the heel strikes do not alternate: one foot steps again and again),
        "run" (alternating feet with flight), "hop" (both feet land together, or one foot lands again and
        again), "skip" (each foot lands twice in a row, with flight), or "n/a"
    :param reason: why figures are missing, or ""
    :param duration: seconds of steady gait the figures cover (with no steady gait: seconds of the window)
    :param contact_rate: "physics" (contacts read after every physics step) or "control" (once per control
        step: flight is overstated, see docs/gait_lab.md)
    :param heel_strikes: heel strikes of both feet
    :param strides: same-foot heel-strike pairs
    :param unsteady_time: seconds set aside as no steady gait (episodes, or their parts in an interval, with
        fewer than ``MIN_STRIDES`` strides of each foot: a fall within a second, standing)
    :param cadence: heel strikes per minute (steps/min)
    :param step_length: mean forward distance between the two feet's successive heel strikes (m)
    :param stride_length: mean forward distance between one foot's successive heel strikes (m)
    :param step_time: mean time between the two feet's successive heel strikes (s)
    :param duty_factor_left: the left foot's stance fraction of the time
    :param duty_factor_right: the right foot's
    :param duty_factor: their mean
    :param double_support: fraction of the time in the gait cycle's double support: both feet in stance
        after one landed while the other stood, until the other's toe-off
    :param joint_stance: fraction of the time both feet stand after landing together (within 50 ms: a
        two-footed hop's ground phase, or standing from the start pose); not double support
    :param flight: fraction of the time with neither foot in stance
    :param contact_flight: fraction of the physics steps with neither foot pressing (raw, not debounced)
    :param step_time_si: symmetry index of the step time, 100 * (L - R) / ((L + R) / 2), percent
    :param step_length_si: the same of the step length, percent
    :param step_width: mean lateral distance between the two feet's successive heel strikes (m)
    :param heading_drift: the torso's lateral over forward displacement (m per m; + is toward +y, left)
    :param missed_events: heel strikes / toe-offs a wrapper's long decision interval hid (0 normally)
    """

    gait: str
    reason: str
    duration: float
    contact_rate: str
    heel_strikes: int
    strides: int
    unsteady_time: float = 0.0
    cadence: float | None = None
    step_length: float | None = None
    stride_length: float | None = None
    step_time: float | None = None
    duty_factor_left: float | None = None
    duty_factor_right: float | None = None
    duty_factor: float | None = None
    double_support: float | None = None
    joint_stance: float | None = None
    flight: float | None = None
    contact_flight: float | None = None
    step_time_si: float | None = None
    step_length_si: float | None = None
    step_width: float | None = None
    heading_drift: float | None = None
    missed_events: int = 0

    @property
    def walks(self) -> bool:
        """True if the gait is a walk in the biomechanical sense (no flight phase, duty factor >= 0.5,
        alternating heel strikes), symmetric or not: "walk" or "limp"."""
        return self.gait in ("walk", "limp")

    def scalars(self) -> dict[str, float]:
        """The defined numeric figures under their ``gait/*`` tensorboard keys."""
        out: dict[str, float] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("gait", "reason", "contact_rate") or value is None:
                continue
            out[KEY_PREFIX + f.name] = float(value)
        out[KEY_PREFIX + "walks"] = float(self.walks)
        return out

    def as_dict(self) -> dict[str, str | float | None]:
        """Flat, for JSON: ``gait`` (the word), ``gait_reason``, ``gait_contact_rate`` and ``gait_<figure>``
        (a float, or None where n/a)."""
        out: dict[str, str | float | None] = {"gait": self.gait}
        for f in fields(self):
            if f.name != "gait":
                value = getattr(self, f.name)
                out[f"gait_{f.name}"] = value if value is None or isinstance(value, str) else float(value)
        return out

    def describe(self) -> str:
        """One line for a console: the word and the main figures, or why they are missing."""
        if self.gait == "n/a":
            return f"gait n/a ({self.reason})"
        text = (
            f"{self.gait}: cadence {_fmt(self.cadence, 0)} steps/min, step {_fmt(self.step_length, 2)} m, "
            f"duty {_fmt(self.duty_factor_left, 2)} / {_fmt(self.duty_factor_right, 2)}, "
            f"double support {_fmt(self.double_support, 2)}, flight {_fmt(self.flight, 2)}"
        )
        return text + (f" ({self.reason})" if self.reason else "")


def _fmt(value: float | None, digits: int) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def _mean(values: list[float]) -> float | None:
    return sum(values) / len(values) if values else None


def symmetry_index(left: float | None, right: float | None) -> float | None:
    """Robinson et al. (1987): 100 * (L - R) / ((L + R) / 2), percent; None if undefined.

    :param left: the left side's mean
    :param right: the right side's mean
    """
    if left is None or right is None or not math.isfinite(left + right) or abs(left + right) < 1e-12:
        return None
    return 100.0 * (left - right) / (0.5 * (left + right))


def classify(tally: GaitTally, duty_factor: float, flight: float) -> str:
    """The biomechanical word for a gait with at least one stride.

    :param tally: its heel-strike sequence counts
    :param duty_factor: mean stance fraction of the two feet
    :param flight: fraction of the time with neither foot in stance
    """
    successive = tally.alternations + tally.repeats + tally.together
    alternating = successive > 0 and tally.alternations >= WALK_ALTERNATION * successive
    if flight <= FLIGHT_TOLERANCE and duty_factor >= WALK_DUTY_FACTOR:
        return "walk" if alternating else "shuffle"
    if tally.together >= max(tally.alternations, tally.repeats) and tally.together > 0:
        return "hop"  # both feet land at once
    if tally.repeats >= 2 * tally.alternations:
        return "hop"  # on one leg
    if 2 * tally.repeats >= tally.alternations:
        return "skip"  # each foot twice in a row
    return "run"


def limp_reasons(
    step_length_si: float | None, step_time_si: float | None, duty_left: float | None, duty_right: float | None
) -> list[str]:
    """What makes a walk a limp: each bound it is beyond (empty: a symmetric walk). Undefined figures count
    as symmetric.

    :param step_length_si: the step length's symmetry index, percent
    :param step_time_si: the step time's, percent
    :param duty_left: the left foot's duty factor
    :param duty_right: the right foot's
    """
    out = []
    for name, si in (("step length", step_length_si), ("step time", step_time_si)):
        if si is not None and abs(si) > LIMP_SYMMETRY_INDEX:
            out.append(f"{name} symmetry index {si:+.0f}% (beyond +-{LIMP_SYMMETRY_INDEX:g}%)")
    if duty_left is not None and duty_right is not None and abs(duty_left - duty_right) > LIMP_DUTY_DIFFERENCE:
        out.append(f"duty factors {duty_left:.2f} / {duty_right:.2f} (differ by more than {LIMP_DUTY_DIFFERENCE:g})")
    return out


def gait_parameters(tally: GaitTally) -> GaitParameters:
    """The gait of a tally. Never raises and never returns NaN: what is undefined is None, with a reason.

    :param tally: a window's counts, or a pool of them
    """
    if tally.raw:
        pooled = GaitTally()
        pooled.add(tally)
        tally = pooled
    duration = tally.physics_steps * tally.step_seconds
    unsteady = tally.unsteady_steps * tally.step_seconds
    rate = "physics" if tally.sample_steps == 1 else "control"
    strikes = sum(tally.heel_strikes)
    strides = len(tally.stride_times)
    base = {"contact_rate": rate, "heel_strikes": strikes, "strides": strides, "unsteady_time": unsteady}
    base["missed_events"] = tally.missed_events
    if tally.steady_windows == 0:
        base["duration"] = unsteady
        if tally.unsteady_steps == 0:
            return GaitParameters("n/a", "no simulated time", **base)
        if tally.unsteady_contact_steps == 0:
            return GaitParameters("n/a", "no foot touched the ground", **base)
        why = (
            f"no steady gait: no episode holds {MIN_STRIDES} strides of each foot while moving at >= {MIN_SPEED} m/s "
            "(it falls, stands or kicks in place)"
        )
        return GaitParameters("n/a", why, **base)
    base["duration"] = duration
    steps = tally.physics_steps
    duty_left, duty_right = tally.stance_steps[0] / steps, tally.stance_steps[1] / steps
    duty = 0.5 * (duty_left + duty_right)
    flight = tally.flight_steps / steps
    reasons = []
    share = duration / (duration + unsteady)
    if unsteady > 0:
        reasons.append(f"over the steady {share:.0%} of the time (the rest: falls, standing, kicking in place)")
    if share < 0.5:
        reasons.insert(0, "no word: steady gait under half the time")
    left_time, right_time = _mean(tally.step_times[0]), _mean(tally.step_times[1])
    left_length, right_length = _mean(tally.step_lengths[0]), _mean(tally.step_lengths[1])
    all_times = tally.step_times[0] + tally.step_times[1]
    if not all_times:
        reasons.append("no alternating steps: step figures n/a")
    elif left_time is None or right_time is None:
        reasons.append("steps of one foot only: symmetry n/a")
    heading = tally.dy / tally.dx if tally.dx > 0.1 else None
    if heading is None:
        reasons.append("under 0.1 m forward: heading drift n/a")
    if tally.missed_events:
        reasons.append(f"{tally.missed_events} events hidden by the decision interval")
    word = classify(tally, duty, flight) if share >= 0.5 else "n/a"
    step_time_si = symmetry_index(left_time, right_time)
    step_length_si = symmetry_index(left_length, right_length)
    if word == "walk":
        limp = limp_reasons(step_length_si, step_time_si, duty_left, duty_right)
        if limp:
            word = "limp"
            reasons.insert(0, "limp: " + ", ".join(limp))
    return GaitParameters(
        gait=word,
        reason="; ".join(reasons),
        cadence=60.0 * strikes / duration,
        step_length=_mean(tally.step_lengths[0] + tally.step_lengths[1]),
        stride_length=_mean(tally.stride_lengths),
        step_time=_mean(all_times),
        duty_factor_left=duty_left,
        duty_factor_right=duty_right,
        duty_factor=duty,
        double_support=tally.double_steps / steps,
        joint_stance=tally.joint_stance_steps / steps,
        flight=flight,
        contact_flight=tally.contact_flight_steps / steps,
        step_time_si=step_time_si,
        step_length_si=step_length_si,
        step_width=_mean(tally.step_widths),
        heading_drift=heading,
        **base,
    )
