"""The walking task: walk forward at a speed, stay up, do not fall, spend little energy (v2's task).

A reward in the manner of Gymnasium's MuJoCo ``Humanoid-v5`` (forward progress, a healthy term, costs), made so
that falling forward does not pay: the forward term is speed *tracking*, which equals forward progress up to
the target speed and falls off above it, so a lunge earns no more than walking at the target; and a fall costs
``fall_penalty`` once, more than any lunge earns (a lunge of about 1 s earns at most 60 steps of tracking
beyond what standing earns: 60 with the defaults, so the default charge is 100).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from humanoid_walk_env.checks import check_number
from humanoid_walk_env.tasks.base import Task

GRAVITY = 9.81  # m/s^2, as Simulation sets it


class WalkingTask(Task):
    """``reward = tracking + healthy - energy - fall`` per control step, where

    - *tracking* = ``speed_weight * (1 - |v - target_speed| / target_speed)``, v the torso's forward velocity
      (m/s): ``speed_weight`` at the target, 0 standing still, ``speed_weight * v / target_speed`` below it
      (forward progress); with ``target_speed=None``, ``speed_weight * v`` at any speed;
    - *healthy* = ``healthy_reward`` while the torso is inside ``healthy_z_range``;
    - *energy* = ``energy_weight * mechanical_power / (m g)``: the power in W over the body's weight in N, so the
      term is in m/s like the tracking error (``energy_weight`` 1 weighs one m/s of cost of transport times
      speed like one m/s of speed error);
    - *fall* = ``fall_penalty`` once, on the step the torso leaves the healthy range.

    ``info`` holds ``reward_tracking``, ``reward_healthy``, ``reward_energy`` and ``reward_fall``; the reward is
    their sum with the signs above.

    :param target_speed: forward speed the tracking term peaks at, m/s (> 0), or None for forward progress
    :param speed_weight: weight of the tracking term, >= 0
    :param healthy_reward: reward per step while standing, >= 0
    :param fall_penalty: charged once on the step the torso leaves the range, >= 0
    :param energy_weight: weight of the mechanical power per body weight, >= 0
    :param healthy_z_range: torso heights above the ground that count as standing, m
    :param terminate_when_unhealthy: end the episode on a fall
    """

    options = (
        "target_speed", "speed_weight", "healthy_reward", "fall_penalty", "energy_weight", "healthy_z_range",
        "terminate_when_unhealthy",
    )  # fmt: skip
    term_names = ("reward_tracking", "reward_healthy", "reward_energy", "reward_fall")

    def __init__(
        self,
        target_speed: float | None = 1.0,
        speed_weight: float = 1.0,
        healthy_reward: float = 1.0,
        fall_penalty: float = 100.0,
        energy_weight: float = 0.02,
        healthy_z_range: Any = (0.8, 2.0),
        terminate_when_unhealthy: bool = True,
    ) -> None:
        self.target_speed = None if target_speed is None else check_number("target_speed", target_speed, 0.0, True)
        self.speed_weight = check_number("speed_weight", speed_weight, 0.0)
        self.healthy_reward = check_number("healthy_reward", healthy_reward, 0.0)
        self.fall_penalty = check_number("fall_penalty", fall_penalty, 0.0)
        self.energy_weight = check_number("energy_weight", energy_weight, 0.0)
        super().__init__(healthy_z_range, terminate_when_unhealthy)
        self.needs_power = self.energy_weight > 0
        self._weight = 0.0  # m g (N), from the body (bind)

    def bind(self, env: Any) -> None:
        self._weight = float(env.total_mass) * GRAVITY

    def reward_terms(self, x_velocity: float, healthy: bool, fell: bool, power: float) -> tuple[float, tuple]:
        """The reward and its four terms (tracking, healthy, energy, fall) for one step's facts; the one formula
        of this task (``wrappers.WalkingReward`` calls it too)."""
        if self.target_speed is None:
            tracking = self.speed_weight * x_velocity
        else:
            tracking = self.speed_weight * (1.0 - abs(x_velocity - self.target_speed) / self.target_speed)
        alive = self.healthy_reward if healthy else 0.0
        energy = self.energy_weight * power / self._weight if self.energy_weight > 0 else 0.0
        fall = self.fall_penalty if fell else 0.0
        return tracking + alive - energy - fall, (tracking, alive, energy, fall)

    def reset(self, height: float) -> None:
        self._was_healthy = self.is_healthy(height)
        self.terms = dict.fromkeys(self.term_names, 0.0)

    def step(self, action: np.ndarray, x_velocity: float, height: float, power: float) -> tuple[float, bool]:
        healthy = self.is_healthy(height)
        fell = self._was_healthy and not healthy
        self._was_healthy = healthy
        reward, terms = self.reward_terms(x_velocity, healthy, fell, power)
        self.terms = dict(zip(self.term_names, terms))
        return reward, self.terminate_when_unhealthy and not healthy
