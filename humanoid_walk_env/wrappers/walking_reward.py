"""WalkingReward: the walking task's reward on any env that reports ``x_velocity`` (a thin adapter).

The reward itself is :class:`humanoid_walk_env.tasks.WalkingTask`'s, in one place: this wrapper feeds it the
step's facts from ``info`` and ``terminated``, so a residual learner on a v1 env (whose own task is v1's frozen
dx/dt) trains on the walking reward. On ``HumanoidWalk-v2`` the env's own task is already the walking task.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym

from humanoid_walk_env.checks import check_number
from humanoid_walk_env.tasks import WalkingTask


def _number(name: str, value: Any) -> float:
    try:
        return check_number(name, value, 0.0)
    except ValueError:
        raise ValueError(f"{name} must be a finite number >= 0.0, got {value!r}") from None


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

    These are ``WalkingTask``'s terms with ``healthy_reward=alive_bonus``, "standing" read as "the episode goes
    on" and "a fall" as "the episode terminates". ``info`` holds ``reward_tracking``, ``reward_alive``,
    ``reward_energy``, ``reward_fall`` and the env's own reward as ``env_reward``.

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
        self.task = WalkingTask(
            target_speed=self.target_speed, speed_weight=self.speed_weight, healthy_reward=self.alive_bonus,
            fall_penalty=self.fall_penalty, energy_weight=self.energy_weight,
        )  # fmt: skip
        if self.energy_weight > 0:
            # m g from the body's links (the env knows its mass); only needed when energy is weighed.
            self.task.bind(_Mass(env))

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        obs, env_reward, terminated, truncated, info = self.env.step(action)
        power = float(info.get("mechanical_power", 0.0)) if self.energy_weight > 0 else 0.0
        reward, (tracking, alive, energy, fall) = self.task.reward_terms(
            float(info["x_velocity"]), not terminated, terminated, power
        )
        info = {
            **info,
            "env_reward": float(env_reward),
            "reward_tracking": tracking,
            "reward_alive": alive,
            "reward_energy": energy,
            "reward_fall": fall,
        }
        return obs, reward, terminated, truncated, info


class _Mass:
    """The wrapped env's ``total_mass``, read through its wrappers (what ``WalkingTask.bind`` needs)."""

    def __init__(self, env: gym.Env) -> None:
        self.total_mass = env.get_wrapper_attr("total_mass")
