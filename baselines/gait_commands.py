"""Controllers a learner can steer through ``humanoid_walk_env.wrappers.ControllerCommandActions``, and the
env wrapper factory the CLI's YAML files name (``baselines.gait_commands.wrap_gait_commands``).

- :class:`CommandedGait`: the hand-coded gait with a per-decision cadence and stride (open loop: on v0
  it walks only with the aid; it is the stand-in until a balancing controller takes its place).
- ``baselines.BalancedGait`` needs no adapter: it has ``set_command`` (target speed, heading,
  step offsets), ``command_names`` and ``phase``; :func:`wrap_gait_commands` gives it target speeds.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from baselines._joint_space import JointSpace
from baselines._observations import FixedPolicy
from baselines._settings import check_number
from baselines.balanced_gait import BalancedGait
from humanoid_walk_env.gait_pattern import BoundGait, GaitPattern
from humanoid_walk_env.wrappers import ControllerCommandActions, WalkingReward


def _check_command(command: Mapping[str, float], allowed: Sequence[str]) -> dict[str, float]:
    if not isinstance(command, Mapping):
        raise ValueError(f"command must be a mapping name -> value, got {command!r}")
    unknown = [name for name in command if name not in allowed]
    if unknown:
        raise ValueError(f"command has unknown names {unknown}; allowed: {list(allowed)}")
    out = {name: float(value) for name, value in command.items()}
    bad = {name: value for name, value in out.items() if not np.isfinite(value) or value <= 0}
    if bad:
        raise ValueError(f"command values must be finite and > 0, got {bad}")
    return out


class CommandedGait(FixedPolicy):
    """The hand-coded gait (:class:`humanoid_walk_env.gait_pattern.GaitPattern`) with two commands:

    - ``cadence``: the cycle's rate relative to ``cycle_steps`` (1.0: one cycle per ``cycle_steps``);
    - ``stride``: the hip_y swing amplitude relative to the pattern's.

    ``predict``'s state is each env's cycle phase in [0, 1) (a float, since the cadence may change
    mid-cycle), restarted at 0 where ``episode_start``.

    :param env: the env it acts in (position control), or a VecEnv of them
    :param cycle_steps: control steps per cycle at cadence 1.0; None: 1 s of simulated time
    :param pattern: the gait's parameters at stride 1.0
    """

    command_names = ("cadence", "stride")

    def __init__(self, env: gym.Env | VecEnv, cycle_steps: int | None = None, pattern: GaitPattern | None = None):
        self.joints = JointSpace.of(env)
        if cycle_steps is None:
            cycle_steps = round(1.0 / self.joints.dt)
        check_number(cycle_steps, "cycle_steps (control steps)", low=2, integer=True)
        self.cycle_steps = int(cycle_steps)
        self._n_obs = len(self.joints.observation_names)
        self.pattern = pattern if pattern is not None else GaitPattern()
        self._bound: dict[float, BoundGait] = {}
        self.cadence = 1.0
        self.stride = 1.0

    def set_command(self, command: Mapping[str, float]) -> None:
        """:param command: any of ``cadence``, ``stride`` (> 0); the others keep their values"""
        values = _check_command(command, self.command_names)
        self.cadence = values.get("cadence", self.cadence)
        self.stride = values.get("stride", self.stride)

    def phase(self, state: np.ndarray) -> float:
        """The cycle phase of the next step, from the state ``predict`` returned (one env).

        :param state: the phases ``predict`` returned
        """
        return float(np.asarray(state).reshape(-1)[0])

    def _gait(self) -> BoundGait:
        gait = self._bound.get(self.stride)
        if gait is None:
            pattern = dataclasses.replace(self.pattern, hip_amplitude=self.pattern.hip_amplitude * self.stride)
            gait = pattern.bind(self.joints.joint_names, self.joints.joint_lower, self.joints.joint_upper)
            self._bound[self.stride] = gait
        return gait

    def _act_batch(self, batch: np.ndarray, phase: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Normalised position actions and the next phases (``predict``: FixedPolicy; no state: all 0)."""
        gait = self._gait()
        targets = gait.targets(float(phase[0]))[None] if len(phase) == 1 else gait.targets(phase)
        return self.joints.to_action(targets), (phase + self.cadence / self.cycle_steps) % 1.0


#: Commands of :func:`wrap_gait_commands` when none are given (BalancedGait's: the "sustainable" set below).
DEFAULT_COMMANDS = {
    "hand-coded": [
        {"cadence": 1.0, "stride": 1.0},
        {"cadence": 0.8, "stride": 1.0},
        {"cadence": 1.25, "stride": 1.0},
        {"cadence": 1.0, "stride": 0.7},
        {"cadence": 1.0, "stride": 1.3},
    ],
}
#: BalancedGait's first default set, its default speed first then slower and faster ones: the set
#: docs/learners_unaided.md measured the learners with, and the shipped dqn and nn-delayed-q v1 walkers' (their
#: config.yml names it). Two of its four speeds are known falls (1.3 and 1.6 m/s: BalancedGait falls there on
#: every reset), so it is no longer the default; pass it as ``commands`` to reproduce those runs.
WIDE_SPEEDS: list[dict[str, float]] = [{"target_speed": v} for v in (1.0, 0.7, 1.3, 1.6)]


