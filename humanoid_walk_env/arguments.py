"""The env constructor's argument checks: each bad argument raises ValueError naming it and what is allowed."""

from __future__ import annotations

import math

import numpy as np

from humanoid_walk_env.actuators import CONTROL_MODES
from humanoid_walk_env.body import MODELS

RENDER_MODES = ("human", "rgb_array")


def is_real(value) -> bool:
    """A real number that is not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


def _is_count(value) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, np.integer))


def check_arguments(
    model, control, ground_friction, foot_friction, frame_skip, physics_hz, forward_reward_weight,
    ctrl_cost_weight, healthy_reward, healthy_z_range, reset_noise_scale, render_mode, width, height,
) -> None:  # fmt: skip
    """Raise ValueError naming the first bad constructor argument and what is allowed."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {sorted(MODELS)}, got {model!r}")
    if control not in CONTROL_MODES:
        raise ValueError(f"control must be one of {list(CONTROL_MODES)}, got {control!r}")
    for name, value in (("ground_friction", ground_friction), ("foot_friction", foot_friction)):
        if not is_real(value) or not math.isfinite(value) or value < 0:
            raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")
    if not _is_count(frame_skip) or frame_skip < 1:
        raise ValueError(f"frame_skip must be an integer >= 1, got {frame_skip!r}")
    if not is_real(physics_hz) or not math.isfinite(physics_hz) or physics_hz <= 0:
        raise ValueError(f"physics_hz must be a finite number > 0, got {physics_hz!r}")
    for name, value in (
        ("forward_reward_weight", forward_reward_weight),
        ("ctrl_cost_weight", ctrl_cost_weight),
        ("healthy_reward", healthy_reward),
    ):
        if not is_real(value) or not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number, got {value!r}")
    if ctrl_cost_weight < 0:
        raise ValueError(f"ctrl_cost_weight must be >= 0, got {ctrl_cost_weight!r}")
    try:
        low, high = (float(v) for v in healthy_z_range)
    except (TypeError, ValueError):
        raise ValueError(f"healthy_z_range must be a pair (low, high), got {healthy_z_range!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"healthy_z_range must be finite with low < high, got {healthy_z_range!r}")
    if not is_real(reset_noise_scale) or not math.isfinite(reset_noise_scale) or reset_noise_scale < 0:
        raise ValueError(f"reset_noise_scale must be a finite number >= 0, got {reset_noise_scale!r}")
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None or one of {list(RENDER_MODES)}, got {render_mode!r}")
    for name, value in (("width", width), ("height", height)):
        if not _is_count(value) or value < 1:
            raise ValueError(f"{name} must be an integer >= 1, got {value!r}")


def check_hooks(substep_hooks) -> list:
    """The extra substep hooks as a list.

    :raises ValueError: not a sequence, or an entry with none of the hook methods
    """
    try:
        hooks = list(substep_hooks)
    except TypeError:
        raise ValueError(f"substep_hooks must be a sequence of hooks, got {substep_hooks!r}") from None
    for hook in hooks:
        if not any(callable(getattr(hook, m, None)) for m in ("reset", "before_substep", "after_substep")):
            raise ValueError(
                f"substep_hooks: {hook!r} has none of reset(env), before_substep(env, k), after_substep(env, k)"
            )
    return hooks
