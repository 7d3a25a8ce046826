"""Arenas: the ground and what the world does to the body, in dm_control's manner (body, arena, task).

- :class:`Arena`: a fixed ground (friction, slope) and fixed perturbations (a friction schedule, pushes), the
  same every episode; the options ``ground_friction``, ``ground_slope``, ``friction_schedule`` and ``pushes``.
- :class:`RandomArena` (``arena="random"``): a new ground (friction, slope, maybe ice) and new pushes every
  episode, drawn from the env's generator at ``reset(seed=...)`` (``HumanoidWalkPerturbed-v2``).
- ``pushes.py``, ``friction_schedule.py``, ``slope.py``: each perturbation's checks and substep hook.

An env id composes one arena with a body and a task (``walk_env.py``).
"""

from humanoid_walk_env.arenas.arena import Arena, ArenaInWorld
from humanoid_walk_env.arenas.friction_schedule import FrictionScheduleHook, check_friction_schedule
from humanoid_walk_env.arenas.pushes import Push, PushHook, check_pushes
from humanoid_walk_env.arenas.random_arena import RandomArena, RandomArenaInWorld
from humanoid_walk_env.arenas.slope import (
    MAX_SLOPE_DEG,
    check_ground_slope,
    ground_height,
    plane_orientation,
    start_lift,
)

__all__ = [
    "MAX_SLOPE_DEG",
    "Arena",
    "ArenaInWorld",
    "FrictionScheduleHook",
    "Push",
    "PushHook",
    "RandomArena",
    "RandomArenaInWorld",
    "check_friction_schedule",
    "check_ground_slope",
    "check_pushes",
    "ground_height",
    "plane_orientation",
    "start_lift",
]
