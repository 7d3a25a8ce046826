"""Learning agents of the paper: the partition tree and its Q-learner, and the per-joint nets with delayed Q."""

from tree_agents.nn_delayed_q import NNDelayedQ
from tree_agents.partition_tree import PartitionTree, PartitionTreeRegressor
from tree_agents.tree_q import PartitionTreeQ

__all__ = ["NNDelayedQ", "PartitionTree", "PartitionTreeQ", "PartitionTreeRegressor"]
