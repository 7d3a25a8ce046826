"""WalkingReward: a reward for walking at a target speed, which does not pay for falling forward.

The env's default reward is dx/dt (the paper's "forward fast"), which pays for a final lunge. A learner that is
to walk *better* than its controller needs a reward that prefers a steady walk at a speed to a fast fall:
speed tracking, an alive term, a fall penalty and an energy cost, each term reported in ``info``.
"""

from __future__ import annotations

import math
from typing import Any, SupportsFloat

import gymnasium as gym


def _number(name: str, value: Any, low: float = 0.0) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < low:
        raise ValueError(f"{name} must be a finite number >= {low}, got {value!r}")
    return float(value)


class WalkingReward(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Replaces the reward with ``tracking + alive - energy - fall`` where, per control step,

    - *tracking* = ``speed_weight * (1 - |v - target_speed| / target_speed)``, v the torso's forward
      velocity (``info["x_velocity"]``): ``speed_weight`` at the target, 0 standing still;
    - *alive* = ``alive_bonus`` while the episode goes on;
    - *energy* = ``energy_weight * mechanical_power / (m g)`` (``info["mechanical_power"]`` in W, divided by
      the body's weight in N, so the term is in m/s, like the tracking error: ``energy_weight`` 1 weighs one
      m/s of cost-of-transport-times-speed like one m/s of speed error);
    - *fall* = ``fall_penalty`` once, on the step the episode terminates (a fall or a physics error; not a
      time limit).

    ``info`` holds ``reward_tracking``, ``reward_alive``, ``reward_energy``, ``reward_fall`` and the env's own
    reward as ``env_reward``.

    :param env: a HumanoidWalkEnv, possibly wrapped (any wrapper that reports ``x_velocity``)
    :param target_speed: forward speed the reward peaks at, m/s (> 0)
    :param speed_weight: weight of the tracking term (>= 0)
    :param alive_bonus: reward per step while the episode goes on (>= 0)
    :param fall_penalty: subtracted once when the episode terminates (>= 0)
    :param energy_weight: weight of the mechanical power per body weight (>= 0)
    """

    def __init__(
        self,
        env: gym.Env,
        target_speed: float = 1.5,
        speed_weight: float = 1.0,
        alive_bonus: float = 0.0,
        fall_penalty: float = 5.0,
        energy_weight: float = 0.0,
    ) -> None:
        gym.utils.RecordConstructorArgs.__init__(
            self, target_speed=target_speed, speed_weight=speed_weight, alive_bonus=alive_bonus,
            fall_penalty=fall_penalty, energy_weight=energy_weight,
        )  # fmt: skip
        super().__init__(env)
        self.target_speed = _number("target_speed", target_speed)
        if self.target_speed <= 0:
            raise ValueError(f"target_speed must be > 0 m/s, got {target_speed!r}")
        self.speed_weight = _number("speed_weight", speed_weight)
        self.alive_bonus = _number("alive_bonus", alive_bonus)
        self.fall_penalty = _number("fall_penalty", fall_penalty)
        self.energy_weight = _number("energy_weight", energy_weight)
        self._weight = 0.0
        if self.energy_weight > 0:
            # m g from the body's links (the env knows its mass); only needed when energy is weighed.
            self._weight = float(env.get_wrapper_attr("total_mass")) * 9.81

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        obs, env_reward, terminated, truncated, info = self.env.step(action)
        v = float(info["x_velocity"])
        tracking = self.speed_weight * (1.0 - abs(v - self.target_speed) / self.target_speed)
        alive = 0.0 if terminated else self.alive_bonus
        energy = 0.0
        if self.energy_weight > 0:
            energy = self.energy_weight * float(info.get("mechanical_power", 0.0)) / self._weight
        fall = self.fall_penalty if terminated else 0.0
        info = {
            **info,
            "env_reward": float(env_reward),
            "reward_tracking": tracking,
            "reward_alive": alive,
            "reward_energy": energy,
            "reward_fall": fall,
        }
        return obs, tracking + alive - energy - fall, terminated, truncated, info
