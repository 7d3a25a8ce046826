"""Baselines: a random actor, the hand-coded gait (also the neural-net agent's teacher), and
Stable-Baselines3's DQN, PPO and SAC built from one place."""

from baselines import sb3
from baselines.balanced_gait import BalancedGait, BalancedGaitGains
from baselines.hand_coded_gait import BalanceGains, HandCodedGait
from baselines.random_agent import RandomAgent

__all__ = ["BalanceGains", "BalancedGait", "BalancedGaitGains", "HandCodedGait", "RandomAgent", "sb3"]
