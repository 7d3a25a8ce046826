"""Joint angle peaks in stance and in swing over the normalised gait cycle, beside typical adult walking:
what a gait-cycle figure says in numbers (hip, knee and ankle, clinical signs as in :mod:`gait_cycle`).

The reference: typical adult walking at the preferred speed (about 1.3 m/s), read off the normative curves of
D. A. Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed., Wiley 2009 (ch. 1, the sagittal
joint angles over the stride, natural cadence), and J. Perry and J. M. Burnfield, *Gait Analysis: Normal and
Pathological Function*, 2nd ed., SLACK 2010 (the ankle, knee and hip chapters: peak hip extension about 10
degrees in terminal stance, knee about 40 degrees at toe-off and 60 in initial swing, ankle about 10
degrees of dorsiflexion in terminal stance and 15-20 of plantarflexion at toe-off). The figures are rounded
bands for a peak, quoted, not measured here; people vary by several degrees.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from humanoid_walk_env.metrics.gait_cycle import CYCLE_POINTS, JOINTS, LegCycles

PHASES = ("stance", "swing")

#: Adult reference peaks (degrees, clinical signs): (panel, phase) -> (lowest, highest) of the curve there,
#: each a (from, to) band. Stance runs from heel strike to toe-off (about 60% of the stride), swing after it.
JOINT_REFERENCE: dict[tuple[str, str], tuple[tuple[float, float], tuple[float, float]]] = {
    ("hip flexion", "stance"): ((-15.0, -5.0), (25.0, 35.0)),  # extension late in stance; flexed at heel strike
    ("hip flexion", "swing"): ((-10.0, 5.0), (30.0, 40.0)),  # from toe-off to flexion in late swing
    ("knee flexion", "stance"): ((0.0, 10.0), (35.0, 45.0)),  # nearly straight in mid-stance; 40 at toe-off
    ("knee flexion", "swing"): ((0.0, 10.0), (55.0, 70.0)),  # peak in initial swing; straight at heel strike
    ("ankle dorsiflexion", "stance"): ((-25.0, -10.0), (5.0, 15.0)),  # push-off at toe-off; terminal stance
    ("ankle dorsiflexion", "swing"): ((-25.0, -10.0), (-5.0, 5.0)),  # from toe-off back to neutral
}

#: Key points (percent of the stride, degrees) of the reference curves from the same sources, joined by
#: straight lines where a figure draws them: an outline of the normative curve, not data.
REFERENCE_CURVES: dict[str, tuple[tuple[float, float], ...]] = {
    "hip flexion": ((0, 30), (15, 25), (30, 10), (50, -10), (60, 0), (75, 25), (87, 35), (100, 30)),
    "knee flexion": ((0, 5), (15, 18), (40, 4), (60, 38), (72, 62), (85, 30), (97, 2), (100, 5)),
    "ankle dorsiflexion": ((0, 0), (7, -6), (45, 10), (62, -18), (75, -3), (87, 2), (100, 0)),
}


@dataclass(frozen=True)
class JointRange:
    """One joint's lowest and highest angle in one phase of the mean stride (degrees).

    :param panel: "hip flexion", "knee flexion" or "ankle dorsiflexion"
    :param phase: "stance" (heel strike to the mean toe-off) or "swing" (the rest of the stride)
    :param low: the mean curve's lowest angle in the phase
    :param high: its highest
    :param strides: strides the mean is over (both legs)
    """

    panel: str
    phase: str
    low: float
    high: float
    strides: int


def reference_curve(panel: str) -> np.ndarray:
    """The reference outline of a panel sampled on the cycle's ``CYCLE_POINTS`` (degrees).

    :param panel: one of ``JOINTS``' panels
    """
    points = np.asarray(REFERENCE_CURVES[panel], dtype=np.float64)
    return np.interp(np.linspace(0.0, 100.0, CYCLE_POINTS), points[:, 0], points[:, 1])


def joint_ranges(legs: tuple[LegCycles, LegCycles]) -> list[JointRange]:
    """The peaks of each panel in stance and swing, from the mean over both legs' strides, cut at their mean
    toe-off. A panel without strides or without a toe-off is left out.

    :param legs: (left, right) strides, as ``GaitCycleRecorder.cycles()`` returns them
    """
    out = []
    toe_offs = [t for leg in legs for t in leg.toe_off]
    if not toe_offs:
        return out
    cut = round(float(np.mean(toe_offs)))  # the cycle's samples are at whole percents
    for panel, _, _ in JOINTS:
        rows = [leg.angles.get(panel) for leg in legs]
        rows = [r for r in rows if r is not None and len(r)]
        if not rows:
            continue
        strides = np.concatenate(rows)
        mean = strides.mean(axis=0)
        for phase, part in (("stance", mean[: cut + 1]), ("swing", mean[cut:])):
            out.append(JointRange(panel, phase, float(part.min()), float(part.max()), len(strides)))
    return out


def _band(band: tuple[float, float]) -> str:
    return f"{band[0]:+.0f} to {band[1]:+.0f}"


def reference_table(ranges: list[JointRange], title: str = "measured") -> str:
    """A Markdown table: each panel and phase, the measured lowest and highest angle beside the adult bands.

    :param ranges: from :func:`joint_ranges`
    :param title: what the measured column is (an agent's name)
    """
    lines = [
        f"| joint | phase | {title}: lowest, highest (deg) | adult: lowest | adult: highest |",
        "|---|---|---|---|---|",
    ]
    for r in ranges:
        low, high = JOINT_REFERENCE[(r.panel, r.phase)]
        lines.append(f"| {r.panel} | {r.phase} | {r.low:+.1f}, {r.high:+.1f} | {_band(low)} | {_band(high)} |")
    return "\n".join(lines)
