"""ControllerCommandActions: ``Discrete(K)``, action k gives a walking controller its command k (a target
speed, a step length, a cadence...) and the controller's own feedback then drives every joint.

This is the action set of a learner standing on a balance layer: it chooses *what the controller does
next*, while the controller (e.g. ``baselines.BalancedGait``) keeps the body upright. The env package
never imports ``baselines``: the controller is passed in, as ``ScaledControllerActions`` takes a
``JointController``. Any control mode works, since the controller's actions go to the env unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Protocol, SupportsFloat, runtime_checkable

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from humanoid_walk_env.wrappers.repeat_means import RepeatMeans
from humanoid_walk_env.wrappers.scaled_controller_actions import PHASE_NAME
from humanoid_walk_env.wrappers.target_stepper import check_positive_int

#: Name prefix of the appended command entries of the observation.
COMMAND_PREFIX = "command_"


@runtime_checkable
class PolicyController(Protocol):
    """A controller that acts like an SB3 policy: ``predict`` with a recurrent state of its own."""

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, Any]:
        """The env action for an observation; ``state`` is the controller's own (e.g. a cycle counter)."""
        ...


@runtime_checkable
class CommandedController(PolicyController, Protocol):
    """A controller a learner can steer: SB3's ``predict`` plus ``set_command``."""

    def set_command(self, command: Mapping[str, float]) -> None:
        """Take ``command`` (name -> value) from the next control step on, without a restart."""
        ...


def controller_phase(controller: Any, state: Any) -> float:
    """The controller's cycle phase in [0, 1) for its ``state`` (0.0 before its first step).

    :param controller: a controller with ``phase(state) -> float``
    :param state: the state its last ``predict`` returned, or None
    """
    return 0.0 if state is None else float(controller.phase(state)) % 1.0


def check_commands(commands: Sequence[Mapping[str, float]], allowed: Sequence[str] | None) -> list[dict[str, float]]:
    """The commands as dicts of floats, or ValueError naming ``commands``.

    :param commands: K mappings name -> value, all with the same names
    :param allowed: the names the controller accepts (its ``command_names``), or None for any
    """
    if isinstance(commands, (str, Mapping)) or not isinstance(commands, Sequence) or len(commands) == 0:
        raise ValueError(f"commands must be a non-empty sequence of mappings name -> value, got {commands!r}")
    out: list[dict[str, float]] = []
    for k, command in enumerate(commands):
        if not isinstance(command, Mapping) or len(command) == 0:
            raise ValueError(f"commands[{k}] must be a non-empty mapping name -> value, got {command!r}")
        if out and set(command) != set(out[0]):
            raise ValueError(f"commands[{k}] has the names {sorted(command)}, commands[0] has {sorted(out[0])}")
        if allowed is not None:
            unknown = [name for name in command if name not in allowed]
            if unknown:
                raise ValueError(f"commands[{k}] has unknown names {unknown}; the controller takes {list(allowed)}")
        values: dict[str, float] = {}
        for name, value in command.items():
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
                raise ValueError(f"commands[{k}][{name!r}] must be a finite number, got {value!r}")
            if not math.isfinite(float(value)):
                raise ValueError(f"commands[{k}][{name!r}] must be a finite number, got {value!r}")
            values[str(name)] = float(value)
        out.append(values)
    return out


