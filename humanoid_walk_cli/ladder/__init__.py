"""``humanoid-walk ladder``: one agent evaluated at descending balance-aid levels (``run``: the ladder, its rungs
and the lowest walking level), the command (``command``) and its outputs (``report``: Markdown, CSV, plot).

The ladder's own names (``Ladder``, ``Rung``, ``run_ladder``, ``check_levels``, the level lists) are importable
from here; the command and the report load the training stack or matplotlib, so import them from their
modules."""

from humanoid_walk_cli.ladder.run import (
    DEFAULT_LEVELS,
    QUICK_LEVELS,
    WALKING_STEPS,
    WALKING_VELOCITY,
    Ladder,
    Rung,
    check_levels,
    describe_level,
    first_episodes,
    pooled_ladders,
    run_ladder,
)

__all__ = [
    "DEFAULT_LEVELS",
    "QUICK_LEVELS",
    "WALKING_STEPS",
    "WALKING_VELOCITY",
    "Ladder",
    "Rung",
    "check_levels",
    "describe_level",
    "first_episodes",
    "pooled_ladders",
    "run_ladder",
]
