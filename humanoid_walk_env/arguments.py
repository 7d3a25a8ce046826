"""The env constructor's argument checks: each bad argument raises ValueError naming it and what is allowed."""

from __future__ import annotations

import math

from humanoid_walk_env.actuators import CONTROL_MODES
from humanoid_walk_env.body import MODELS
from humanoid_walk_env.checks import check_int, check_number

RENDER_MODES = ("human", "rgb_array")


def check_arguments(
    model, control, ground_friction, foot_friction, frame_skip, physics_hz, forward_reward_weight,
    ctrl_cost_weight, healthy_reward, healthy_z_range, reset_noise_scale, render_mode, width, height,
) -> None:  # fmt: skip
    """Raise ValueError naming the first bad constructor argument and what is allowed."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {sorted(MODELS)}, got {model!r}")
    if control not in CONTROL_MODES:
        raise ValueError(f"control must be one of {list(CONTROL_MODES)}, got {control!r}")
    check_number("ground_friction", ground_friction, 0.0)
    check_number("foot_friction", foot_friction, 0.0)
    check_int("frame_skip", frame_skip, 1)
    check_number("physics_hz", physics_hz, 0.0, strict=True)
    check_number("forward_reward_weight", forward_reward_weight)
    check_number("ctrl_cost_weight", ctrl_cost_weight, 0.0)
    check_number("healthy_reward", healthy_reward)
    try:
        low, high = (float(v) for v in healthy_z_range)
    except (TypeError, ValueError):
        raise ValueError(f"healthy_z_range must be a pair (low, high), got {healthy_z_range!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"healthy_z_range must be finite with low < high, got {healthy_z_range!r}")
    check_number("reset_noise_scale", reset_noise_scale, 0.0)
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None or one of {list(RENDER_MODES)}, got {render_mode!r}")
    check_int("width", width, 1)
    check_int("height", height, 1)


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
