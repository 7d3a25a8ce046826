"""How NNDelayedQ acts on a plain HumanoidWalk env: the env's own joint action, every control step, from the
nets, the teacher's part and the Q decision held between decisions. Nothing here is written into an env.

What the nets and the Q-state read that the observation does not hold travels in a recurrent state, SB3-style
(one row per env, restarted where ``episode_start``):

- the paper's action set (``ScaledActing``, ``ScaledControllerActions``' logic): the joint targets in radians,
  the control steps since the reset (the cycle clock: phase = steps % cycle / cycle, a clock given by hand, not
  sensed) and the held decision (each joint's scale index);
- a feedback teacher's commands (``CommandActing``, ``ControllerCommandActions``' logic): the teacher's own state
  (BalancedGait's state machine, whose stance and time in swing give the phase: also given by hand, the
  teacher's clock), the control steps since the reset and the held command.

Both give the nets' and the Q-learner's view of a step as ``observation(obs, state)``: the env's observation,
then (commands) the held command's values, then the cycle phase, the layout the nets were trained on.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from humanoid_walk_env.wrappers.controller_commands import controller_phase
from tree_agents.nn_delayed_q.command_controller import CommandFeatures
from tree_agents.nn_delayed_q.controller import FeatureReader, NetController
from tree_agents.nn_delayed_q.nets import JointNets

State = tuple[np.ndarray, ...]


@dataclass
class Step:
    """One control step of every env.

    :param actions: the env actions, shape (n_envs, act_dim)
    :param state: the recurrent state after the step
    :param seen: what the nets and the Q-state read at this step (``observation``), shape (n_envs, obs_dim + k)
    :param teacher: the teacher's own output at this step: its step proposal (radians, every joint) for the
        paper's action set, its env action for a feedback teacher, shape (n_envs, n)
    """

    actions: np.ndarray
    state: State
    seen: np.ndarray
    teacher: np.ndarray


def _as_batch(observation: np.ndarray) -> tuple[np.ndarray, bool]:
    obs = np.asarray(observation, dtype=np.float32)
    return (obs[None, :], True) if obs.ndim == 1 else (obs, False)


def _restart(state: State, initial: State, episode_start: np.ndarray | None) -> State:
    """``state`` with the rows where an episode starts set back to ``initial``'s."""
    if episode_start is None:
        return state
    start = np.asarray(episode_start, dtype=bool).reshape(-1)
    if not start.any():
        return state
    out = tuple(np.array(s, copy=True) for s in state)
    for s, s0 in zip(out, initial):
        s[start] = s0[start]
    return out


