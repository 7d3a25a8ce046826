"""DAgger (Ross, Gordon and Bagnell, AISTATS 2011): a student policy that imitates a teacher on the states
the student itself reaches.

Behaviour cloning fits the teacher's actions on the teacher's states; the student's small errors then take it
to states it never saw, and it falls (the paper's "the forward velocity drops dramatically when control is
switched from the heuristic to the neural nets"). DAgger instead collects round by round: in round ``i`` the
teacher acts with probability ``beta_i`` and the student otherwise, the teacher labels every visited state,
the data sets are aggregated, and the student is refitted on all of them. Rounds are unstable, so the student
is evaluated greedily after each and the best one is kept.

The student is an SB3 ``ActorCriticPolicy`` (``policies.student_policy_kwargs``), fitted by MSE on its
greedy (mean) action: PPO can continue from its weights. It reads the env's observation only.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from typing import Any, ClassVar, TypeVar

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.policies import ActorCriticPolicy, BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback
from stable_baselines3.common.utils import safe_mean

from humanoid_walk_env.checks import check_fraction, check_int
from humanoid_walk_env.seeds import refuse_held_out
from tree_agents.dagger.collector import MixedCollector, RoundRollout
from tree_agents.dagger.dataset import LabelledStates
from tree_agents.dagger.evaluation import StudentEvaluation, evaluate_student
from tree_agents.dagger.policies import mean_action, standardizer, student_policy_kwargs
from tree_agents.dagger.teachers import make_teacher

SelfDAgger = TypeVar("SelfDAgger", bound="DAgger")

#: Reset seeds of the greedy evaluation that keeps the best student (not held out: it chooses).
DEFAULT_EVAL_SEEDS = (500, 501, 502)


class DAgger(BaseAlgorithm):
    """Dataset Aggregation: imitation of an injected teacher on the student's own states.

    ``learn(total_timesteps)`` counts labelled control steps (summed over envs): ``total_timesteps /
    steps_per_round`` rounds, rounded up.

    :param policy: the student's policy class or alias (``"MlpPolicy"``: ``ActorCriticPolicy``)
    :param env: the env the student and the teacher act in (its own observation, no controller wrapper)
    :param teacher: the controller to imitate: anything with ``predict(obs, state, episode_start,
        deterministic)`` on ``env``'s observation, or a name for :func:`tree_agents.dagger.make_teacher`
        (``"balanced-gait"``, ``{"balanced-gait": {...}}``, ``{"residual": {"folder": ...}}``). May be None
        only to load a saved student.
    :param steps_per_round: labelled control steps collected per round
    :param beta_decay: in round ``i`` the teacher acts with probability ``beta_decay ** i`` (round 0 is
        behaviour cloning's data), in [0, 1]; ignored where ``beta_schedule`` is given
    :param beta_schedule: round index -> the teacher's probability, in [0, 1]; None: ``beta_decay ** i``
    :param n_epochs: passes over the aggregated data set per round
    :param batch_size: minibatch size of the MSE fit
    :param learning_rate: Adam's step size (the policy's optimiser)
    :param eval_seeds: reset seeds of the greedy evaluation after each round that keeps the best student
        (must not be held-out seeds); None or empty: no evaluation, the last student is kept
    :param eval_env: the env of that evaluation (a single env); None: a fresh ``gymnasium.make`` of ``env``'s
        registered id and arguments (wrappers added after ``make``, such as Monitor, are left out)
    :param eval_max_steps: cut evaluation episodes at this many control steps (None: the env's time limit)
    :param tensorboard_log: the tensorboard folder, or None
    :param policy_kwargs: the student's ``policy_kwargs`` over :func:`student_policy_kwargs`
    :param verbose: 0 quiet, 1 a line per round
    :param seed: seed of the student's weights, the coin and the minibatches
    :param device: torch device
    :param _init_setup_model: build the policy now (``load`` passes False)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": ActorCriticPolicy}
    policy: ActorCriticPolicy

    def __init__(
        self,
        policy: str | type[ActorCriticPolicy],
        env: GymEnv | str | None,
        teacher: Any = None,
        steps_per_round: int = 20_000,
        beta_decay: float = 0.5,
        beta_schedule: Callable[[int], float] | None = None,
        n_epochs: int = 30,
        batch_size: int = 512,
        learning_rate: float = 1e-3,
        eval_seeds: Sequence[int] | None = DEFAULT_EVAL_SEEDS,
        eval_env: gym.Env | None = None,
        eval_max_steps: int | None = None,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            policy_kwargs=student_policy_kwargs(**(policy_kwargs or {})),
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            seed=seed,
            supported_action_spaces=(gym.spaces.Box,),
        )
        self.steps_per_round = check_int("steps_per_round", steps_per_round, 1)
        self.beta_decay = check_fraction("beta_decay", beta_decay)
        if beta_schedule is not None and not callable(beta_schedule):
            raise ValueError(f"beta_schedule must be a callable round -> beta in [0, 1] or None, got {beta_schedule!r}")
        self.beta_schedule = beta_schedule
        self.n_epochs = check_int("n_epochs", n_epochs, 1)
        self.batch_size = check_int("batch_size", batch_size, 1)
        self.eval_seeds = tuple(int(s) for s in (eval_seeds or ()))
        refuse_held_out(self.eval_seeds, "eval_seeds")
        self.eval_env = eval_env
        self.eval_max_steps = None if eval_max_steps is None else check_int("eval_max_steps", eval_max_steps, 1)
        self.teacher_spec = teacher if isinstance(teacher, (str, dict)) else None
        self.teacher = None
        if _init_setup_model:
            if teacher is None:
                raise ValueError("teacher must be given to train (None only when loading a saved student)")
            if self.env is None:
                raise ValueError("env must be given to train")
            self.teacher = make_teacher(teacher, self.env)
            self._setup_model()
        self.rounds_done = 0
        self.history: list[dict[str, float]] = []
        self.best_round = -1
        self.best_score: tuple[int, float] | None = None
        self._dataset: LabelledStates | None = None
        self._collector: MixedCollector | None = None

    def _setup_model(self) -> None:
        self._setup_lr_schedule()
        self.set_random_seed(self.seed)
        self.policy = self.policy_class(
            self.observation_space, self.action_space, self.lr_schedule, **self.policy_kwargs
        )
        self.policy = self.policy.to(self.device)

    def _excluded_save_params(self) -> list[str]:
        # The teacher and the data set do not travel with the student (the data set is tens of MB).
        return [*super()._excluded_save_params(), "teacher", "eval_env", "_dataset", "_collector", "beta_schedule"]

    # ---------------------------------------------------------------- the schedule
    def beta(self, round_index: int) -> float:
        """The probability that the teacher acts in round ``round_index``.

        :raises ValueError: a schedule that returns a value outside [0, 1]
        """
        if self.beta_schedule is not None:
            return check_fraction(f"beta_schedule({round_index})", self.beta_schedule(round_index))
        return self.beta_decay**round_index

    # ---------------------------------------------------------------- student
    def _student_actions(self, observations: np.ndarray) -> np.ndarray:
        actions, _ = self.policy.predict(observations, deterministic=True)
        return actions

    def _fit(self, dataset: LabelledStates) -> float:
        """``n_epochs`` passes of minibatch MSE on the mean action; returns the last epoch's mean loss."""
        self.policy.set_training_mode(True)
        scaler = standardizer(self.policy)
        if scaler is not None:
            scaler.set_statistics(dataset.observations)
        obs = th.as_tensor(dataset.observations, device=self.device)
        act = th.as_tensor(dataset.actions, device=self.device)
        generator = th.Generator().manual_seed(int(self.rng.integers(2**31)))
        n = len(dataset)
        loss_value = math.nan
        for _ in range(self.n_epochs):
            order = th.randperm(n, generator=generator)
            losses = []
            for start in range(0, n, self.batch_size):
                index = order[start : start + self.batch_size]
                loss = th.nn.functional.mse_loss(mean_action(self.policy, obs[index]), act[index])
                self.policy.optimizer.zero_grad()
                loss.backward()
                self.policy.optimizer.step()
                losses.append(loss.item())
            loss_value = float(np.mean(losses))
        self.policy.set_training_mode(False)
        return loss_value

    def _evaluate(self) -> StudentEvaluation | None:
        if not self.eval_seeds:
            return None
        if self.eval_env is None:
            # The env id and arguments gym.make was given, without the wrappers added after it (Monitor).
            spec = self.env.get_attr("spec", indices=[0])[0]
            self.eval_env = gym.make(dataclasses.replace(spec, additional_wrappers=()))
        teacher = make_teacher(self.teacher_spec, self.eval_env) if self.teacher_spec is not None else None
        return evaluate_student(
            lambda o: self._student_actions(o[None])[0], self.eval_env, self.eval_seeds, teacher, self.eval_max_steps
        )

    # ---------------------------------------------------------------- SB3 interface
    def learn(
        self: SelfDAgger,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 1,
        tb_log_name: str = "DAgger",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfDAgger:
        """Collect, aggregate and fit for ``ceil(total_timesteps / steps_per_round)`` rounds.

        :param total_timesteps: labelled control steps (summed over envs)
        :param callback: SB3 callback(s): ``on_step`` after every VecEnv step (False stops), ``on_rollout_end``
            after every round's fit and evaluation
        :param log_interval: dump the logger every this many rounds
        :param tb_log_name: the tensorboard run name
        :param reset_num_timesteps: start the count (and the rounds, the data set and the best) afresh
        :param progress_bar: SB3's progress bar
        """
        if self.teacher is None:
            raise ValueError("teacher must be set to learn (a loaded student has none: set .teacher first)")
        total_timesteps, callback = self._setup_learn(
            total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar
        )
        if reset_num_timesteps or self._dataset is None:
            self._dataset = LabelledStates(
                int(np.prod(self.observation_space.shape)), int(np.prod(self.action_space.shape))
            )
            self.rounds_done, self.history, self.best_round, self.best_score = 0, [], -1, None
        if self._collector is None:
            self._collector = MixedCollector(self.env, self.teacher, seed=self.seed)
        self.rng = np.random.default_rng(self.seed)
        best_state: dict[str, Any] | None = None
        callback.on_training_start(locals(), globals())
        stopped = False

        def on_step(n: int, infos: Any, dones: np.ndarray) -> bool:
            self.num_timesteps += n
            # What SB3's own learners give their callbacks each step (the walking metrics read these).
            callback.update_locals({"self": self, "infos": infos, "dones": dones})
            return callback.on_step()

        try:
            while self.num_timesteps < total_timesteps and not stopped:
                i = self.rounds_done
                beta = self.beta(i)
                callback.on_rollout_start()
                start = time.perf_counter()
                budget = min(self.steps_per_round, total_timesteps - self.num_timesteps)
                rollout = self._collector.collect(budget, beta, self._student_actions, on_step)
                stopped = len(rollout.labels) < budget
                self._dataset.add(rollout.observations, rollout.labels)
                collect_s = time.perf_counter() - start
                train_mse = self._fit(self._dataset)
                evaluation = self._evaluate()
                self._collector.restart()
                self.rounds_done += 1
                record = self._record(i, beta, rollout, train_mse, evaluation, collect_s, time.perf_counter() - start)
                if evaluation is not None and (self.best_score is None or evaluation.score() > self.best_score):
                    self.best_score, self.best_round = evaluation.score(), i
                    best_state = copy.deepcopy(self.policy.state_dict())
                self.logger.record("dagger/best_round", self.best_round)
                callback.update_locals(locals())
                callback.on_rollout_end()
                if self.verbose:
                    print(_round_line(record), flush=True)
                if log_interval and self.rounds_done % log_interval == 0:
                    self.logger.dump(step=self.num_timesteps)
        finally:
            if best_state is not None:
                # The best student of the evaluation, not the last (rounds are unstable), also when a
                # Ctrl-C ends training: what the caller saves then is the best student so far.
                self.policy.load_state_dict(best_state)
        callback.on_training_end()
        return self

    def _record(
        self,
        i: int,
        beta: float,
        rollout: RoundRollout,
        train_mse: float,
        evaluation: StudentEvaluation | None,
        collect_s: float,
        round_s: float,
    ) -> dict[str, float]:
        record = {
            "round": i,
            "beta": beta,
            "labels": len(self._dataset),
            "student_share": rollout.student_share,
            "onpolicy_mse": rollout.action_mse,
            "train_mse": train_mse,
            "rollout_ep_len_mean": safe_mean(rollout.episode_lengths) if rollout.episode_lengths else math.nan,
            "rollout_falls": rollout.falls,
            "round_s": round_s,
        }
        for key in ("round", "beta", "labels", "student_share", "onpolicy_mse", "train_mse"):
            self.logger.record(f"dagger/{key}", record[key])
        if rollout.episode_lengths:
            self.logger.record("rollout/ep_len_mean", record["rollout_ep_len_mean"])
        self.logger.record("rollout/falls", rollout.falls)
        self.logger.record("time/collect_fps", int(len(rollout.labels) / max(collect_s, 1e-9)))
        self.logger.record("time/total_timesteps", self.num_timesteps)
        if evaluation is not None:
            record.update(
                eval_mean_distance=evaluation.mean_distance,
                eval_falls=evaluation.n_falls,
                eval_action_mse=evaluation.action_mse,
                eval_min_length=min(evaluation.lengths),
            )
            self.logger.record("eval/mean_distance", evaluation.mean_distance)
            self.logger.record("eval/falls", evaluation.n_falls)
            self.logger.record("eval/mean_ep_length", float(np.mean(evaluation.lengths)))
            if not math.isnan(evaluation.action_mse):
                self.logger.record("eval/action_mse", evaluation.action_mse)
        self.history.append(record)
        return record


def _round_line(r: dict[str, float]) -> str:
    line = (
        f"round {r['round']}: beta {r['beta']:.3f}, {r['labels']} labels, on-policy MSE {r['onpolicy_mse']:.4f}, "
        f"fit MSE {r['train_mse']:.4f}, rollout falls {r['rollout_falls']}"
    )
    if "eval_mean_distance" in r:
        line += f"; student alone {r['eval_mean_distance']:.2f} m, {r['eval_falls']} falls"
    return line + f" ({r['round_s']:.0f} s)"
