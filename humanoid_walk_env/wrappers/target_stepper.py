"""The base of the discrete-action wrappers: joint targets kept in radians and moved a little every
control step, one agent decision held for ``decision_interval`` control steps.

Gymnasium's ``RepeatAction`` is not reused for the repeat: it returns only the last step's info, and
the walking metrics need the whole repeat; ``info`` holds its means (``repeat_means.RepeatMeans``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np

from humanoid_walk_env.checks import check_int, check_number
from humanoid_walk_env.wrappers.repeat_means import RepeatMeans


def check_positive_int(name: str, value: int) -> int:
    """An integer >= 1 (``checks.check_int``).

    :param name: the argument's name, for the message
    :param value: the value to check
    """
    return check_int(name, value, 1)


def check_positive_float(name: str, value: float) -> float:
    """A finite number > 0 (``checks.check_number``).

    :param name: the argument's name, for the message
    :param value: the value to check
    """
    return check_number(name, value, 0.0, strict=True)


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
        means = RepeatMeans()
        obs = self._last_obs
        terminated = truncated = False
        info: dict[str, Any] = {}
        while means.n < self.decision_interval:
            self._move_targets(action, obs)
            np.clip(self.targets, self.joint_lower, self.joint_upper, out=self.targets)
            env_action = np.clip(self._base.target_to_action(self.targets), -1.0, 1.0).astype(np.float32)
            obs, reward, terminated, truncated, info = self.env.step(env_action)
            self._after_control_step(obs)
            total_reward += float(reward)
            means.add(info)
            if terminated or truncated:
                break
        return self._observation(obs), total_reward, terminated, truncated, means.info(info)

    # Hooks. ``_last_obs`` is the inner env's latest observation, the controller's input.
    def _on_reset(self, obs: np.ndarray) -> None:
        self._last_obs = obs

    def _after_control_step(self, obs: np.ndarray) -> None:
        self._last_obs = obs

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        return obs

    def _move_targets(self, action: Any, obs: np.ndarray) -> None:
        raise NotImplementedError
