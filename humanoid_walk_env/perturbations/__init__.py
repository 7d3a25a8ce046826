"""Perturbations of the world for the robustness lab (``docs/robustness.md``): pushes at the centre of mass, a
sloped ground and a ground whose friction changes mid-episode. Each is an env option (``pushes``,
``ground_slope``, ``friction_schedule``) whose default changes nothing; the pushes and the friction change are
substep hooks (``reset()`` at each env reset, ``before_substep()`` before each physics step)."""

from humanoid_walk_env.perturbations.friction_schedule import FrictionScheduleHook, check_friction_schedule
from humanoid_walk_env.perturbations.pushes import Push, PushHook, check_pushes
from humanoid_walk_env.perturbations.slope import (
    MAX_SLOPE_DEG,
    check_ground_slope,
    ground_height,
    plane_orientation,
    start_lift,
)
from humanoid_walk_env.perturbations.world import PerturbationOptions, WorldPerturbations

__all__ = [
    "MAX_SLOPE_DEG",
    "FrictionScheduleHook",
    "PerturbationOptions",
    "Push",
    "PushHook",
    "WorldPerturbations",
    "check_friction_schedule",
    "check_ground_slope",
    "check_pushes",
    "ground_height",
    "plane_orientation",
    "start_lift",
]