class ScaledActing:
    """The paper's action set: the teacher (the hand-coded gait) proposes each joint's step, the nets replace it
    for the joints they drive, the decision scales it (0.8 / 1.0 / 1.2), the targets add it up.

    :param teacher: ``propose(obs, phase)`` and ``targets_at(phase)`` (``baselines.HandCodedGait``)
    :param nets: the per-joint nets
    :param reader: the nets' inputs
    :param joint_index: action indices of the joints the nets drive
    :param net_output: ``"step"`` or ``"target"``
    :param cycle_steps: control steps per cycle
    :param scales: the scales a decision picks among
    :param coordinated: one decision over every joint's scale
    :param joint_lower: the env's joint limits, radians, action order
    :param joint_upper: the same, upper
    :param decision_interval: control steps a decision is held
    """

    def __init__(
        self,
        teacher: Any,
        nets: JointNets,
        reader: FeatureReader,
        joint_index: np.ndarray,
        net_output: str,
        cycle_steps: int,
        scales: np.ndarray,
        coordinated: bool,
        joint_lower: np.ndarray,
        joint_upper: np.ndarray,
        decision_interval: int,
    ) -> None:
        if not callable(getattr(teacher, "targets_at", None)):
            raise ValueError(f"teacher must have targets_at(phase) (the gait's start targets), got {teacher!r}")
        self.teacher = teacher
        self.nets = NetController(teacher, nets, reader, joint_index, net_output, cycle_steps)
        self.joint_index = np.asarray(joint_index, dtype=np.int64)
        self.cycle_steps = int(cycle_steps)
        self.scales = np.asarray(scales, dtype=np.float64)
        self.coordinated = bool(coordinated)
        self.lower = np.asarray(joint_lower, dtype=np.float64)
        self.upper = np.asarray(joint_upper, dtype=np.float64)
        self.decision_interval = int(decision_interval)
        self.n_heads = 1 if self.coordinated else len(self.joint_index)
        self.start_targets = np.clip(np.asarray(teacher.targets_at(0.0), dtype=np.float64), self.lower, self.upper)

    def initial_state(self, n: int, unit_action: int) -> State:
        """(targets (n, n_joints), control steps since the reset (n,), held decision (n, n_heads))."""
        return (
            np.tile(self.start_targets, (n, 1)),
            np.zeros(n, dtype=np.int64),
            np.full((n, self.n_heads), unit_action, dtype=np.int64),
        )

    def observation(self, obs: np.ndarray, state: State) -> np.ndarray:
        """The env's observation with the cycle phase appended."""
        phase = (state[1] % self.cycle_steps) / self.cycle_steps
        return np.concatenate([obs, phase[:, None]], axis=1).astype(np.float32)

    def _scale(self, decisions: np.ndarray) -> np.ndarray:
        if self.coordinated:
            shape = (len(self.scales),) * len(self.joint_index)
            return self.scales[np.stack(np.unravel_index(decisions[:, 0], shape), axis=1)]
        return self.scales[decisions]

    def step(self, obs: np.ndarray, state: State, decisions: np.ndarray, use_nets: np.ndarray) -> Step:
        """One control step: ``decisions`` are taken where a decision is due, the held ones elsewhere."""
        targets, steps, held = state
        due = steps % self.decision_interval == 0
        held = np.where(due[:, None], decisions.reshape(held.shape), held)
        seen = self.observation(obs, state)
        phase = (steps % self.cycle_steps) / self.cycle_steps  # float64, as the wrapper's (the view is float32)
        teacher = np.stack([np.asarray(self.teacher.propose(o, p), dtype=np.float64) for o, p in zip(obs, phase)])
        proposal = teacher.copy()
        for i in np.flatnonzero(use_nets):
            proposal[i] = self.nets.propose(obs[i], float(phase[i]))
        scale = np.ones_like(proposal)
        scale[:, self.joint_index] = self._scale(held)
        targets = np.clip(targets + scale * proposal, self.lower, self.upper)
        half = 0.5 * (self.upper - self.lower)
        actions = np.clip((targets - 0.5 * (self.upper + self.lower)) / half, -1.0, 1.0).astype(np.float32)
        return Step(actions, (targets, steps + 1, held), seen, teacher)


class CommandActing:
    """A feedback teacher steered by commands: the Q decision sets its command, it runs its state machine and
    gives every joint's action, the nets replace the entries they drive.

    :param teacher: ``predict``, ``set_command`` and ``phase`` (``baselines.BalancedGait``)
    :param nets: the nets of the driven entries
    :param features: the nets' inputs
    :param joint_index: action indices the nets drive
    :param commands: the command set
    :param append_command: whether the nets' inputs hold the command's values
    :param decision_interval: control steps a command is held
    """

    def __init__(
        self,
        teacher: Any,
        nets: JointNets,
        features: CommandFeatures,
        joint_index: np.ndarray,
        commands: Sequence[dict[str, float]],
        append_command: bool,
        decision_interval: int,
    ) -> None:
        self.teacher = teacher
        self.net_modules = nets
        self.features = features
        self.joint_index = np.asarray(joint_index, dtype=np.int64)
        self.commands = [dict(c) for c in commands]
        names = tuple(self.commands[0])
        self.command_values = np.array([[c[n] for n in names] for c in self.commands], dtype=np.float32)
        self.append_command = bool(append_command)
        self.decision_interval = int(decision_interval)
        self.n_heads = 1

    def initial_state(self, n: int, unit_action: int) -> State:
        """(the teacher's state (n, k), control steps since the reset (n,), held command (n, 1))."""
        # The teacher's fresh state is zeros (``baselines._observations.start_states``).
        shape = tuple(getattr(self.teacher, "_state_shape", ()))
        return (
            np.zeros((n, *shape), dtype=getattr(self.teacher, "_state_dtype", np.float64)),
            np.zeros(n, dtype=np.int64),
            np.full((n, 1), unit_action, dtype=np.int64),
        )

    def _phase(self, state: State) -> np.ndarray:
        # Before the first step of an episode the teacher has no state yet: phase 0, as the wrapper has it.
        return np.array(
            [0.0 if k == 0 else controller_phase(self.teacher, s[None]) for s, k in zip(state[0], state[1])],
            dtype=np.float32,
        )

    def observation(self, obs: np.ndarray, state: State) -> np.ndarray:
        """The env's observation, the held command's values, the teacher's cycle phase."""
        parts = [obs]
        if self.append_command:
            parts.append(self.command_values[state[2][:, 0]])
        parts.append(self._phase(state)[:, None])
        return np.concatenate(parts, axis=1).astype(np.float32)

    def step(self, obs: np.ndarray, state: State, decisions: np.ndarray, use_nets: np.ndarray) -> Step:
        """One control step: ``decisions`` are taken where a decision is due, the held ones elsewhere."""
        teacher_state, steps, held = state
        due = steps % self.decision_interval == 0
        held = np.where(due[:, None], decisions.reshape(held.shape), held)
        # The command a decision sets counts from its first control step; the nets read it with the phase.
        seen = self.observation(obs, (teacher_state, steps, held))
        n = len(obs)
        teacher_actions = None
        new_state = np.array(teacher_state, copy=True)
        for i in range(n):
            # The command is the teacher's attribute: set it for each env before its step.
            self.teacher.set_command(self.commands[int(held[i, 0])])
            action, s = self.teacher.predict(obs[i], teacher_state[i : i + 1], np.array([steps[i] == 0]), True)
            if teacher_actions is None:
                teacher_actions = np.zeros((n, len(action)), dtype=np.float32)
            teacher_actions[i] = action
            new_state[i] = np.asarray(s).reshape(new_state[i].shape)
        assert teacher_actions is not None
        actions = teacher_actions.copy()
        if np.any(use_nets):
            rows = np.flatnonzero(use_nets)
            x = self.features.features(seen[rows])
            actions[np.ix_(rows, self.joint_index)] = np.clip(self.net_modules.predict_steps(x), -1.0, 1.0)
        return Step(actions, (new_state, steps + 1, held), seen, teacher_actions)


