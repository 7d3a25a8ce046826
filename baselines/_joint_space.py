"""The joint facts a policy needs (names, limits, observation names) from an env or a VecEnv."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv


def env_reader(env: gym.Env | VecEnv) -> Callable[[str], Any]:
    """A function that reads an attribute of the env through its wrappers (a VecEnv's first env).

    :raises ValueError: ``env`` is neither a gymnasium Env nor an SB3 VecEnv
    """
    if isinstance(env, VecEnv):
        # get_attr goes through the wrappers (get_wrapper_attr) and works across processes.
        return lambda name: env.get_attr(name, indices=[0])[0]
    if isinstance(env, gym.Env):
        return env.get_wrapper_attr
    raise ValueError(f"env must be a gymnasium Env or an SB3 VecEnv, got {type(env).__name__}")


@dataclass(frozen=True)
class JointSpace:
    """Joint names and limits in action order, observation names, and the control step.

    :param joint_names: joint names in action order
    :param joint_lower: lower limits, radians
    :param joint_upper: upper limits, radians
    :param observation_names: the name of every observation index
    :param dt: seconds per control step
    """

    joint_names: tuple[str, ...]
    joint_lower: np.ndarray
    joint_upper: np.ndarray
    observation_names: tuple[str, ...]
    dt: float

    @classmethod
    def of(cls, env: gym.Env | VecEnv) -> JointSpace:
        """Read the facts from a HumanoidWalkEnv, a wrapper of it, or a VecEnv of them.

        :param env: the env the policy will act in
        """
        read = env_reader(env)
        try:
            return cls(
                joint_names=tuple(read("joint_names")),
                joint_lower=np.asarray(read("joint_lower"), dtype=np.float64),
                joint_upper=np.asarray(read("joint_upper"), dtype=np.float64),
                observation_names=tuple(read("observation_names")),
                dt=float(read("dt")),
            )
        except AttributeError as error:
            raise ValueError(f"env must be a HumanoidWalkEnv (or wrap one): {error}") from error

    def to_action(self, targets: np.ndarray) -> np.ndarray:
        """Normalised position-control actions for joint targets (the env's contract), float32 in [-1, 1].

        :param targets: radians, shape ``(..., n_joints)``
        """
        mid = 0.5 * (self.joint_upper + self.joint_lower)
        half = 0.5 * (self.joint_upper - self.joint_lower)
        return np.clip((targets - mid) / half, -1.0, 1.0).astype(np.float32)
