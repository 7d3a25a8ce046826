"""The old home of the perturbations, which are now the arena's (``humanoid_walk_env.arenas``): re-exported."""

from humanoid_walk_env.arenas import (
    MAX_SLOPE_DEG,
    FrictionScheduleHook,
    Push,
    PushHook,
    check_friction_schedule,
    check_ground_slope,
    check_pushes,
    ground_height,
    plane_orientation,
    start_lift,
)

__all__ = [
    "MAX_SLOPE_DEG",
    "FrictionScheduleHook",
    "Push",
    "PushHook",
    "check_friction_schedule",
    "check_ground_slope",
    "check_pushes",
    "ground_height",
    "plane_orientation",
    "start_lift",
]