class ControllerCommandActions(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """``Discrete(len(commands))``: action k calls ``controller.set_command(commands[k])``, then the
    controller's ``predict`` drives the env for ``decision_interval`` control steps (fewer if the
    episode ends). The controller's recurrent state is carried between steps and restarted at reset.

    The reward is the sum over the repeat; ``info["control_steps"]`` counts its control steps,
    ``mechanical_power`` and ``x_velocity`` are its means (as in ``TargetStepper``), and
    ``info["command"]`` is the action taken. With ``append_command`` the observation ends with the
    current command's values, named ``command_<name>`` in ``observation_names`` (a tree can split on
    them; before the first action they hold ``commands[initial_command]``). With ``append_phase`` it
    then ends with the controller's cycle phase, ``cycle_phase`` (the controller must have
    ``phase(state)``): the paper's discrete state bins it.

    With ``record_controller`` every step's info also holds what the controller did at each of its
    control steps: ``controller_observations`` (the wrapped observation it acted on, shape
    (control_steps, obs_dim)) and ``controller_actions`` (its env action, (control_steps, act_dim)),
    the examples an imitation learner trains on.

    :param env: a HumanoidWalkEnv (possibly wrapped), in the control mode the controller acts in
    :param controller: see :class:`CommandedController`; its ``command_names``, if it has them, are
        checked against the commands
    :param commands: K mappings name -> value, all with the same names, e.g.
        ``[{"target_speed": 0.8}, {"target_speed": 1.0}, {"target_speed": 1.2}]``
    :param decision_interval: control steps per agent decision
    :param initial_command: index of the command the controller walks with after a reset, until the
        first action
    :param append_command: append the current command's values to the observation
    :param append_phase: append the controller's cycle phase (``cycle_phase``) to the observation
    :param record_controller: put the controller's observations and actions of the repeat in ``info``
    """

    def __init__(
        self,
        env: gym.Env,
        controller: CommandedController,
        commands: Sequence[Mapping[str, float]],
        decision_interval: int = 10,
        initial_command: int = 0,
        append_command: bool = True,
        append_phase: bool = False,
        record_controller: bool = False,
    ) -> None:
        # Recorded so that gymnasium can re-create the wrapped env from its spec (check_env does).
        gym.utils.RecordConstructorArgs.__init__(
            self, controller=controller, commands=commands, decision_interval=decision_interval,
            initial_command=initial_command, append_command=append_command, append_phase=append_phase,
            record_controller=record_controller,
        )  # fmt: skip
        super().__init__(env)
        for method in ("predict", "set_command"):
            if not callable(getattr(controller, method, None)):
                raise ValueError(f"controller must have {method}() (see CommandedController), got {controller!r}")
        self.controller = controller
        allowed = getattr(controller, "command_names", None)
        self.commands = check_commands(commands, None if allowed is None else tuple(allowed))
        self.command_names: tuple[str, ...] = tuple(self.commands[0])
        self.decision_interval = check_positive_int("decision_interval", decision_interval)
        if (
            isinstance(initial_command, bool)
            or not isinstance(initial_command, (int, np.integer))
            or not 0 <= initial_command < len(self.commands)
        ):
            raise ValueError(f"initial_command must be an index in [0, {len(self.commands)}), got {initial_command!r}")
        self.initial_command = int(initial_command)
        self.append_command = bool(append_command)
        self.append_phase = bool(append_phase)
        if self.append_phase and not callable(getattr(controller, "phase", None)):
            raise ValueError(f"append_phase needs a controller with phase(state), got {controller!r}")
        self.record_controller = bool(record_controller)
        self.action_space = spaces.Discrete(len(self.commands))
        self._command_values = np.array([[c[n] for n in self.command_names] for c in self.commands], dtype=np.float32)

        names = tuple(env.get_wrapper_attr("observation_names"))
        low, high = [env.observation_space.low], [env.observation_space.high]
        if self.append_command:
            names = (*names, *(COMMAND_PREFIX + n for n in self.command_names))
            low.append(self._command_values.min(axis=0))
            high.append(self._command_values.max(axis=0))
        if self.append_phase:
            names = (*names, PHASE_NAME)
            low.append(np.zeros(1))
            high.append(np.ones(1))
        self.observation_names = names
        self.observation_space = spaces.Box(
            np.concatenate(low).astype(np.float32), np.concatenate(high).astype(np.float32), dtype=np.float32
        )
        self.command = self.initial_command
        self._controller_state: Any = None
        self._episode_start = np.ones(1, dtype=bool)
        self._last_obs: np.ndarray | None = None

    @property
    def phase(self) -> float:
        """The controller's cycle phase at the next control step (needs its ``phase(state)``)."""
        return controller_phase(self.controller, self._controller_state)

    def _observation(self, obs: np.ndarray) -> np.ndarray:
        parts = [obs]
        if self.append_command:
            parts.append(self._command_values[self.command])
        if self.append_phase:
            parts.append(np.array([self.phase], dtype=np.float32))
        return np.concatenate(parts).astype(np.float32) if len(parts) > 1 else obs

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        self.command = self.initial_command
        self.controller.set_command(self.commands[self.command])
        self._controller_state = None
        self._episode_start = np.ones(1, dtype=bool)
        self._last_obs = obs
        return self._observation(obs), {**info, "control_steps": 0, "command": self.command}

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        if self._last_obs is None:
            raise gym.error.ResetNeeded("call reset() before step()")
        if not self.action_space.contains(np.asarray(action, dtype=self.action_space.dtype)):
            raise ValueError(f"action {action!r} is not in the action space {self.action_space}")
        self.command = int(action)
        self.controller.set_command(self.commands[self.command])
        total_reward = 0.0
        means = RepeatMeans()
        obs = self._last_obs
        terminated = truncated = False
        info: dict[str, Any] = {}
        seen: list[np.ndarray] = []
        done: list[np.ndarray] = []
        while means.n < self.decision_interval:
            if self.record_controller:
                seen.append(self._observation(obs))
            env_action, self._controller_state = self.controller.predict(
                obs, state=self._controller_state, episode_start=self._episode_start, deterministic=True
            )
            self._episode_start = np.zeros(1, dtype=bool)
            if self.record_controller:
                done.append(np.asarray(env_action, dtype=np.float32))
            obs, reward, terminated, truncated, info = self.env.step(env_action)
            total_reward += float(reward)
            means.add(info)
            if terminated or truncated:
                break
        self._last_obs = obs
        # Means over the repeat (the aid's torque and power included), not the last control step's figures.
        info = {**means.info(info), "command": self.command}
        if self.record_controller:
            info["controller_observations"] = np.stack(seen)
            info["controller_actions"] = np.stack(done)
        return self._observation(obs), total_reward, terminated, truncated, info
