"""HandCodedGait: the paper's fixed, hand-made walking cycle, with optional SIMBICON-style balance
feedback; SB3's ``predict`` interface, and the per-phase command the neural-net agent imitates."""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from baselines._joint_space import JointSpace
from baselines._observations import FixedPolicy
from baselines._settings import check_number
from humanoid_walk_env.gait_pattern import GaitPattern


@dataclass(frozen=True)
class BalanceGains:
    """SIMBICON-style feedback gains (Yin, Loken and van de Panne, SIGGRAPH 2007).

    The swing hip's target moves by ``c_d * d + c_v * v`` (d: the head's offset from the feet's
    centroid, the observation's proxy for the centre of mass over the stance foot; v: the torso's
    velocity), sagittally through hip_y and laterally through hip_x; the stance hip also turns the
    torso back toward upright, ``k_torso * pitch + kd_torso * pitch rate``.

    :param c_d: sagittal swing-hip gain on the offset, rad/m
    :param c_v: sagittal swing-hip gain on the velocity, rad/(m/s)
    :param c_d_lateral: lateral swing-hip gain on the offset, rad/m
    :param c_v_lateral: lateral swing-hip gain on the velocity, rad/(m/s)
    :param k_torso: stance-hip gain on the torso's pitch, rad/rad
    :param kd_torso: stance-hip gain on the torso's pitch rate, rad/(rad/s)
    """

    # Measured (1,000 steps, seeds 0-1): with the aid these cost 0.5 m of the open loop's 22 m; without it
    # neither these nor a grid of others kept the body up past about 50 steps (docs/baselines.md).
    c_d: float = 0.5
    c_v: float = 0.2
    c_d_lateral: float = 0.3
    c_v_lateral: float = 0.1
    k_torso: float = 0.5
    kd_torso: float = 0.0


_FEEDBACK_OBS = ("head_forward", "head_lateral", "torso_vx", "torso_vy", "torso_pitch", "torso_wy")
# hip_x axes mirror each other: +y foot placement is +right_hip_x but -left_hip_x.
_SIDES = (("right", 0.0, 1.0), ("left", 0.5, -1.0))


