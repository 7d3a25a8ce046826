"""The fixed controllers the learners stand on or learn from (BalancedGait, the hand-coded gait, a random actor)
and Stable-Baselines3's DQN, PPO and SAC built from one place."""

from baselines import sb3
from baselines.balanced_gait import BalancedGait, BalancedGaitGains
from baselines.hand_coded_gait import BalanceGains, HandCodedGait
from baselines.random_agent import RandomAgent

__all__ = ["BalanceGains", "BalancedGait", "BalancedGaitGains", "HandCodedGait", "RandomAgent", "sb3"]
