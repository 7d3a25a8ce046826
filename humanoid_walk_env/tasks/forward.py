"""The forward task of v0 and v1 (frozen): ``dx/dt``, optionally a healthy term, a control cost and a fall penalty.

With its defaults the reward is the paper's "forward fast", the torso's velocity along +x; it pays for a final
lunge, which is why v2 composes the walking task (``walking.py``) instead.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from humanoid_walk_env.checks import check_number
from humanoid_walk_env.tasks.base import Task


class ForwardTask(Task):
    """``reward = forward_reward - ctrl_cost + healthy_reward - fall_penalty``, where

    - *forward_reward* = ``forward_reward_weight * dx / dt`` (m/s);
    - *ctrl_cost* = ``ctrl_cost_weight * sum(action ** 2)``;
    - *healthy_reward* = ``healthy_reward`` for every step with the torso inside ``healthy_z_range``;
    - *fall_penalty* = ``fall_penalty`` once, on the step the torso leaves the range.

    ``info`` holds the four terms under those names.

    :param forward_reward_weight: weight of the forward velocity
    :param ctrl_cost_weight: weight of ``sum(action ** 2)``, >= 0
    :param healthy_reward: reward per step while healthy
    :param fall_penalty: subtracted on the step the torso leaves the range, >= 0
    :param healthy_z_range: torso heights that count as standing, m
    :param terminate_when_unhealthy: end the episode when the humanoid falls
    """

    options = (
        "forward_reward_weight", "ctrl_cost_weight", "healthy_reward", "fall_penalty", "healthy_z_range",
        "terminate_when_unhealthy",
    )  # fmt: skip
    term_names = ("forward_reward", "ctrl_cost", "healthy_reward", "fall_penalty")

    def __init__(
        self,
        forward_reward_weight: float = 1.0,
        ctrl_cost_weight: float = 0.0,
        healthy_reward: float = 0.0,
        fall_penalty: float = 0.0,
        healthy_z_range: Any = (0.8, 2.0),
        terminate_when_unhealthy: bool = True,
    ) -> None:
        self.forward_reward_weight = check_number("forward_reward_weight", forward_reward_weight)
        self.ctrl_cost_weight = check_number("ctrl_cost_weight", ctrl_cost_weight, 0.0)
        self.healthy_reward = check_number("healthy_reward", healthy_reward)
        self.fall_penalty = check_number("fall_penalty", fall_penalty, 0.0)
        super().__init__(healthy_z_range, terminate_when_unhealthy)

    def reset(self, height: float) -> None:
        self._was_healthy = healthy = self.is_healthy(height)
        self.terms = {
            "forward_reward": self.forward_reward_weight * 0.0,
            "ctrl_cost": 0.0,
            "healthy_reward": float(healthy) * self.healthy_reward,
            "fall_penalty": 0.0,
        }

    def control_cost(self, action: np.ndarray) -> float:
        """``ctrl_cost_weight * sum(action ** 2)``."""
        return self.ctrl_cost_weight * float(np.dot(action, action))

    def step(self, action: np.ndarray, x_velocity: float, height: float, power: float) -> tuple[float, bool]:
        healthy = self.is_healthy(height)
        ctrl_cost = self.control_cost(action) if self.ctrl_cost_weight else 0.0
        forward_reward = self.forward_reward_weight * x_velocity
        healthy_reward = float(healthy) * self.healthy_reward
        reward = forward_reward - ctrl_cost + healthy_reward
        # A fall is the step that leaves the healthy range: charged once, even when the episode goes on.
        fall = self.fall_penalty if (self.fall_penalty and self._was_healthy and not healthy) else 0.0
        if fall:
            reward -= fall
        self._was_healthy = healthy
        self.terms = {
            "forward_reward": forward_reward, "ctrl_cost": ctrl_cost, "healthy_reward": healthy_reward,
            "fall_penalty": fall,
        }  # fmt: skip
        return reward, self.terminate_when_unhealthy and not healthy