class HandCodedGait(FixedPolicy):
    """A cycle counter drives the sagittal hips, knees and ankles through :class:`GaitPattern`, open
    loop (the left leg half a cycle behind), or with balance feedback.

    ``predict`` takes one observation or a batch (a VecEnv's); ``state`` is the cycle counter of every
    env (control steps since its episode began), reset to 0 where ``episode_start`` is True, so
    ``evaluate_policy`` and ``run_policy`` run it per env. A plain loop that never passes ``state``
    back (``action, _ = gait.predict(obs)``) walks too: the gait then advances a counter of its own,
    one control step per call (it warns once; call ``reset()`` where the episode restarts).
    ``targets_at`` gives the joint command at any
    phase and ``propose`` its change per control step: the teacher of the neural-net agent and a
    controller for ``ScaledControllerActions``.

    :param env: the env it acts in (HumanoidWalkEnv, wrapped or not, or a VecEnv of them) with its
        Box action space in position control
    :param cycle_steps: control steps per walking cycle; None: 1 s of simulated time (60 steps), the
        cycle that walks (the paper used 900)
    :param pattern: the joint trajectory's parameters
    :param balance_feedback: add SIMBICON-style feedback from the observation
    :param gains: the feedback's gains
    """

    _state_dtype = np.int64

    def __init__(
        self,
        env: gym.Env | VecEnv,
        cycle_steps: int | None = None,
        pattern: GaitPattern | None = None,
        balance_feedback: bool = False,
        gains: BalanceGains | None = None,
    ) -> None:
        self.joints = JointSpace.of(env)
        if cycle_steps is None:
            cycle_steps = round(1.0 / self.joints.dt)
        check_number(cycle_steps, "cycle_steps (control steps)", low=2, integer=True)
        self.cycle_steps = int(cycle_steps)
        self.pattern = pattern if pattern is not None else GaitPattern()
        self._gait = self.pattern.bind(self.joints.joint_names, self.joints.joint_lower, self.joints.joint_upper)
        self.balance_feedback = bool(balance_feedback)
        self.gains = gains if gains is not None else BalanceGains()
        names = self.joints.joint_names
        obs_names = self.joints.observation_names
        self._n_obs = len(obs_names)
        if self.balance_feedback:
            missing = [n for n in _FEEDBACK_OBS if n not in obs_names]
            if missing:
                raise ValueError(f"balance_feedback needs observation entries {missing}")
            self._obs_index = {n: obs_names.index(n) for n in _FEEDBACK_OBS}
            self._hip_y = {side: names.index(f"{side}_hip_y") for side, _, _ in _SIDES}
            self._hip_x = {side: names.index(f"{side}_hip_x") for side, _, _ in _SIDES if f"{side}_hip_x" in names}
        # The cycle counter of calls that pass no state (a plain loop); None: start at 0.
        self._own_counter: np.ndarray | None = None
        self._warned_stateless = False

    def reset(self) -> None:
        """Restart the counter that ``predict`` keeps for calls without ``state`` (a new episode)."""
        self._own_counter = None

    # ---------------------------------------------------------------- the teacher's command
    def targets_at(self, phase: float | np.ndarray) -> np.ndarray:
        """The open-loop joint targets at cycle phase(s) in [0, 1): radians, shape ``phase.shape + (n,)``.

        :param phase: fraction of the cycle (taken modulo 1)
        """
        return self._gait.targets(phase)

    def propose(self, observation: np.ndarray, phase: float) -> np.ndarray:
        """The open-loop target change from ``phase`` to the next control step (radians per joint): the
        ``JointController`` protocol of ``ScaledControllerActions``. Start its targets at
        ``targets_at(0.0)``.

        :param observation: the env's observation (unused: the cycle is open loop)
        :param phase: this control step's cycle phase
        """
        return self.targets_at(phase + 1.0 / self.cycle_steps) - self.targets_at(phase)

    # ---------------------------------------------------------------- SB3 policy interface
    # ``predict`` (FixedPolicy): the state is each env's cycle counter; without one, the gait's own counter,
    # advanced by every call without state (0 at the first, and after ``reset()``).
    def _kept_state(self, n: int, episode_start: np.ndarray | None) -> np.ndarray | None:
        # SB3's stateful convention hands the counter back in ``state``; a plain loop does not, and a counter
        # stuck at 0 would hold the first key frame and stand still.
        fresh = self._own_counter is None or self._own_counter.shape != (n,)
        # Warn at the second stateless call: the first may open a stateful loop (state handed back later).
        if episode_start is None and not fresh and not self._warned_stateless:
            warnings.warn(
                "HandCodedGait.predict() got no state: it advances its own cycle counter, one control "
                "step per call; call gait.reset() when the episode restarts, or pass the returned state "
                "back with episode_start (as SB3's evaluate_policy does) to run several envs exactly",
                stacklevel=3,
            )
            self._warned_stateless = True
        return None if fresh else self._own_counter

    def _keep(self, new_states: np.ndarray, episode_start: np.ndarray | None) -> None:
        self._own_counter = new_states.copy()

    def _act_batch(self, batch: np.ndarray, counter: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = batch.shape[0]
        phase = (counter % self.cycle_steps) / self.cycle_steps
        # One env (the common case) takes the pattern's scalar path, twice as fast as the batch one.
        targets = self.targets_at(float(phase[0]))[None] if n == 1 else self.targets_at(phase)
        if self.balance_feedback:
            targets = targets + self.feedback(batch, phase)
        return self.joints.to_action(targets), counter + 1

    # ---------------------------------------------------------------- balance feedback
    def feedback(self, observations: np.ndarray, phase: np.ndarray) -> np.ndarray:
        """The SIMBICON-style target corrections (radians), shape ``(n_envs, n_joints)``.

        :param observations: a batch of observations
        :param phase: each env's cycle phase
        """
        g = self.gains
        o = {name: observations[:, i] for name, i in self._obs_index.items()}
        out = np.zeros((observations.shape[0], len(self.joints.joint_names)))
        for side, lag, lateral_sign in _SIDES:
            # A leg swings while its knee bends: cos(phi) < 0 in the pattern.
            swing = np.cos(2.0 * np.pi * (phase - lag)) < 0.0
            # Body ahead of the feet or moving forward: reach further forward (negative hip_y).
            sagittal = -(g.c_d * o["head_forward"] + g.c_v * o["torso_vx"])
            # Torso leaning back (pitch < 0): flex the stance hip to bring it forward.
            torso = g.k_torso * o["torso_pitch"] + g.kd_torso * o["torso_wy"]
            out[:, self._hip_y[side]] = np.where(swing, sagittal, torso)
            if side in self._hip_x:
                lateral = lateral_sign * (g.c_d_lateral * o["head_lateral"] + g.c_v_lateral * o["torso_vy"])
                out[:, self._hip_x[side]] = np.where(swing, lateral, 0.0)
        return out
