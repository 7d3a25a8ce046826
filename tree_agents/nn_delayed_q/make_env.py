"""Wrap a HumanoidWalk env for NNDelayedQ (ScaledControllerActions with the hand-coded gait as the
teacher and first controller, the cycle phase appended to the observation), and read back what a
wrapped env brings: its action set, cycle and teacher."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from humanoid_walk_env.wrappers import SAGITTAL_LEG_JOINTS, ControllerCommandActions, ScaledControllerActions
from tree_agents.nn_delayed_q.command_controller import NetCommandController
from tree_agents.nn_delayed_q.controller import NetController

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


def wrap_commands_for_nn_delayed_q(
    env: gym.Env | str,
    controller: str = "balanced",
    commands: Sequence[Mapping[str, float]] | str | None = None,
    decision_interval: int = 10,
    initial_command: int = 0,
    controller_kwargs: Mapping[str, Any] | None = None,
    reward: Mapping[str, Any] | None = None,
    **make_kwargs: Any,
) -> ControllerCommandActions:
    """NNDelayedQ's env with a feedback teacher: ``ControllerCommandActions`` over the teacher (see
    ``baselines.gait_commands.wrap_gait_commands``), its command and cycle phase in the observation.
    The nets imitate the teacher's actions; phase 2 picks its command per decision.

    :param env: a HumanoidWalk env or its registered id
    :param controller: ``"balanced"`` (BalancedGait, target speed) or ``"hand-coded"`` (cadence, stride)
    :param commands: the command set, or a named one (``"sustainable"``); default the controller's
    :param decision_interval: control steps per Q decision
    :param initial_command: the command after a reset, the teacher's own in phase 1
    :param controller_kwargs: passed to the controller's constructor
    :param reward: ``WalkingReward``'s arguments (None: the env's own reward)
    :param make_kwargs: passed to ``gymnasium.make`` when ``env`` is an id
    """
    if isinstance(env, str):
        import humanoid_walk_env  # noqa: F401  (registers the ids)

        env = gym.make(env, **make_kwargs)
    from baselines.gait_commands import wrap_gait_commands  # a lazy import: baselines sits above the env package

    return wrap_gait_commands(
        env,
        controller=controller,
        commands=commands,
        decision_interval=decision_interval,
        initial_command=initial_command,
        append_command=True,
        append_phase=True,
        controller_kwargs=controller_kwargs,
        reward=reward,
    )


def is_commanded_vec_env(env: VecEnv) -> bool:
    """Whether the VecEnv's envs are ControllerCommandActions envs.

    :param env: the VecEnv
    """
    return bool(env.has_attr("commands")) and not bool(env.has_attr("scales"))


def read_command_env(env: VecEnv, joints: Sequence[str] | None = None) -> ScaledEnvSpec:
    """The command set, the cycle and the teacher of the VecEnv's ControllerCommandActions.

    :param env: the VecEnv
    :param joints: the action entries the nets drive, by ``action_names`` (joint names, and in
        ``control="pd"`` also ``<joint>_offset``); default the six sagittal hip, knee and ankle joints,
        with their torque offsets when the env has them (the teacher's balance torques go through them)
    """
    if not env.get_attr("append_phase")[0]:
        raise ValueError("env's ControllerCommandActions must have append_phase=True (the nets and Q-state read it)")
    controller = env.get_attr("controller")[0]
    teacher = controller.teacher if isinstance(controller, NetCommandController) else controller
    action_names = tuple(env.get_attr("action_names")[0])
    if joints is None:
        offsets = tuple(f"{j}_offset" for j in SAGITTAL_LEG_JOINTS if f"{j}_offset" in action_names)
        chosen = (*SAGITTAL_LEG_JOINTS, *offsets)
    else:
        chosen = tuple(joints)
    unknown = [j for j in chosen if j not in action_names]
    if unknown or len(chosen) == 0 or len(set(chosen)) != len(chosen):
        bad = unknown or list(chosen)
        raise ValueError(f"joints has unknown or repeated names {bad}; allowed: {list(action_names)}")
    dt = float(env.get_attr("dt")[0])
    return ScaledEnvSpec(
        teacher=teacher,
        scales=np.array([1.0]),
        joint_names=chosen,
        joint_index=np.array([action_names.index(j) for j in chosen], dtype=np.int64),
        coordinated=True,
        cycle_steps=int(getattr(teacher, "cycle_steps", None) or round(1.0 / dt)),
        observation_names=tuple(env.get_attr("observation_names")[0]),
        commands=tuple(dict(c) for c in env.get_attr("commands")[0]),
        initial_command=int(env.get_attr("initial_command")[0]),
        append_command=bool(env.get_attr("append_command")[0]),
    )


def is_scaled(env: gym.Env) -> bool:
    """Whether a ScaledControllerActions or a ControllerCommandActions is somewhere in the wrapper stack.

    :param env: the env to inspect
    """
    while isinstance(env, gym.Wrapper):
        if isinstance(env, (ScaledControllerActions, ControllerCommandActions)):
            return True
        env = env.env
    return False


@dataclass(frozen=True)
class ScaledEnvSpec:
    """What NNDelayedQ reads from a VecEnv of ScaledControllerActions envs.

    :param teacher: the controller the nets imitate (the wrapper's, or the one behind its nets)
    :param scales: the scales an action picks among
    :param joint_names: the joints the nets drive
    :param joint_index: their action indices
    :param coordinated: one action over all joints' scales
    :param cycle_steps: control steps per gait cycle
    :param observation_names: the wrapped observation's names (the phase last)
    :param commands: the command set of a ControllerCommandActions env, else None
    :param initial_command: its command after a reset (the teacher's default: phase 1's action)
    :param append_command: whether its observation holds the command's values
    """

    teacher: Any
    scales: np.ndarray
    joint_names: tuple[str, ...]
    joint_index: np.ndarray
    coordinated: bool
    cycle_steps: int
    observation_names: tuple[str, ...]
    # A ControllerCommandActions env (the Q-learner picks the teacher's command, not joint scales):
    commands: tuple[dict[str, float], ...] | None = None
    initial_command: int = 0
    append_command: bool = True


def read_scaled_env(
    env: VecEnv,
    joints: Sequence[str] | None = None,
    scales: Sequence[float] | None = None,
    coordinated: bool | None = None,
) -> ScaledEnvSpec:
    """The action set, the cycle and the teacher of the VecEnv's ScaledControllerActions.

    :param env: the VecEnv
    :param joints: if given, must equal the wrapper's
    :param scales: if given, must equal the wrapper's
    :param coordinated: if given, must equal the wrapper's
    """
    try:
        controller = env.get_attr("controller")[0]
        env_scales = np.asarray(env.get_attr("scales")[0], dtype=np.float64)
        env_joints = tuple(env.get_attr("controlled_joints")[0])
    except AttributeError as error:
        raise ValueError(f"env must be wrapped in ScaledControllerActions ({error})") from None
    if not env.get_attr("append_phase")[0]:
        raise ValueError("env's ScaledControllerActions must have append_phase=True (the Q-state bins it)")
    if joints is not None and tuple(joints) != env_joints:
        raise ValueError(f"joints {list(joints)} differ from the env's wrapper's {list(env_joints)}")
    if scales is not None and not np.allclose(np.asarray(scales, dtype=np.float64), env_scales):
        raise ValueError(f"scales {list(scales)} differ from the env's wrapper's {list(env_scales)}")
    env_coordinated = bool(env.get_attr("coordinated")[0])
    if coordinated is not None and bool(coordinated) != env_coordinated:
        raise ValueError(f"coordinated={coordinated} differs from the env's wrapper's {env_coordinated}")
    if not np.any(np.isclose(env_scales, 1.0)):
        raise ValueError(f"scales must contain 1.0 (phase 1 follows the teacher unscaled), got {list(env_scales)}")
    return ScaledEnvSpec(
        teacher=controller.teacher if isinstance(controller, NetController) else controller,
        scales=env_scales,
        joint_names=env_joints,
        joint_index=np.asarray(env.get_attr("joint_index")[0], dtype=np.int64),
        coordinated=env_coordinated,
        cycle_steps=int(env.get_attr("cycle_steps")[0]),
        observation_names=tuple(env.get_attr("observation_names")[0]),
    )
