"""BalancedGait's stride and placement law: how long the swing foot lifts, and where it lands (SIMBICON's swing
thigh angle from the centre of mass's offset and velocity, in the heading frame), with the speed integral."""

from __future__ import annotations

from typing import Any

from baselines.kinematics import RIGHT


def lift_seconds(g: Any, v_lat: float, speed: float, dt: float) -> float:
    """How long swing state 0 (knee lifting) lasts, s.

    :param g: the settings (:class:`baselines.gait_gains.BalancedGaitGains`)
    :param v_lat: the lateral speed, heading frame, m/s
    :param speed: the target speed, m/s
    :param dt: the control step, s
    """
    # A sideways push (fast lateral motion) lengthens the lift, so the foot is not set down too soon.
    lift = g.swing_seconds + g.swing_extend * max(0.0, abs(v_lat) - g.swing_extend_above)
    if g.swing_seconds_per_speed != 0.0:
        lift = max(lift + g.swing_seconds_per_speed * speed, dt)
    return lift


def integrate_speed(g: Any, integral: float, v_fwd: float, speed: float, dt: float) -> float:
    """The speed error's integral after one control step (m), within its bounds (a fall does not wind it up)."""
    limit = g.speed_integral_limit
    low = -limit * g.speed_integral_behind
    return min(max(integral + (v_fwd - speed) * dt, low), limit)


def placement(g: Any, k: int, swing: int, d: tuple, v: tuple, speed: float, integral: float, steer: tuple,
              leg_length: float, adj: Any) -> tuple[float, float]:  # fmt: skip
    """The swing thigh's world angles (sagittal, coronal), rad.

    :param g: the settings
    :param k: the swing state (0, 1)
    :param swing: the swing leg (0 right, 1 left)
    :param d: the centre of mass's offset (ahead of, left of) the stance ankle, heading frame, m
    :param v: its velocity (forward, left), heading frame, m/s
    :param speed: the target speed, m/s
    :param integral: the speed error's integral, m
    :param steer: a learner's ``(step_offset, step_offset_lateral)``, rad
    :param leg_length: hip to ankle, m
    :param adj: the push recovery's :class:`baselines.push_recovery.Adjustment`, or None
    """
    outward = -1.0 if swing == RIGHT else 1.0
    sagittal = g.swing_hip[k] + steer[0] - g.c_d * d[0] - g.c_v * (v[0] - speed)
    lateral = outward * g.swing_hip_lateral[k] + steer[1] + g.c_d_lateral * d[1]
    lateral += g.c_v_lateral * v[1]
    if g.swing_hip_per_speed != 0.0 or g.k_speed_integral != 0.0:
        # The stride law: longer steps at higher speed; a walk running ahead reaches further (slows).
        sagittal -= g.swing_hip_per_speed * speed + g.k_speed_integral * integral
    if g.step_width != 0.0:
        # The swing foot half the width out from the hip line: an angle over the leg's length.
        lateral -= outward * 0.5 * g.step_width / leg_length
    if adj is not None:  # the capture point's shift beyond the envelope's
        sagittal, lateral = max(sagittal + adj.sagittal, -adj.max_reach), lateral + adj.lateral
    return sagittal, lateral
