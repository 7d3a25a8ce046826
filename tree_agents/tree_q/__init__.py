"""PartitionTreeQ: Q-learning over the learned states of a partition tree, as an SB3 algorithm."""

from tree_agents.tree_q.policies import MlpPolicy, TreeQPolicy
from tree_agents.tree_q.presets import PAPER_SETTINGS
from tree_agents.tree_q.table import TreeQTable
from tree_agents.tree_q.tree_q import PartitionTreeQ

__all__ = ["PAPER_SETTINGS", "MlpPolicy", "PartitionTreeQ", "TreeQPolicy", "TreeQTable"]
