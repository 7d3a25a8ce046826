"""NNDelayedQ's old training wrappers (ScaledControllerActions with the hand-coded gait, ControllerCommandActions
with a feedback teacher), still built here for code that drives such a wrapper itself, and read back for their
settings: NNDelayedQ itself acts on the env beneath (``plain_env``) and never writes into a wrapper."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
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


def _action_wrapper(env: gym.Env) -> ScaledControllerActions | ControllerCommandActions | None:
    """The outermost ScaledControllerActions or ControllerCommandActions of ``env``'s stack, else None.

    :param env: the env to inspect
    """
    while isinstance(env, gym.Wrapper):
        if isinstance(env, (ScaledControllerActions, ControllerCommandActions)):
            return env
        env = env.env
    return None


def training_settings(wrapper: ScaledControllerActions | ControllerCommandActions) -> dict[str, Any]:
    """The settings a wrapper built by ``wrap_for_nn_delayed_q`` or ``wrap_commands_for_nn_delayed_q`` describes,
    as NNDelayedQ's arguments (read, never written: the agent builds its own training env from them).

    :param wrapper: the wrapper
    """
    if isinstance(wrapper, ControllerCommandActions):
        controller = wrapper.controller
        return {
            "teacher": controller.teacher if isinstance(controller, NetCommandController) else controller,
            "commands": [dict(c) for c in wrapper.commands],
            "initial_command": wrapper.initial_command,
            "append_command": wrapper.append_command,
            "decision_interval": wrapper.decision_interval,
        }
    controller = wrapper.controller
    return {
        "teacher": controller.teacher if isinstance(controller, NetController) else controller,
        "joints": tuple(wrapper.controlled_joints),
        "scales": tuple(float(s) for s in wrapper.scales),
        "coordinated": wrapper.coordinated,
        "decision_interval": wrapper.decision_interval,
        "cycle_steps": wrapper.cycle_steps,
    }


def plain_env(env: Any) -> tuple[Any, dict[str, Any] | None]:
    """The env NNDelayedQ acts on and its training settings: a plain env is itself (no settings); an env whose
    outermost action wrapper is NNDelayedQ's old training wrapper (``wrap_for_nn_delayed_q``,
    ``wrap_commands_for_nn_delayed_q``) gives the env beneath that wrapper and the wrapper's settings. A
    DummyVecEnv of such envs gives a DummyVecEnv of the envs beneath.

    :param env: an env id, a gymnasium env or a VecEnv (or None)
    """
    from stable_baselines3.common.vec_env import DummyVecEnv

    if env is None or isinstance(env, str):
        return env, None
    if isinstance(env, gym.Env):
        wrapper = _action_wrapper(env)
        if wrapper is None:
            return env, None
        if wrapper is not env:
            raise ValueError(
                f"env has wrappers above its {type(wrapper).__name__}: pass the plain env and the wrapper's "
                "settings as NNDelayedQ's arguments"
            )
        return wrapper.env, training_settings(wrapper)
    if isinstance(env, DummyVecEnv):
        wrappers = [_action_wrapper(e) for e in env.envs]
        if all(w is None for w in wrappers):
            return env, None
        if any(w is None or w is not e for w, e in zip(wrappers, env.envs)):
            raise ValueError("env's envs must all be plain, or all NNDelayedQ training wrappers at the top")
        inner = [w.env for w in wrappers if w is not None]
        return DummyVecEnv([lambda e=e: e for e in inner]), training_settings(wrappers[0])  # type: ignore[misc]
    if isinstance(env, VecEnv) and (env.has_attr("scales") or env.has_attr("commands")):
        raise ValueError(
            "env: NNDelayedQ takes the plain envs (a VecEnv of its old training wrappers only as a DummyVecEnv)"
        )
    return env, None
