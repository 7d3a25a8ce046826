"""The paper's second approach: per-joint imitation nets whose commands a delayed Q-learner scales."""

from tree_agents.nn_delayed_q.make_env import PAPER_SCALES, wrap_for_nn_delayed_q
from tree_agents.nn_delayed_q.nn_delayed_q import NNDelayedQ
from tree_agents.nn_delayed_q.policies import NNDelayedQPolicy

__all__ = ["PAPER_SCALES", "NNDelayedQ", "NNDelayedQPolicy", "wrap_for_nn_delayed_q"]
