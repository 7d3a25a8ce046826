"""BalancedGait's state machine: the rows of its per-env state, standing and the weight shift before the first
step, and when the swing leg lifts, reaches and swaps with the stance leg."""

from __future__ import annotations

from typing import Any

from baselines.kinematics import LEFT

#: The gait's rows of the controller's per-env state (SB3's ``state``): seconds since the gait began (the episode's
#: start, or the ground-sensing law's restart), the stance leg (0 right, 1 left), seconds since the legs last
#: swapped (the current stance's and swing's age; 0 while standing), the swing state (0 lifting, 1 reaching), and
#: the speed error's integral (m; 0 unless ``k_speed_integral`` is set).
GAIT_ROWS = 5
T, STANCE, STATE_TIME, SWING_STATE, SPEED_INTEGRAL = range(GAIT_ROWS)


def walking(g: Any, t: float) -> bool:
    """Whether the gait walks at ``t`` seconds since it began (after standing and the weight shift).

    :param g: the settings (:class:`baselines.gait_gains.BalancedGaitGains`)
    """
    return t >= g.stand_seconds + g.shift_seconds


def weight_shift(g: Any, t: float) -> float:
    """How far the weight has shifted onto the first stance foot (the left) at ``t``: 0 while standing, up to 1."""
    return 0.0 if t < g.stand_seconds else min(1.0, (t - g.stand_seconds) / max(g.shift_seconds, 1e-9))


def stand(s_next) -> None:
    """Before walking: both feet down, the left to stand first (in the next state ``s_next``, in place)."""
    s_next[STANCE] = LEFT
    s_next[STATE_TIME] = 0.0
    s_next[SWING_STATE] = 0.0


def advance(
    g: Any, stance: int, state_time: float, swing_state: float, lift: float, contact: tuple[bool, bool]
) -> tuple[int, float, float, bool]:
    """One control step of the swing: lifting (state 0) until ``lift`` seconds, then reaching (state 1) until the
    swing foot touches or ``max_swing_seconds`` pass; then the legs swap.

    :param g: the settings
    :param stance: the stance leg (0 right, 1 left)
    :param state_time: seconds since the legs last swapped, this step included
    :param swing_state: 0 or 1
    :param lift: this step's length of state 0, s
    :param contact: (right, left) foot contact
    :return: stance, state_time, swing_state after this step, and whether the legs swapped
    """
    if swing_state == 0 and state_time >= lift:
        swing_state = 1
    touched = contact[1 - stance] and swing_state == 1
    if touched or state_time >= g.max_swing_seconds:
        return 1 - stance, 0.0, 0, True
    return stance, state_time, swing_state, False
