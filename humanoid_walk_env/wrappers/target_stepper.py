"""The base of the discrete-action wrappers: joint targets kept in radians and moved a little every
control step, one agent decision held for ``decision_interval`` control steps.

Gymnasium's ``RepeatAction`` is not reused for the repeat: it returns only the last step's info, and
the walking metrics need the whole repeat (its energy and how many control steps it spanned). Here
``info["control_steps"]`` is that count and ``mechanical_power`` / ``x_velocity`` are means over it, as are
the balance aid's ``assist_power``, ``assist_positive_power``, ``assist_torque`` and ``assist_tilt_torque``
(the mean of ``|(tau_x, tau_y)|``: the norm of the mean torque would hide a torque that changes sign).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np


def check_positive_int(name: str, value: int) -> int:
    """``value`` as an int, or ValueError naming the argument.

    :param name: the argument's name, for the message
    :param value: the value to check
    """
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def check_positive_float(name: str, value: float) -> float:
    """``value`` as a float, or ValueError naming the argument.

    :param name: the argument's name, for the message
    :param value: the value to check
    """
    if not isinstance(value, (int, float, np.floating, np.integer)) or not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def joint_indices(joint_names: Sequence[str], joints: Sequence[str] | None, argument: str) -> np.ndarray:
    """Indices of ``joints`` in ``joint_names`` (all joints when None).

    :param joint_names: the env's joint names in action order
    :param joints: the joint names to select, or None for all
    :param argument: the argument's name, for the message
    """
    if joints is None:
        return np.arange(len(joint_names))
    if isinstance(joints, str) or len(joints) == 0:
        raise ValueError(f"{argument} must be a non-empty sequence of joint names, got {joints!r}")
    unknown = [j for j in joints if j not in joint_names]
    if unknown:
        raise ValueError(f"{argument} has unknown joint names {unknown}; allowed: {list(joint_names)}")
    if len(set(joints)) != len(joints):
        raise ValueError(f"{argument} names a joint twice: {list(joints)}")
    return np.array([joint_names.index(j) for j in joints], dtype=np.int64)


class TargetStepper(gym.Wrapper):
    """Holds the joint targets (radians) and steps the env with them for ``decision_interval`` control
    steps per agent action. Subclasses set ``action_space`` and implement ``_move_targets``.

    :param env: a HumanoidWalkEnv (possibly wrapped) in position control
    :param decision_interval: control steps per agent decision (the findings: 5-10 let Q-learning walk)
    """

    def __init__(self, env: gym.Env, decision_interval: int = 1) -> None:
        super().__init__(env)
        base = env.unwrapped
        for attribute in ("joint_names", "joint_lower", "joint_upper", "target_to_action", "joint_positions"):
            if not hasattr(base, attribute):
                raise ValueError(f"env must be a HumanoidWalkEnv (its unwrapped env lacks {attribute!r})")
        if getattr(base, "control", "position") != "position":
            raise ValueError(f"env must use control='position' (joint targets), got {base.control!r}")
        self.decision_interval = check_positive_int("decision_interval", decision_interval)
        self.joint_names: tuple[str, ...] = tuple(base.joint_names)
        self.joint_lower = np.asarray(base.joint_lower, dtype=np.float64)
        self.joint_upper = np.asarray(base.joint_upper, dtype=np.float64)
        self._base = base
        self.targets = np.clip(np.zeros(len(self.joint_names)), self.joint_lower, self.joint_upper)
        self._last_obs: np.ndarray | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        # The env holds its start pose until the first action: start moving from there.
        self.targets = np.asarray(self._base.joint_positions(), dtype=np.float64).copy()
        self._on_reset(obs)
        info = {**info, "control_steps": 0}
        return self._observation(obs), info

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        if self._last_obs is None:
            raise gym.error.ResetNeeded("call reset() before step()")
        if not self.action_space.contains(np.asarray(action, dtype=self.action_space.dtype)):
            raise ValueError(f"action {action!r} is not in the action space {self.action_space}")
        total_reward = 0.0
        power = 0.0
        x_velocity = 0.0
        assist_power = assist_positive = tilt = tx = ty = tz = 0.0
        n = 0
        obs = self._last_obs
        terminated = truncated = False
        info: dict[str, Any] = {}
        while n < self.decision_interval:
            self._move_targets(action, obs)
            np.clip(self.targets, self.joint_lower, self.joint_upper, out=self.targets)
            env_action = np.clip(self._base.target_to_action(self.targets), -1.0, 1.0).astype(np.float32)
            obs, reward, terminated, truncated, info = self.env.step(env_action)
            self._after_control_step(obs)
            total_reward += float(reward)
            power += float(info.get("mechanical_power", 0.0))
            x_velocity += float(info.get("x_velocity", 0.0))
            torque = info.get("assist_torque")
            if torque is not None:
                tx, ty, tz = tx + torque[0], ty + torque[1], tz + torque[2]
                tilt += math.hypot(torque[0], torque[1])
                assist_power += info["assist_power"]
                assist_positive += info["assist_positive_power"]
            n += 1
            if terminated or truncated:
                break
        info = {**info, "control_steps": n, "mechanical_power": power / n, "x_velocity": x_velocity / n}
        if "assist_torque" in info:
            info["assist_torque"] = (tx / n, ty / n, tz / n)
            info["assist_tilt_torque"] = tilt / n
            info["assist_power"] = assist_power / n
            info["assist_positive_power"] = assist_positive / n
        return self._observation(obs), total_reward, terminated, truncated, info

    # Hooks. ``_last_obs`` is the inner env's latest observation, the controller's input.
    def _on_reset(self, obs: np.ndarray) -> None:
        self._last_obs = obs

    def _after_control_step(self, obs: np.ndarray) -> None:
        self._last_obs = obs

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        return obs

    def _move_targets(self, action: Any, obs: np.ndarray) -> None:
        raise NotImplementedError
