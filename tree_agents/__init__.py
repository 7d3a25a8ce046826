"""Learning agents of the paper: the partition tree and its Q-learner, and the per-joint nets with delayed Q;
and DAgger, a student that walks with no controller at run time."""

from tree_agents.dagger import DAgger
from tree_agents.nn_delayed_q import NNDelayedQ
from tree_agents.partition_tree import PartitionTree, PartitionTreeRegressor
from tree_agents.tree_q import PartitionTreeQ

__all__ = ["DAgger", "NNDelayedQ", "PartitionTree", "PartitionTreeQ", "PartitionTreeRegressor"]
