"""The gait lab's joint-angle peaks in stance and swing, from a synthetic trajectory with known curves and
events run through the real GaitCycleRecorder, and the reference table beside them."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest

from humanoid_walk_env.foot_contacts import HEEL_STRIKE, TOE_OFF, FootContacts, FootEvent
from humanoid_walk_env.metrics.gait_cycle import GaitCycleRecorder
from humanoid_walk_env.metrics.joint_ranges import JOINT_REFERENCE, joint_ranges, reference_curve, reference_table

DT = 1 / 240.0
STRIDE = 240  # physics steps per stride (1 s); the right leg half a stride behind the left
TOE_OFF_AT = 0.6  # stance is 60% of the stride
NAMES = ("left_hip_y", "left_knee", "left_ankle_y", "right_hip_y", "right_knee", "right_ankle_y")


def hip(p):  # clinical hip flexion (deg) at stride phase p: +30 at heel strike, -10 at mid-stride
    return 10.0 + 20.0 * math.cos(2 * math.pi * p)


def knee(p):  # 5 deg in stance's middle, 60 deg at 75% of the stride
    return 32.5 - 27.5 * math.cos(2 * math.pi * (p - 0.25))


def ankle(p):  # dorsiflexion: +10 at 40%, -20 at 90%
    return -5.0 + 15.0 * math.cos(2 * math.pi * (p - 0.4))


def _run() -> GaitCycleRecorder:
    recorder = GaitCycleRecorder(NAMES)
    events: list[FootEvent] = []
    for foot, start in ((0, 0), (1, STRIDE // 2)):
        for k in range(6):
            strike = start + k * STRIDE + 1
            events.append(FootEvent(0, strike, foot, HEEL_STRIKE, 0.7 * k, 0.0))
            events.append(FootEvent(0, strike + round(TOE_OFF_AT * STRIDE), foot, TOE_OFF, 0.0, 0.0))
    events = [e._replace(index=i) for i, e in enumerate(sorted(events, key=lambda e: e.step))]
    for step in range(4, 6 * STRIDE, 4):  # a control step every 4 physics steps
        q = []
        for start in (0, STRIDE // 2):
            p = ((step - 1 - start) / STRIDE) % 1.0
            # The env's signs: hip_y and knee negative in flexion, ankle_y positive toe-down.
            q += [-math.radians(hip(p)), -math.radians(knee(p)), -math.radians(ankle(p))]
        seen = tuple(e for e in events if e.step <= step)[-8:]
        contacts = FootContacts(step, (0, 0), 0, 0, (False, False), seen, DT, 12, 1)
        recorder.record(np.array(q), {"foot_contacts": contacts})
    return recorder


def test_peaks_in_stance_and_swing_of_a_known_trajectory():
    ranges = {(r.panel, r.phase): r for r in joint_ranges(_run().cycles())}
    assert len(ranges) == 6 and ranges[("hip flexion", "stance")].strides == 9  # 4 + 5 whole strides
    expected = {
        # (panel, phase): (lowest, highest) of the known curves, stance = 0-60%, swing = 60-100%
        ("hip flexion", "stance"): (-10.0, 30.0),
        ("hip flexion", "swing"): (hip(0.6), 30.0),
        ("knee flexion", "stance"): (5.0, knee(0.6)),
        ("knee flexion", "swing"): (knee(1.0), 60.0),
        ("ankle dorsiflexion", "stance"): (ankle(0.0), 10.0),
        ("ankle dorsiflexion", "swing"): (-20.0, ankle(0.6)),
    }
    for key, (low, high) in expected.items():
        # Within 0.5 deg: the curves are sampled every control step (1/60 of a stride) and resampled.
        assert ranges[key].low == pytest.approx(low, abs=0.5), key
        assert ranges[key].high == pytest.approx(high, abs=0.5), key


def test_the_reference_table_sets_each_peak_beside_the_adult_band():
    table = reference_table(joint_ranges(_run().cycles()), title="synthetic")
    assert "| hip flexion | stance | -10.0, +30.0 | -15 to -5 | +25 to +35 |" in table
    assert "synthetic" in table.splitlines()[0] and len(table.splitlines()) == 8
    assert set(JOINT_REFERENCE) == {(p, ph) for p in ("hip flexion", "knee flexion", "ankle dorsiflexion")
                                    for ph in ("stance", "swing")}  # fmt: skip
    # The outline passes through its key points: the hip extends to -10 at half the stride.
    assert reference_curve("hip flexion")[50] == -10.0 and reference_curve("knee flexion").max() == 62.0


def test_no_toe_off_no_ranges_and_the_figure_draws_the_reference(tmp_path: pathlib.Path):
    from humanoid_walk_cli.gait_plot import plot_gait_cycle

    assert joint_ranges(GaitCycleRecorder(NAMES).cycles()) == []
    path = plot_gait_cycle(_run().cycles(), tmp_path / "cycle.png", "synthetic")
    assert path.stat().st_size > 10_000
