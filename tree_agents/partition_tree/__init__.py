"""The partition tree (numpy only, nothing of RL in it): arrays, split search, online regressor."""

from tree_agents.partition_tree.buffers import ExampleBuffers
from tree_agents.partition_tree.regressor import PartitionTreeRegressor
from tree_agents.partition_tree.rule import GrowthRule
from tree_agents.partition_tree.split import CRITERIA, Split, best_split, brute_force_split, node_impurity
from tree_agents.partition_tree.tree import PartitionTree

__all__ = [
    "CRITERIA",
    "ExampleBuffers",
    "GrowthRule",
    "PartitionTree",
    "PartitionTreeRegressor",
    "Split",
    "best_split",
    "brute_force_split",
    "node_impurity",
]