class NetsActor:
    """SB3-style acting over either action set: ``initial_state``, ``restart`` where episodes start, ``step``.

    :param acting: :class:`ScaledActing` or :class:`CommandActing`
    :param unit_action: the decision that leaves the nets unchanged (scale 1.0, the teacher's default command)
    """

    def __init__(self, acting: ScaledActing | CommandActing, unit_action: int) -> None:
        self.acting = acting
        self.unit_action = int(unit_action)

    @property
    def decision_interval(self) -> int:
        """Control steps a decision is held."""
        return self.acting.decision_interval

    def initial_state(self, n: int) -> State:
        """The state of ``n`` envs at the start of their episodes."""
        return self.acting.initial_state(n, self.unit_action)

    def restart(self, state: State | None, n: int, episode_start: np.ndarray | None) -> State:
        """``state`` (None: every env starts) with the rows of starting episodes restarted."""
        if state is None:
            return self.initial_state(n)
        return _restart(state, self.initial_state(n), episode_start)

    def observation(self, obs: np.ndarray, state: State) -> np.ndarray:
        """What the nets and the Q-state read (the env's observation with the clock and the held command)."""
        return self.acting.observation(np.asarray(obs, dtype=np.float32), state)

    def due(self, state: State) -> np.ndarray:
        """Per env, whether a decision is taken at its next control step."""
        return state[1] % self.decision_interval == 0

    def step(self, obs: np.ndarray, state: State, decisions: np.ndarray, use_nets: np.ndarray) -> Step:
        """One control step of every env (see the action sets' ``step``).

        :param obs: the env observations, shape (n_envs, obs_dim)
        :param state: the recurrent state
        :param decisions: each env's decision where one is due, shape (n_envs, n_heads) or (n_envs,)
        :param use_nets: per env, the nets drive (else the teacher alone, at the decision's scale)
        """
        decisions = np.asarray(decisions, dtype=np.int64).reshape(len(obs), -1)
        return self.acting.step(
            np.asarray(obs, dtype=np.float32), state, decisions, np.asarray(use_nets, dtype=bool).reshape(-1)
        )


class NetsAlone:
    """The nets with no Q-learner: every decision the unit one (scale 1.0, or the teacher's default command),
    SB3's ``predict`` over the env's joint action. What phase 1 alone learned, measured without phase 2.

    :param actor: the agent's actor
    """

    def __init__(self, actor: NetsActor) -> None:
        self.actor = actor

    def predict(
        self,
        observation: np.ndarray,
        state: State | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, State]:
        """The env action of the nets at the unit decision.

        :param observation: the env's observation, one or a batch
        :param state: the state the last call returned; None: every env starts an episode
        :param episode_start: per env, True where an episode begins
        :param deterministic: unused (the nets are deterministic)
        :return: (joint actions, the next state)
        """
        obs, single = _as_batch(observation)
        state = self.actor.restart(state, len(obs), episode_start)
        unit = np.full(len(obs), self.actor.unit_action, dtype=np.int64)
        step = self.actor.step(
            obs,
            state,
            unit if self.actor.acting.n_heads == 1 else unit[:, None].repeat(self.actor.acting.n_heads, axis=1),
            np.ones(len(obs), dtype=bool),
        )
        return (step.actions[0] if single else step.actions), step.state
