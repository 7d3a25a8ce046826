"""What the tree agents share, as SB3 keeps its shared pieces in ``common/``: argument checks,
epsilon-greedy exploration with random tie-breaking, and SB3-keyed log dumping."""

from tree_agents.common.checks import (
    check_fraction,
    check_int,
    check_learning_rate,
    check_positive,
    check_q_init,
    check_q_learning_arguments,
)
from tree_agents.common.exploration import epsilon_greedy_actions, exploration_schedule, greedy_actions
from tree_agents.common.logger import dump_time_logs, record_rollout_logs

__all__ = [
    "check_fraction",
    "check_int",
    "check_learning_rate",
    "check_positive",
    "check_q_init",
    "check_q_learning_arguments",
    "dump_time_logs",
    "epsilon_greedy_actions",
    "exploration_schedule",
    "greedy_actions",
    "record_rollout_logs",
]
