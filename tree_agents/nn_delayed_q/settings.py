"""NNDelayedQ's action set from its arguments and the plain env it acts on (read, never written): the teacher,
the joints the nets drive, the scales or the commands, the cycle, and the layout of the nets' view (the env's
observation, the held command's values, the cycle phase)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv

from humanoid_walk_env.wrappers import COMMAND_PREFIX, PHASE_NAME, SAGITTAL_LEG_JOINTS
from humanoid_walk_env.wrappers.controller_commands import check_commands

PAPER_SCALES = (0.8, 1.0, 1.2)
#: The named feedback teachers a command action set steers (``baselines.gait_commands``' names).
TEACHER_NAMES = ("balanced", "hand-coded")
ACTION_SETS = ("scales", "commands")


@dataclass(frozen=True)
class Settings:
    """The arguments that pick the action set, checked and merged with an old training wrapper's.

    :param action_set: ``"scales"`` (the paper's) or ``"commands"`` (a feedback teacher's commands)
    :param teacher: a teacher object, or None (built from ``teacher_name``)
    :param teacher_name: a name of ``TEACHER_NAMES`` (commands), or None (the hand-coded gait, or an object)
    :param joints: the joints the nets drive, or None (the default of the action set)
    :param scales: the scales, or None (the paper's)
    :param coordinated: one decision over every joint's scale
    :param decision_interval: control steps a decision is held
    :param commands: the command set (a name, the mappings, or None: the teacher's default)
    :param initial_command: the command after a reset
    :param append_command: the nets' view holds the command's values
    :param cycle_steps: control steps per cycle, or None (the teacher's)
    """

    action_set: str
    teacher: Any
    teacher_name: str | None
    joints: tuple[str, ...] | None
    scales: tuple[float, ...] | None
    coordinated: bool
    decision_interval: int
    commands: Any
    initial_command: int
    append_command: bool
    cycle_steps: int | None


def _teacher_name(teacher: Any) -> str | None:
    """The name a teacher object is rebuilt from on load (None: the hand-coded gait, or not rebuildable)."""
    return {"BalancedGait": "balanced", "CommandedGait": "hand-coded"}.get(type(teacher).__name__)


def merge_settings(
    wrapped: Mapping[str, Any] | None,
    *,
    teacher: Any,
    joints: Sequence[str] | None,
    scales: Sequence[float] | None,
    coordinated: bool | None,
    decision_interval: int | None,
    commands: Any,
    initial_command: int,
) -> Settings:
    """The action set's settings: the arguments, or an old training wrapper's (arguments given must agree).

    :param wrapped: ``make_env.training_settings`` of an old training wrapper, or None
    :param teacher: None, a name of ``TEACHER_NAMES`` (a command action set), or a teacher object
    :param joints: see NNDelayedQ
    :param scales: see NNDelayedQ
    :param coordinated: see NNDelayedQ
    :param decision_interval: see NNDelayedQ
    :param commands: see NNDelayedQ
    :param initial_command: see NNDelayedQ
    """
    if isinstance(teacher, str) and teacher not in TEACHER_NAMES:
        raise ValueError(f"teacher must be one of {TEACHER_NAMES}, a controller or None, got {teacher!r}")
    if decision_interval is not None and (
        isinstance(decision_interval, bool)
        or not isinstance(decision_interval, (int, np.integer))
        or decision_interval < 1
    ):
        raise ValueError(f"decision_interval must be an integer >= 1, got {decision_interval!r}")
    if wrapped is not None:
        kind = "commands" if "commands" in wrapped else "scales"
        if kind == "commands" and (scales is not None or coordinated is not None):
            raise ValueError("scales and coordinated do not apply to a command env (leave them None)")
        for name, given in (("joints", joints), ("scales", scales), ("coordinated", coordinated)):
            theirs = wrapped.get(name)
            if given is None or theirs is None:
                continue
            same = (
                np.allclose(given, theirs)
                if name == "scales"
                else tuple(np.atleast_1d(given)) == tuple(np.atleast_1d(theirs))
            )
            if not same:
                raise ValueError(f"{name}={given!r} differs from the env's wrapper's {theirs!r}")
        obj = wrapped["teacher"]
        return Settings(
            action_set=kind,
            teacher=obj,
            teacher_name=_teacher_name(obj),
            joints=tuple(joints) if joints is not None else wrapped.get("joints"),
            scales=wrapped.get("scales"),
            coordinated=bool(wrapped.get("coordinated", True if kind == "commands" else False)),
            decision_interval=int(wrapped["decision_interval"]),
            commands=wrapped.get("commands"),
            initial_command=int(wrapped.get("initial_command", 0)),
            append_command=bool(wrapped.get("append_command", True)),
            cycle_steps=wrapped.get("cycle_steps"),
        )
    kind = "commands" if commands is not None or isinstance(teacher, str) or _teacher_name(teacher) else "scales"
    if kind == "commands" and (scales is not None or coordinated is not None):
        raise ValueError("scales and coordinated do not apply to a command action set (leave them None)")
    return Settings(
        action_set=kind,
        teacher=None if isinstance(teacher, str) else teacher,
        teacher_name=(teacher if isinstance(teacher, str) else _teacher_name(teacher) or "balanced")
        if kind == "commands"
        else None,
        joints=None if joints is None else tuple(joints),
        scales=None if scales is None else tuple(float(s) for s in scales),
        coordinated=True if kind == "commands" else bool(coordinated),
        decision_interval=int(decision_interval)
        if decision_interval is not None
        else (10 if kind == "commands" else 1),
        commands=commands,
        initial_command=int(initial_command),
        append_command=True,
        cycle_steps=None,
    )


def build_teacher(action_set: str, name: str | None, env: VecEnv, kwargs: Mapping[str, Any] | None) -> Any:
    """The teacher, built from the env it reads its body from (``baselines`` is imported here: it sits above).

    :param action_set: ``"scales"`` or ``"commands"``
    :param name: a name of ``TEACHER_NAMES`` for commands
    :param env: the env (VecEnv)
    :param kwargs: the teacher's constructor arguments
    """
    kwargs = dict(kwargs or {})
    if action_set == "scales":
        from baselines import HandCodedGait

        return HandCodedGait(env, **kwargs)
    if name == "hand-coded":
        from baselines.gait_commands import CommandedGait

        return CommandedGait(env, **kwargs)
    if name == "balanced":
        from baselines import BalancedGait

        return BalancedGait(env, **kwargs)
    raise ValueError(f"teacher must be one of {TEACHER_NAMES} to be rebuilt, got {name!r}: pass teacher=")


@dataclass(frozen=True)
class Layout:
    """What the nets and the Q-learner work with, in the env's terms.

    :param commands: the command set (commands), else None
    :param scales: the scales (commands: ``[1.0]``)
    :param joint_names: the entries the nets drive
    :param joint_index: their action indices
    :param coordinated: one decision head
    :param cycle_steps: control steps per cycle
    :param observation_names: the nets' view: the env's names, ``command_<name>`` (commands), ``cycle_phase``
    :param joint_lower: the env's joint limits (scales), radians
    :param joint_upper: the same, upper
    :param view_space: the view's space
    :param decision_space: the decisions' space
    """

    commands: list[dict[str, float]] | None
    scales: np.ndarray
    joint_names: tuple[str, ...]
    joint_index: np.ndarray
    coordinated: bool
    cycle_steps: int
    observation_names: tuple[str, ...]
    joint_lower: np.ndarray | None
    joint_upper: np.ndarray | None
    view_space: spaces.Box
    decision_space: spaces.Space


def _attr(env: VecEnv, name: str) -> Any:
    return env.get_attr(name, indices=[0])[0]


def read_layout(
    env: VecEnv,
    action_set: str,
    teacher: Any,
    *,
    joints: Sequence[str] | None,
    scales: Sequence[float] | None,
    coordinated: bool,
    commands: Any,
    cycle_steps: int | None,
    append_command: bool,
) -> Layout:
    """The action set's layout over the plain env (ValueError naming a bad argument).

    :param env: the plain env (VecEnv)
    :param action_set: ``"scales"`` or ``"commands"``
    :param teacher: the teacher
    :param joints: the driven joints or entries, or None
    :param scales: the scales, or None
    :param coordinated: one decision over every joint's scale
    :param commands: the command set, a name, or None
    :param cycle_steps: control steps per cycle, or None (the teacher's)
    :param append_command: the view holds the command's values
    """
    obs_names = tuple(_attr(env, "observation_names"))
    box = env.observation_space
    if action_set == "commands":
        if isinstance(commands, str) or commands is None:
            from baselines.gait_commands import DEFAULT_COMMANDS, balanced_commands

            name = "hand-coded" if type(teacher).__name__ == "CommandedGait" else "balanced"
            if isinstance(commands, str):
                if name != "balanced":
                    raise ValueError(f"commands: named sets are BalancedGait's, got {commands!r}")
                commands = balanced_commands(teacher, commands)
            else:
                commands = balanced_commands(teacher, "sustainable") if name == "balanced" else DEFAULT_COMMANDS[name]
        allowed = getattr(teacher, "command_names", None)
        commands = check_commands(commands, None if allowed is None else tuple(allowed))
        action_names = tuple(_attr(env, "action_names"))
        if joints is None:
            offsets = tuple(f"{j}_offset" for j in SAGITTAL_LEG_JOINTS if f"{j}_offset" in action_names)
            chosen = (*SAGITTAL_LEG_JOINTS, *offsets)
        else:
            chosen = tuple(joints)
        unknown = [j for j in chosen if j not in action_names]
        if unknown or len(chosen) == 0 or len(set(chosen)) != len(chosen):
            raise ValueError(
                f"joints has unknown or repeated names {unknown or list(chosen)}; allowed: {list(action_names)}"
            )
        command_names = tuple(commands[0])
        values = np.array([[c[n] for n in command_names] for c in commands], dtype=np.float32)
        names, low, high = obs_names, [box.low], [box.high]
        if append_command:
            names = (*names, *(COMMAND_PREFIX + n for n in command_names))
            low.append(values.min(axis=0))
            high.append(values.max(axis=0))
        dt = float(_attr(env, "dt"))
        return Layout(
            commands=commands,
            scales=np.array([1.0]),
            joint_names=chosen,
            joint_index=np.array([action_names.index(j) for j in chosen], dtype=np.int64),
            coordinated=True,
            cycle_steps=int(getattr(teacher, "cycle_steps", None) or round(1.0 / dt)),
            observation_names=(*names, PHASE_NAME),
            joint_lower=None,
            joint_upper=None,
            view_space=spaces.Box(
                np.concatenate([*low, [0.0]]).astype(np.float32), np.concatenate([*high, [1.0]]).astype(np.float32)
            ),
            decision_space=spaces.Discrete(len(commands)),
        )
    if _attr(env, "control") != "position":
        raise ValueError(f"env must use control='position' for the paper's action set, got {_attr(env, 'control')!r}")
    env_joints = tuple(_attr(env, "joint_names"))
    chosen = SAGITTAL_LEG_JOINTS if joints is None else tuple(joints)
    unknown = [j for j in chosen if j not in env_joints]
    if unknown or len(chosen) == 0 or len(set(chosen)) != len(chosen):
        raise ValueError(f"joints has unknown or repeated names {unknown or list(chosen)}; allowed: {list(env_joints)}")
    scale_values = np.asarray(PAPER_SCALES if scales is None else scales, dtype=np.float64)
    k, n = len(scale_values), len(chosen)
    cycle = int(cycle_steps or getattr(teacher, "cycle_steps", None) or round(1.0 / float(_attr(env, "dt"))))
    return Layout(
        commands=None,
        scales=scale_values,
        joint_names=chosen,
        joint_index=np.array([env_joints.index(j) for j in chosen], dtype=np.int64),
        coordinated=bool(coordinated),
        cycle_steps=cycle,
        observation_names=(*obs_names, PHASE_NAME),
        joint_lower=np.asarray(_attr(env, "joint_lower"), dtype=np.float64),
        joint_upper=np.asarray(_attr(env, "joint_upper"), dtype=np.float64),
        view_space=spaces.Box(np.append(box.low, 0.0).astype(np.float32), np.append(box.high, 1.0).astype(np.float32)),
        decision_space=spaces.Discrete(k**n) if coordinated else spaces.MultiDiscrete([k] * n),
    )
