"""NNDelayedQ: the paper's second approach (section 4), per-joint neural nets that imitate a hand-coded
gait, whose commands a delayed tabular Q-learner then scales up or down.

The agent acts on the plain env with its own joint action (``acting.py``: the nets, the teacher's part, the clock
and the held decision in ``predict``'s recurrent state); it writes nothing into any env, and trains in a
decision env of its own over the plain envs (``training_env.DecisionVecEnv``).

Phase 1 (imitation): the teacher drives at scale 1.0 (respawning after falls through the VecEnv's auto-reset);
one net per controlled joint learns the teacher's step for the joint from (cycle phase, foot contacts, joint
angles), chunk by chunk, until every joint's held-out error is below a threshold or the phase's budget is spent.

Phase 2 (delayed Q-learning): the nets drive and a Q-learner picks each
joint's scale from the paper's discrete state, updated with the reward ``delay`` steps later:
Q(s_t, a_t) += alpha * (r_{t+delay} + gamma * max_a Q(s_{t+delay}, a) - Q(s_t, a_t)).

This module holds the algorithm's set-up, acting and saving; each phase's loop is in its own
module (``imitation_loop``, ``delayed_q_loop``), the action set's settings in ``settings``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, TypeVar

import gymnasium as gym
import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, ConvertCallback
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule

from humanoid_walk_sb3 import WalkingMetricsCallback
from tree_agents.common import (
    check_fraction,
    check_int,
    check_positive,
    check_q_init,
    check_q_learning_arguments,
    dump_time_logs,
    epsilon_greedy_actions,
    exploration_schedule,
    record_rollout_logs,
)
from tree_agents.nn_delayed_q.acting import CommandActing, NetsActor, NetsAlone, ScaledActing
from tree_agents.nn_delayed_q.arguments import (
    check_hidden_sizes,
    check_imitation,
    check_net_inputs,
    check_net_output,
    check_phase_encoding,
    check_scales,
)
from tree_agents.nn_delayed_q.command_controller import CommandFeatures, NetCommandController
from tree_agents.nn_delayed_q.controller import FeatureReader, NetController
from tree_agents.nn_delayed_q.delayed_q import encode_joint_actions
from tree_agents.nn_delayed_q.delayed_q_loop import run_delayed_q_learning
from tree_agents.nn_delayed_q.imitation import ImitationPhase
from tree_agents.nn_delayed_q.imitation_loop import DaggerRounds, run_imitation
from tree_agents.nn_delayed_q.imitation_trainer import ImitationTrainer
from tree_agents.nn_delayed_q.make_env import plain_env
from tree_agents.nn_delayed_q.phase_context import PhaseContext
from tree_agents.nn_delayed_q.policies import NNDelayedQPolicy
from tree_agents.nn_delayed_q.q_state import QStateEncoder, resolve_state_bins
from tree_agents.nn_delayed_q.settings import build_teacher, merge_settings, read_layout
from tree_agents.nn_delayed_q.training_env import DecisionVecEnv

SelfNNDelayedQ = TypeVar("SelfNNDelayedQ", bound="NNDelayedQ")


class NNDelayedQ(BaseAlgorithm):
    """
    Per-joint imitation nets with a delayed Q-learner over their scales (Hulsizer, Houck and Reid,
    *Two Approaches for Learning Humanoid Walking*, section 4).

    The env is a plain HumanoidWalk env (an id, a ``gymnasium.Env`` or a VecEnv): the model's spaces are its
    observation and joint action. The paper's action set (the default): the hand-coded gait
    (``baselines.HandCodedGait``) is the teacher, a decision scales the nets' steps of ``joints`` by one of
    ``scales``. The other action set (``teacher="balanced"`` or ``"hand-coded"``, or ``commands`` given): a
    feedback teacher such as ``baselines.BalancedGait`` runs inside the agent, the nets learn its *actions* for
    ``joints`` (from the paper's or the balance inputs, the command and its phase), and phase 2's Q-learner picks
    its command per decision, one ``Discrete`` head, credited ``delay`` decisions later. An env in the old
    training wrappers (``wrap_for_nn_delayed_q``, ``wrap_commands_for_nn_delayed_q``) gives its settings (the
    arguments must then be None or agree) and the env beneath it.

    :param policy: ``"NNDelayedQPolicy"`` (alias ``"MlpPolicy"``) or the class
    :param env: the environment, see above
    :param learning_rate: the Q-learner's alpha, a float or a schedule of the remaining progress
    :param gamma: discount factor per agent step
    :param delay: steps between an action and the reward credited to it (the paper's delay), >= 1
    :param q_init: phase 2's starting Q-values: one number, or one per action of a head (e.g. higher for the
        teacher's own command, so that greedy keeps the nets unchanged until another command has earned more)
    :param exploration_fraction: fraction of phase 2 over which epsilon decays
    :param exploration_initial_eps: epsilon at the start of phase 2
    :param exploration_final_eps: epsilon after the decay
    :param imitation_fraction: default share of ``learn``'s budget for phase 1 (unused budget passes on)
    :param imitation_threshold: phase 1 ends once every joint's held-out MSE is below this fraction of
        the MSE of predicting the mean step
    :param imitation_learning_rate: Adam's step size for the nets
    :param imitation_batch_size: examples per Adam step
    :param imitation_chunk_size: examples per chunk (scored, logged, then trained on)
    :param imitation_gradient_steps: Adam steps after each chunk
    :param imitation_max_examples: newest examples kept for training
    :param imitation_command_eps: in a command env, the share of phase 1's decisions that take a random
        command instead of the teacher's default, so that the nets learn how the command moves the teacher
    :param imitation: phase 1's kind: ``"plain"`` (the paper's: the teacher drives, the nets learn its every step)
        or ``"dagger"`` (its budget in ``dagger_rounds`` equal rounds; in round i the nets drive each control step
        with probability 1 - beta_decay ** i, the teacher labels every visited state, the examples aggregate and
        the nets are refit; every round runs, whatever the threshold)
    :param dagger_rounds: DAgger's rounds, >= 1
    :param beta_decay: DAgger's decay of the teacher's share per round, in [0, 1)
    :param hidden_sizes: the nets' sigmoid layers (the paper: (9, 3))
    :param phase_encoding: the nets' cycle-phase input, ``"linear"`` (the paper's t / cycle) or
        ``"sincos"`` (no jump at the cycle's wrap)
    :param net_output: what a net learns, ``"step"`` (the paper's: the teacher's change per step) or
        ``"target"`` (the teacher's target at a phase, from the phase alone; the step is the
        difference between two phases, so errors cannot pile up cycle after cycle)
    :param phase_bin_steps: control steps per cycle-phase bin of the Q-state (the paper: 10)
    :param lean_thresholds: torso pitch thresholds (rad) that add the lean to the Q-state, or None
        (the paper's state)
    :param state_bins: more of the observation in the Q-state: ``"paper"`` or None (the paper's
        phase bin x contacts x head vs feet), ``"balance"`` (crossed with the torso's pitch, roll and
        their rates, 3 bins each), or a mapping observation name -> increasing thresholds
    :param net_inputs: the nets' inputs, ``"paper"`` (phase, contacts, joint angles: the paper's 9
        inputs with ``phase_encoding="linear"``) or ``"balance"`` (also the torso's tilt, tilt rate and
        velocity and the head over the feet: what a teacher that balances acts on)
    :param teacher: the controller to imitate: None (the hand-coded gait; with ``commands``: BalancedGait),
        ``"balanced"`` or ``"hand-coded"`` (a commanded teacher), or a controller object (not saved)
    :param joints: the joints the nets drive (default: the six sagittal hip, knee and ankle joints)
    :param scales: the scales a Q action picks among (default: the paper's (0.8, 1.0, 1.2)); must
        contain 1.0, the teacher's own speed in phase 1
    :param coordinated: one Q action over all joints' scales (3 ** 6 actions) instead of one per joint
    :param decision_interval: control steps a decision is held (default 1; 10 with commands)
    :param commands: the commanded teacher's command set (mappings name -> value, or ``"sustainable"``); None:
        the paper's action set, unless ``teacher`` names a commanded teacher (then its default set)
    :param initial_command: the command after a reset (the teacher's own, phase 1's)
    :param controller_kwargs: the teacher's constructor arguments (saved, used again on load)
    :param walking_metrics: add ``humanoid_walk_env.metrics.WalkingMetricsCallback`` to ``learn``
    :param stats_window_size: episodes averaged in the rollout logs
    :param tensorboard_log: tensorboard directory, or None
    :param policy_kwargs: extra arguments of the policy
    :param verbose: 0 silent, 1 training logs, 2 debug
    :param seed: seed of the Q-learner's and the nets' random numbers
    :param device: torch device (the nets are tiny: "cpu")
    :param _init_setup_model: build the nets and tables now (SB3's load passes False)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {
        "NNDelayedQPolicy": NNDelayedQPolicy,
        "MlpPolicy": NNDelayedQPolicy,
    }
    policy: NNDelayedQPolicy

    def __init__(
        self,
        policy: str | type[NNDelayedQPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 0.1,
        gamma: float = 0.95,
        delay: int = 10,
        q_init: float | Sequence[float] = 0.0,
        exploration_fraction: float = 0.5,
        exploration_initial_eps: float = 0.2,
        exploration_final_eps: float = 0.02,
        imitation_fraction: float = 0.3,
        imitation_threshold: float = 0.02,
        imitation_learning_rate: float = 1e-2,
        imitation_batch_size: int = 256,
        imitation_chunk_size: int = 500,
        imitation_gradient_steps: int = 200,
        imitation_max_examples: int = 200_000,
        imitation_command_eps: float = 0.5,
        imitation: str = "plain",
        dagger_rounds: int = 5,
        beta_decay: float = 0.5,
        hidden_sizes: Sequence[int] = (9, 3),
        phase_encoding: str = "linear",
        net_output: str = "step",
        phase_bin_steps: int = 10,
        lean_thresholds: Sequence[float] | None = None,
        state_bins: str | Mapping[str, Sequence[float]] | None = None,
        net_inputs: str = "paper",
        teacher: Any = None,
        joints: Sequence[str] | None = None,
        scales: Sequence[float] | None = None,
        coordinated: bool | None = None,
        decision_interval: int | None = None,
        commands: Sequence[Mapping[str, float]] | str | None = None,
        initial_command: int = 0,
        controller_kwargs: Mapping[str, Any] | None = None,
        walking_metrics: bool = True,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "cpu",
        _init_setup_model: bool = True,
    ) -> None:
        # Arguments first, so that a bad one fails before any env is built.
        (
            _,
            self.gamma,
            self.exploration_fraction,
            self.exploration_initial_eps,
            self.exploration_final_eps,
        ) = check_q_learning_arguments(
            learning_rate, gamma, exploration_fraction, exploration_initial_eps, exploration_final_eps
        )
        self.delay = check_int("delay", delay, 1)
        self.q_init = check_q_init(q_init)
        self.imitation_fraction = check_fraction("imitation_fraction", imitation_fraction)
        self.imitation_threshold = check_positive("imitation_threshold", imitation_threshold)
        self.imitation_learning_rate = check_positive("imitation_learning_rate", imitation_learning_rate)
        self.imitation_batch_size = check_int("imitation_batch_size", imitation_batch_size, 1)
        self.imitation_chunk_size = check_int("imitation_chunk_size", imitation_chunk_size, 1)
        self.imitation_gradient_steps = check_int("imitation_gradient_steps", imitation_gradient_steps, 0)
        self.imitation_max_examples = check_int("imitation_max_examples", imitation_max_examples, 1)
        self.imitation_command_eps = check_fraction("imitation_command_eps", imitation_command_eps)
        self.imitation, self.dagger_rounds, self.beta_decay = check_imitation(imitation, dagger_rounds, beta_decay)
        self.hidden_sizes = check_hidden_sizes(hidden_sizes)
        self.phase_encoding = check_phase_encoding(phase_encoding)
        self.net_output = check_net_output(net_output)
        self.phase_bin_steps = check_int("phase_bin_steps", phase_bin_steps, 1)
        self.lean_thresholds = None if lean_thresholds is None else tuple(float(t) for t in lean_thresholds)
        # Checked now (names against the env come in _setup_model); kept as given, so that saving is plain.
        resolve_state_bins(state_bins, self.lean_thresholds)
        self.state_bins = state_bins if state_bins is None or isinstance(state_bins, str) else dict(state_bins)
        self.net_inputs = check_net_inputs(net_inputs)
        check_scales(scales)
        self.walking_metrics = bool(walking_metrics)

        # An env in NNDelayedQ's old training wrapper: its settings, and the env beneath it to act on.
        env, wrapped = plain_env(env)
        settings = merge_settings(
            wrapped, teacher=teacher, joints=joints, scales=scales, coordinated=coordinated,
            decision_interval=decision_interval, commands=commands, initial_command=initial_command,
        )  # fmt: skip
        if isinstance(env, str):
            import humanoid_walk_env  # noqa: F401  (registers the ids)

            env = gym.make(env)
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            support_multi_env=True,
            seed=seed,
            supported_action_spaces=(spaces.Box,),
        )
        # The teacher object is the agent's own (rebuilt from ``teacher_name`` on load); never an env's.
        self.teacher: Any = settings.teacher
        self.teacher_name = settings.teacher_name
        self.controller_kwargs = None if controller_kwargs is None else dict(controller_kwargs)
        self.action_set = settings.action_set
        self.commands: Any = settings.commands
        self.initial_command = settings.initial_command
        self.append_command = settings.append_command
        self.decision_interval = settings.decision_interval
        self._joints, self._scales, self._coordinated = settings.joints, settings.scales, settings.coordinated
        self._cycle_steps = settings.cycle_steps
        self.q_table: np.ndarray | None = None
        self.imitation_done = False  # phase 1 is over (converged or out of budget)
        self.imitation_converged = False  # phase 1 met its threshold
        # (timesteps, per-joint held-out MSE, the same relative to the mean) after every chunk
        self.imitation_history: list[tuple[int, np.ndarray, np.ndarray]] = []
        #: DAgger's rounds: (planned nets share, the share of control steps the nets drove)
        self.dagger_shares: list[tuple[float, float]] = []
        self.exploration_rate = self.exploration_initial_eps
        self._training_env: DecisionVecEnv | None = None
        if _init_setup_model:
            self._setup_model()

    # --- set-up ---------------------------------------------------------------------------------

    def _resolve(self) -> None:
        """The teacher, the action set and the nets' view, from the settings and the env (read only)."""
        loaded = getattr(self, "observation_names", None) is not None
        if self.teacher is None and not (loaded and self.env is None):  # loaded bare: the teacher comes with set_env
            if self.env is None:
                raise ValueError("NNDelayedQ needs an env to build its teacher: pass env= (or load(..., env=))")
            self.teacher = build_teacher(self.action_set, self.teacher_name, self.env, self.controller_kwargs)
        if getattr(self, "observation_names", None) is not None:
            return  # loaded: the saved layout stands
        assert self.env is not None
        layout = read_layout(
            self.env, self.action_set, self.teacher, joints=self._joints, scales=self._scales,
            coordinated=self._coordinated, commands=self.commands, cycle_steps=self._cycle_steps,
            append_command=self.append_command,
        )  # fmt: skip
        self.commands = layout.commands
        self.scales = layout.scales
        self.joint_names = layout.joint_names
        self.joint_index = layout.joint_index
        self.coordinated = layout.coordinated
        self.cycle_steps = layout.cycle_steps
        self.observation_names = layout.observation_names
        self.joint_lower, self.joint_upper = layout.joint_lower, layout.joint_upper
        self.view_space = layout.view_space
        self.decision_space = layout.decision_space

    def _setup_model(self) -> None:
        self._setup_lr_schedule()
        self.set_random_seed(self.seed)
        self._rng = np.random.default_rng(self.seed)
        self._resolve()
        net_inputs = getattr(self, "net_inputs", "paper")  # models saved before the option: the paper's
        if self.action_set == "commands":
            # A feedback teacher's action depends on the state it acts on: the joint angles are inputs.
            self.reader: FeatureReader | CommandFeatures = CommandFeatures(
                self.observation_names, self.joint_names, self.phase_encoding, joint_angles=True, net_inputs=net_inputs
            )
        else:
            self.reader = FeatureReader(
                self.observation_names,
                self.joint_names,
                self.phase_encoding,
                joint_angles=self.net_output == "step",
                net_inputs=net_inputs,
            )
        self.policy = self.policy_class(  # type: ignore[assignment]
            self.view_space,
            self.decision_space,
            self.lr_schedule,
            joint_names=self.joint_names,
            n_inputs=self.reader.n_inputs,
            hidden_sizes=self.hidden_sizes,
            **self.policy_kwargs,
        ).to(self.device)
        self.encoder = QStateEncoder(
            self.observation_names,
            self.cycle_steps,
            self.phase_bin_steps,
            self.lean_thresholds,
            getattr(self, "state_bins", None),
        )
        n_scales, n_joints = len(self.scales), len(self.joint_names)
        if self.action_set == "commands":
            # One head over the teacher's commands; "unchanged" is the teacher's own default command.
            n_heads, n_actions = 1, len(self.commands)
            self.unit_action = int(self.initial_command)
            n_scales = n_actions
        else:
            n_heads, n_actions = (1, n_scales**n_joints) if self.coordinated else (n_joints, n_scales)
            unit = int(np.argmin(np.abs(self.scales - 1.0)))
            self.unit_action = (
                int(encode_joint_actions(np.full((1, n_joints), unit), n_scales)[0]) if self.coordinated else unit
            )
        # SB3's load restores the saved attributes before calling this: keep a loaded table.
        if self.q_table is None:
            q_init = getattr(self, "q_init", 0.0)
            row = np.asarray(q_init if isinstance(q_init, float) else check_q_init(q_init, n_actions))
            self.q_table = np.zeros((self.encoder.n_states, n_heads, n_actions)) + row
        expected = (self.encoder.n_states, n_heads, n_actions)
        if self.q_table.shape != expected:
            raise ValueError(f"q_table has shape {self.q_table.shape}, the settings need {expected}")
        self.policy.set_q(self.q_table, self.encoder, self.unit_action, n_scales)
        self.exploration_schedule = exploration_schedule(
            self.exploration_initial_eps, self.exploration_final_eps, self.exploration_fraction
        )
        self.actor: NetsActor | None = None if self.teacher is None else self._make_actor()
        self._training_env = None

    def _make_actor(self) -> NetsActor:
        """The agent's own acting: teacher, nets and held decision, over the env's joint action."""
        if self.action_set == "commands":
            acting: ScaledActing | CommandActing = CommandActing(
                self.teacher, self.policy.nets, self.reader, self.joint_index,  # type: ignore[arg-type]
                self.commands, self.append_command, self.decision_interval,
            )  # fmt: skip
        else:
            acting = ScaledActing(
                self.teacher, self.policy.nets, self.reader, self.joint_index, self.net_output,  # type: ignore[arg-type]
                self.cycle_steps, self.scales, self.coordinated, self.joint_lower, self.joint_upper,
                self.decision_interval,
            )  # fmt: skip
        return NetsActor(acting, self.unit_action)

    def make_controller(self, teacher: Any = None) -> NetController | NetCommandController:
        """
        The nets as a ``ScaledControllerActions`` controller (in a command env: a ``ControllerCommandActions``
        controller), for code that builds such a wrapper itself; the agent never installs it anywhere.

        :param teacher: proposes the joints the nets do not drive; default: the model's teacher
        """
        teacher = self.teacher if teacher is None else teacher
        if self.action_set == "commands":
            return NetCommandController(
                teacher,
                self.policy.nets,
                self.reader,  # type: ignore[arg-type]
                self.joint_index,
                tuple(self.commands[0]),
                self.append_command,
            )
        return NetController(
            teacher, self.policy.nets, self.reader, self.joint_index, self.net_output, self.cycle_steps
        )

    def set_env(self, env: GymEnv, force_reset: bool = True) -> None:
        """Act (and train) on ``env`` from now on: the agent reads it, writes nothing into it.

        :param env: a plain env of the same spaces (an env in NNDelayedQ's old training wrapper: the env beneath)
        :param force_reset: reset it before the next ``learn``
        """
        env, _ = plain_env(env)
        super().set_env(env, force_reset)  # the training env is rebuilt over it at the next learn, if it is new
        if self.actor is None:  # loaded without an env: the teacher reads its body from this one
            assert self.env is not None
            self.teacher = build_teacher(self.action_set, self.teacher_name, self.env, self.controller_kwargs)
            self.actor = self._make_actor()

    @classmethod
    def load(cls, path: Any, env: GymEnv | None = None, *args: Any, **kwargs: Any) -> NNDelayedQ:  # type: ignore[override]
        """SB3's ``load``; an env in NNDelayedQ's old training wrapper is taken as the env beneath it."""
        env, _ = plain_env(env)
        return super().load(path, env, *args, **kwargs)  # type: ignore[return-value]

    def _excluded_save_params(self) -> list[str]:
        # The teacher is rebuilt from teacher_name; the rest is rebuilt by _setup_model or by learn.
        return [
            *super()._excluded_save_params(),
            "teacher",
            "reader",
            "encoder",
            "exploration_schedule",
            "actor",
            "_training_env",
            "_imitation",
            "_rng",
        ]

    # --- acting ---------------------------------------------------------------------------------

    def predict(
        self,
        observation: np.ndarray | dict[str, np.ndarray],
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
        """
        The env's joint action for this control step: the nets' (the teacher's for the joints they do not
        drive), scaled by the decision or under the command the Q-learner holds. A decision is taken every
        ``decision_interval`` control steps: greedy (ties go to the unit action, i.e. the nets unchanged) when
        ``deterministic``, else epsilon-greedy with the current exploration rate and random ties.

        The recurrent ``state`` carries what the observation does not hold: the cycle clock (control steps
        since the reset; with a feedback teacher, its state machine), the held decision, the joint targets;
        pass back what the last call returned, and ``episode_start`` True where an episode begins.

        :param observation: the env's observation, one or a batch
        :param state: the state the last call returned; None: every env starts an episode
        :param episode_start: per env, True where an episode begins
        :param deterministic: greedy decisions
        :return: (joint actions, the next state)
        """
        if self.actor is None:
            raise ValueError("NNDelayedQ was loaded without an env: call set_env(env) (its teacher reads the body)")
        obs = np.asarray(observation, dtype=np.float32)
        single = obs.ndim == 1
        batch = obs[None] if single else obs
        state = self.actor.restart(state, len(batch), episode_start)
        view = self.actor.observation(batch, state)
        if deterministic:
            decisions = self.policy.greedy_action(view)
        else:
            head_actions = self._explore(view, self.exploration_rate)
            decisions = head_actions[:, 0] if self.coordinated else head_actions
        step = self.actor.step(batch, state, decisions, np.ones(len(batch), dtype=bool))
        return (step.actions[0] if single else step.actions), step.state

    def nets_alone(self) -> NetsAlone:
        """The nets with no Q-learner (every decision the unit one: scale 1.0, or the teacher's default command),
        an SB3-style policy over the env's joint action: what phase 1 learned, without phase 2."""
        if self.actor is None:
            raise ValueError("NNDelayedQ was loaded without an env: call set_env(env) (its teacher reads the body)")
        return NetsAlone(self.actor)

    def _explore(self, observations: np.ndarray, epsilon: float) -> np.ndarray:
        assert self.q_table is not None
        rows = self.q_table[self.encoder.encode(observations)]
        return epsilon_greedy_actions(rows, epsilon, self._rng)

    # --- learning -------------------------------------------------------------------------------

    def learn(
        self: SelfNNDelayedQ,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str = "NNDelayedQ",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
        imitation_fraction: float | None = None,
    ) -> SelfNNDelayedQ:
        """
        Run phase 1 (imitation, unless already done) and then phase 2 (delayed Q-learning).

        :param total_timesteps: env steps of both phases together
        :param callback: callback(s) called at every step of both phases
        :param log_interval: phase 2 dumps its logs every ``log_interval`` episodes (phase 1 after
            every chunk)
        :param tb_log_name: name of the tensorboard run
        :param reset_num_timesteps: restart the step counter (and the envs)
        :param progress_bar: show a tqdm/rich progress bar
        :param imitation_fraction: share of ``total_timesteps`` for phase 1; default: the model's
        :return: the trained model
        """
        fraction = self.imitation_fraction if imitation_fraction is None else imitation_fraction
        fraction = check_fraction("imitation_fraction", fraction)
        th.set_num_threads(1)  # tiny nets: one thread is faster, and leaves the other core to physics
        if callback is None:
            callbacks: list[BaseCallback] = []
        elif isinstance(callback, list):
            callbacks = list(callback)
        else:
            callbacks = [callback if isinstance(callback, BaseCallback) else ConvertCallback(callback)]
        if self.walking_metrics:
            callbacks.append(WalkingMetricsCallback())
        start_steps = 0 if reset_num_timesteps else self.num_timesteps
        resetting = reset_num_timesteps or self._last_obs is None
        total_timesteps, callback = self._setup_learn(
            total_timesteps, callbacks, reset_num_timesteps, tb_log_name, progress_bar
        )
        callback.on_training_start(locals(), globals())
        assert self.env is not None
        train_env = self._train_env()
        if resetting or train_env.state is None:
            # SB3 reset the plain envs (seeded): start the agent's own clock and decisions on them.
            self._last_obs = train_env.start(self._last_obs if resetting else train_env.venv.reset())

        ctx = self._phase_context(callback, total_timesteps)
        if not self.imitation_done:
            train_env.nets_share = 0.0  # phase 1: the teacher drives
            budget_end = start_steps + round(fraction * (total_timesteps - start_steps))
            completed = self._imitate(ctx, budget_end)
            if not completed:
                callback.on_training_end()
                return self
            self.imitation_done = True
        train_env.nets_share = 1.0  # phase 2: the nets drive, the Q-learner picks their scales or commands
        assert self.q_table is not None
        run_delayed_q_learning(
            ctx, self.q_table, self.encoder, delay=self.delay, gamma=self.gamma,
            # Looked up at every step: a callback may replace a schedule (AssistCurriculum's exploration boost).
            exploration_schedule=lambda p: self.exploration_schedule(p), lr_schedule=lambda p: self.lr_schedule(p),
            coordinated=self.coordinated, total_timesteps=total_timesteps, log_interval=log_interval,
        )  # fmt: skip
        callback.on_training_end()
        return self

    def _imitate(self, ctx: PhaseContext, budget_end: int) -> bool:
        """Phase 1 (``imitation_loop.run_imitation``) with a fresh trainer; False if a callback stopped it."""
        trainer = ImitationTrainer(
            self.policy.nets,
            learning_rate=self.imitation_learning_rate,
            batch_size=self.imitation_batch_size,
            max_examples=self.imitation_max_examples,
            seed=self.seed,
        )
        commanded = self.action_set == "commands"
        # Models saved before the option imitate the paper's way.
        dagger = (
            DaggerRounds(self.dagger_rounds, self.beta_decay)
            if getattr(self, "imitation", "plain") == "dagger"
            else None
        )
        self._imitation = ImitationPhase(
            trainer,
            self.teacher,
            self.reader,
            self.joint_index,
            chunk_size=self.imitation_chunk_size,
            gradient_steps=self.imitation_gradient_steps,
            threshold=self.imitation_threshold,
            # A feedback teacher's actions have a range of their own: fit the nets' output to it.
            net_output="target" if commanded else self.net_output,
        )
        completed, converged = run_imitation(
            ctx, self._imitation, trainer, self.imitation_history, reader=self.reader,
            joint_index=self.joint_index, joint_names=self.joint_names, action_space=self.decision_space,
            unit_action=self.unit_action, coordinated=self.coordinated, commanded=commanded,
            command_eps=self.imitation_command_eps, budget_end=budget_end, dagger=dagger,
        )  # fmt: skip
        if dagger is not None:
            self.dagger_shares = list(dagger.shares)
        if converged is not None:
            self.imitation_converged = converged
        return completed

    def _train_env(self) -> DecisionVecEnv:
        """The agent's own training env over its plain envs (built once per env)."""
        assert self.env is not None and self.actor is not None
        if self._training_env is None or self._training_env.venv is not self.env:
            self._training_env = DecisionVecEnv(self.env, self.actor, self.view_space, self.decision_space, self._rng)
        return self._training_env

    def _phase_context(self, callback: BaseCallback, total_timesteps: int) -> PhaseContext:
        """What the phases' loops may use and change of this algorithm (the one place they reach it)."""
        train_env = self._train_env()

        def step(actions: np.ndarray) -> tuple:
            new_obs, rewards, dones, infos, keep_going = self._step_env(actions, callback, {})
            self._last_obs = new_obs
            self._update_current_progress_remaining(self.num_timesteps, total_timesteps)
            return new_obs, rewards, dones, infos, keep_going

        def end_episode() -> int:
            self._episode_num += 1
            return self._episode_num

        def add_updates(n: int) -> None:
            self._n_updates += n

        def set_exploration_rate(epsilon: float) -> None:
            self.exploration_rate = epsilon

        return PhaseContext(
            env=train_env,
            rng=self._rng,
            logger=self.logger,
            step=step,
            num_timesteps=lambda: self.num_timesteps,
            last_obs=lambda: self._last_obs,
            end_episode=end_episode,
            add_updates=add_updates,
            n_updates=lambda: self._n_updates,
            set_exploration_rate=set_exploration_rate,
            record_rollout=lambda epsilon: record_rollout_logs(self, epsilon),
            dump_logs=lambda: dump_time_logs(self),
        )

    def _step_env(self, actions: np.ndarray, callback: BaseCallback, local_vars: dict[str, Any]) -> tuple:
        new_obs, rewards, dones, infos = self._train_env().step(actions)
        self.num_timesteps += self.env.num_envs
        self._update_info_buffer(infos, dones)
        local_vars.update(new_obs=new_obs, rewards=rewards, dones=dones, infos=infos, actions=actions)
        callback.update_locals(local_vars)
        keep_going = callback.on_step()
        return new_obs, rewards, dones, infos, keep_going
