"""The env wrapper factory the CLI's YAML files name for a residual learner over BalancedGait
(``baselines.residual.wrap_residual``): ``ResidualActions`` over a controller built here, under a
``WalkingReward``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from baselines.balanced_gait import BalancedGait
from humanoid_walk_env.wrappers import ResidualActions, WalkingReward


def wrap_residual(
    env: gym.Env,
    scale: float | list[float] = 0.15,
    smoothing: float = 0.0,
    append_phase: bool = True,
    append_action: bool = False,
    reward: Mapping[str, Any] | None = None,
    controller_kwargs: Mapping[str, Any] | None = None,
) -> gym.Env:
    """``WalkingReward(ResidualActions(env, BalancedGait(env)))``, for an rl-zoo3 ``env_wrapper`` entry.

    :param env: a HumanoidWalk-v1 env made with ``BalancedGait.env_kwargs()`` (``control="pd"``)
    :param scale: the residual's reach per action entry (see :class:`ResidualActions`)
    :param smoothing: low-pass factor of the residual in [0, 1)
    :param append_phase: append BalancedGait's cycle phase to the observation
    :param append_action: append BalancedGait's action to the observation
    :param reward: :class:`WalkingReward`'s arguments (``target_speed``, ``fall_penalty``, ...); None: its
        defaults; ``False`` keeps the env's own reward
    :param controller_kwargs: passed to ``BalancedGait`` (e.g. ``target_speed``)
    """
    if reward is not None and reward is not False and not isinstance(reward, Mapping):
        raise ValueError(f"reward must be a mapping of WalkingReward's arguments, None or False, got {reward!r}")
    controller = BalancedGait(env, **dict(controller_kwargs or {}))
    wrapped: gym.Env = ResidualActions(
        env,
        controller,
        scale=np.asarray(scale, dtype=np.float64) if isinstance(scale, (list, tuple)) else scale,
        smoothing=smoothing,
        append_phase=append_phase,
        append_action=append_action,
    )
    if reward is False:
        return wrapped
    return WalkingReward(wrapped, **dict(reward or {}))
