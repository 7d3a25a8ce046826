"""ResidualActions: ``Box(-1, 1, (act_dim,))``, the env action is a controller's action plus ``scale`` times a
learned correction (a residual policy, as in Johannink et al. 2019 and Silver et al. 2018).

A learner over a balance layer that may do more than choose the controller's command: it corrects every joint
at every control step, while the controller (e.g. ``baselines.BalancedGait``) keeps the body upright. With the
residual at 0 the env sees exactly the controller's actions, so a learner starts from the controller's walk and
"learned nothing" has a precise meaning: it ends where residual 0 stands. The env package never imports
``baselines``: the controller is passed in, as ``ControllerCommandActions`` takes one.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from humanoid_walk_env.wrappers.controller_commands import PolicyController, controller_phase
from humanoid_walk_env.wrappers.scaled_controller_actions import PHASE_NAME

#: Name prefix of the appended controller-action entries of the observation.
CONTROLLER_ACTION_PREFIX = "controller_action_"


#: A controller the residual is added to: SB3's ``predict`` with a recurrent state.
ResidualController = PolicyController


def check_scale(scale: Any, n: int, name: str = "scale") -> np.ndarray:
    """``scale`` as a float32 array of ``n`` entries, each finite and in [0, 2], or ValueError naming ``name``.

    :param scale: one number for every action entry, or ``n`` numbers
    :param n: the action's size
    :param name: the argument's name in the error
    """
    if isinstance(scale, bool):
        raise ValueError(f"{name} must be a number in [0, 2] or {n} of them, got {scale!r}")
    try:
        values = np.asarray(scale, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number in [0, 2] or {n} of them, got {scale!r}") from None
    if values.ndim == 0:
        values = np.full(n, float(values))
    if values.shape != (n,) or not np.all(np.isfinite(values)) or np.any(values < 0) or np.any(values > 2):
        raise ValueError(f"{name} must be a number in [0, 2] or {n} of them, got {scale!r}")
    return values.astype(np.float32)


class ResidualActions(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """The action is a residual ``r`` in [-1, 1]^act_dim; the env gets
    ``clip(controller_action + scale * r', low, high)`` with ``r' = smoothing * r'_prev + (1 - smoothing) * r``.

    The controller acts on the env's own observation (without the entries this wrapper appends) and its
    recurrent state is carried between steps and restarted at reset. Its action for the next step is computed
    when the observation is made, so the observation can hold it: with ``append_phase`` the observation ends
    with the controller's cycle phase (``cycle_phase``; the controller needs ``phase(state)``), then, with
    ``append_action``, with the controller's action (``controller_action_<i>``). A policy that reads the phase
    can learn a correction that differs between stance and swing.

    ``info`` adds ``controller_action`` (what the controller asked for), ``residual`` (the smoothed residual
    before scaling) and ``residual_magnitude`` (mean |scale * r'|, in the env's normalised action units).
    ``scale`` can be changed during training (a schedule): ``set_scale`` reaches through wrappers and
    ``VecEnv.env_method("set_scale", s)``.

    :param env: a HumanoidWalkEnv (possibly wrapped) with a Box action space, in the control mode the
        controller acts in (``control="pd"`` for BalancedGait)
    :param controller: see :class:`ResidualController`
    :param scale: how far the residual may move each action entry, in the env's normalised units: one number
        or one per entry, in [0, 2] (0: the controller alone)
    :param smoothing: low-pass factor of the residual in [0, 1) (0: none); damps step-to-step chatter
    :param append_phase: append the controller's cycle phase to the observation
    :param append_action: append the controller's action to the observation
    """

    def __init__(
        self,
        env: gym.Env,
        controller: ResidualController,
        scale: float | np.ndarray = 0.15,
        smoothing: float = 0.0,
        append_phase: bool = True,
        append_action: bool = False,
    ) -> None:
        gym.utils.RecordConstructorArgs.__init__(
            self, controller=controller, scale=scale, smoothing=smoothing, append_phase=append_phase,
            append_action=append_action,
        )  # fmt: skip
        super().__init__(env)
        if not isinstance(env.action_space, spaces.Box):
            raise ValueError(f"env must have a Box action space, got {env.action_space}")
        if not callable(getattr(controller, "predict", None)):
            raise ValueError(f"controller must have predict() (see ResidualController), got {controller!r}")
        self.controller = controller
        self._low = env.action_space.low.astype(np.float32)
        self._high = env.action_space.high.astype(np.float32)
        n = int(np.prod(env.action_space.shape))
        self.scale = check_scale(scale, n)
        if isinstance(smoothing, bool) or not isinstance(smoothing, (int, float)) or not 0.0 <= smoothing < 1.0:
            raise ValueError(f"smoothing must be a number in [0, 1), got {smoothing!r}")
        self.smoothing = float(smoothing)
        self.append_phase = bool(append_phase)
        self.append_action = bool(append_action)
        if self.append_phase and not callable(getattr(controller, "phase", None)):
            raise ValueError(f"append_phase needs a controller with phase(state), got {controller!r}")
        self.action_space = spaces.Box(-1.0, 1.0, shape=env.action_space.shape, dtype=np.float32)

        names = tuple(env.get_wrapper_attr("observation_names"))
        low, high = [env.observation_space.low], [env.observation_space.high]
        if self.append_phase:
            names = (*names, PHASE_NAME)
            low.append(np.zeros(1))
            high.append(np.ones(1))
        if self.append_action:
            names = (*names, *(f"{CONTROLLER_ACTION_PREFIX}{i}" for i in range(n)))
            low.append(self._low.reshape(-1))
            high.append(self._high.reshape(-1))
        self.observation_names = names
        self.observation_space = spaces.Box(
            np.concatenate(low).astype(np.float32), np.concatenate(high).astype(np.float32), dtype=np.float32
        )
        self._state: Any = None
        self._next_state: Any = None
        self._controller_action: np.ndarray | None = None
        self._residual = np.zeros(env.action_space.shape, dtype=np.float32)

    def set_scale(self, scale: float | np.ndarray) -> None:
        """Change the residual's scale from the next step on (a schedule calls this).

        :param scale: one number or one per action entry, in [0, 2]
        """
        self.scale = check_scale(scale, self.scale.size)

    @property
    def phase(self) -> float:
        """The controller's cycle phase at the next control step (needs its ``phase(state)``)."""
        return controller_phase(self.controller, self._next_state)

    def _plan(self, obs: np.ndarray, episode_start: bool) -> np.ndarray:
        # The controller's action for the coming step, from the env's own observation.
        action, self._next_state = self.controller.predict(
            obs, state=self._state, episode_start=np.array([episode_start]), deterministic=True
        )
        self._controller_action = np.asarray(action, dtype=np.float32).reshape(self._low.shape)
        parts = [obs]
        if self.append_phase:
            parts.append(np.array([self.phase], dtype=np.float32))
        if self.append_action:
            parts.append(self._controller_action.reshape(-1))
        return np.concatenate(parts).astype(np.float32) if len(parts) > 1 else obs

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        self._state = None
        self._residual = np.zeros_like(self._residual)
        return self._plan(obs, episode_start=True), info

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        if self._controller_action is None:
            raise gym.error.ResetNeeded("call reset() before step()")
        residual = np.asarray(action, dtype=np.float32).reshape(self._low.shape)
        if not np.all(np.isfinite(residual)):
            raise ValueError(f"action must be finite, got {action!r}")
        residual = np.clip(residual, -1.0, 1.0)
        if self.smoothing > 0.0:
            residual = (self.smoothing * self._residual + (1.0 - self.smoothing) * residual).astype(np.float32)
        self._residual = residual
        correction = self.scale.reshape(self._low.shape) * residual
        env_action = np.clip(self._controller_action + correction, self._low, self._high)
        controller_action = self._controller_action
        self._state = self._next_state
        obs, reward, terminated, truncated, info = self.env.step(env_action)
        info = {
            **info,
            "controller_action": controller_action,
            "residual": residual,
            "residual_magnitude": float(np.mean(np.abs(correction))),
        }
        return self._plan(obs, episode_start=False), reward, terminated, truncated, info
