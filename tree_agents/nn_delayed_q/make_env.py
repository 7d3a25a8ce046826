"""Wrap a HumanoidWalk env for NNDelayedQ: ScaledControllerActions with the hand-coded gait as the
teacher (and first controller), the cycle phase appended to the observation."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from humanoid_walk_env.wrappers import SAGITTAL_LEG_JOINTS, ScaledControllerActions

PAPER_SCALES = (0.8, 1.0, 1.2)


def wrap_for_nn_delayed_q(
    env: gym.Env | str,
    teacher: Any = None,
    joints: Sequence[str] | None = None,
    scales: Sequence[float] | None = None,
    coordinated: bool = False,
    decision_interval: int = 1,
    **make_kwargs: Any,
) -> ScaledControllerActions:
    """
    :param env: a HumanoidWalk env or its registered id
    :param teacher: the controller to imitate; default ``baselines.HandCodedGait(env)``
    :param joints: the joints the nets drive; default the six sagittal hip, knee and ankle joints
    :param scales: the scales an action picks among; default the paper's (0.8, 1.0, 1.2)
    :param coordinated: one Discrete action over all joints' scales
    :param decision_interval: control steps per agent step
    :param make_kwargs: passed to ``gymnasium.make`` when ``env`` is an id
    :return: the wrapped env
    """
    if isinstance(env, str):
        import humanoid_walk_env  # noqa: F401  (registers the ids)

        env = gym.make(env, **make_kwargs)
    if teacher is None:
        from baselines import HandCodedGait  # a lazy import: baselines sits above the env package

        teacher = HandCodedGait(env)
    initial = teacher.targets_at(0.0) if hasattr(teacher, "targets_at") else None
    return ScaledControllerActions(
        env,
        controller=teacher,
        scales=PAPER_SCALES if scales is None else tuple(scales),
        joints=SAGITTAL_LEG_JOINTS if joints is None else tuple(joints),
        coordinated=coordinated,
        initial_targets=None if initial is None else np.asarray(initial, dtype=np.float64),
        decision_interval=decision_interval,
        append_phase=True,
    )