#: Named action sets for BalancedGait (``commands="sustainable"``), each command relative to the controller's own
#: default (its gains' ``default_speed``, step offsets 0), so that command 0 is BalancedGait itself on every ground
#: (1.0 m/s on HumanoidWalk-v1, 0.5 on HumanoidWalkSlippery-v1). Rows: (target speed as a multiple of the default,
#: ``step_offset``, ``step_offset_lateral`` in rad). Chosen from BalancedGait's measured range on training resets 0-2
#: (docs/learners_unaided.md): x1.2 alone walks on some resets and falls on others, x1.2 with the foot reaching
#: further forward (``step_offset`` -0.03) walks full episodes, and reaching forward alone slows the walk.
BALANCED_COMMAND_SETS: dict[str, tuple[tuple[float, float, float], ...]] = {
    "sustainable": (
        (1.0, 0.0, 0.0),
        (1.2, 0.0, 0.0),
        (1.2, -0.03, 0.0),
        (1.0, -0.03, 0.0),
    ),
}


def balanced_commands(controller: Any, name: str) -> list[dict[str, float]]:
    """The named command set of :data:`BALANCED_COMMAND_SETS` for one BalancedGait (its default speed).

    :param controller: a ``BalancedGait`` (its ``gains.default_speed`` is command 0's speed)
    :param name: a key of :data:`BALANCED_COMMAND_SETS`
    """
    if name not in BALANCED_COMMAND_SETS:
        allowed = sorted(BALANCED_COMMAND_SETS)
        raise ValueError(f"commands must be a sequence of mappings or one of {allowed}, got {name!r}")
    speed = float(controller.gains.default_speed)
    return [
        {"target_speed": speed * factor, "step_offset": offset, "step_offset_lateral": lateral}
        for factor, offset, lateral in BALANCED_COMMAND_SETS[name]
    ]


def wrap_gait_commands(env: gym.Env, controller: str = "balanced",
                       commands: Sequence[Mapping[str, float]] | str | None = None, decision_interval: int = 10,
                       initial_command: int = 0, append_command: bool = True, append_phase: bool = False,
                       record_controller: bool = False, controller_kwargs: Mapping[str, Any] | None = None,
                       reward: Mapping[str, Any] | None = None) -> ControllerCommandActions:  # fmt: skip
    """``ControllerCommandActions`` over a controller built here, for an rl-zoo3 ``env_wrapper`` entry.

    :param env: a HumanoidWalk env
    :param controller: ``"balanced"`` (``BalancedGait``, target speed per decision) or ``"hand-coded"``
        (:class:`CommandedGait`, cadence and stride per decision)
    :param commands: the action set, or for ``"balanced"`` a name of :data:`BALANCED_COMMAND_SETS` (commands
        relative to the controller's default speed); default: ``"sustainable"`` for ``"balanced"`` (every
        command walks), :data:`DEFAULT_COMMANDS` for ``"hand-coded"``
    :param decision_interval: control steps per decision
    :param initial_command: the command after a reset
    :param append_command: append the current command to the observation
    :param append_phase: append the controller's cycle phase (``cycle_phase``) to the observation
    :param record_controller: put the controller's observations and actions in ``info`` (imitation)
    :param controller_kwargs: passed to the controller's constructor
    :param reward: :class:`humanoid_walk_env.wrappers.WalkingReward`'s arguments (``target_speed``,
        ``fall_penalty``, ...): that reward per control step, summed over each decision; None: the env's own
    """
    if reward is not None:
        if not isinstance(reward, Mapping):
            raise ValueError(f"reward must be a mapping of WalkingReward's arguments or None, got {reward!r}")
        env = WalkingReward(env, **dict(reward))
    steered = _controller(env, controller, dict(controller_kwargs or {}))
    if commands is None and controller == "balanced":
        commands = "sustainable"  # not WIDE_SPEEDS: two of its speeds are known falls
    if isinstance(commands, str):
        if controller != "balanced":
            raise ValueError(f"commands: named sets are BalancedGait's (controller='balanced'), got {commands!r}")
        commands = balanced_commands(steered, commands)
    commands = DEFAULT_COMMANDS[controller] if commands is None else commands
    return ControllerCommandActions(env, steered, commands, decision_interval=decision_interval,
                                    initial_command=initial_command, append_command=append_command,
                                    append_phase=append_phase, record_controller=record_controller)  # fmt: skip


def _controller(env: gym.Env, controller: str, kwargs: dict[str, Any]) -> Any:
    """The steered controller by name: ``"hand-coded"`` (:class:`CommandedGait`) or ``"balanced"`` (BalancedGait)."""
    if controller == "hand-coded":
        return CommandedGait(env, **kwargs)
    if controller == "balanced":
        return BalancedGait(env, **kwargs)
    raise ValueError(f"controller must be 'balanced' or 'hand-coded', got {controller!r}")
