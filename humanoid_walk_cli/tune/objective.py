"""One tuning trial: draw hyperparameters from the algo's search space, train the agent through the
command line's own pieces (``train.prepare``, ``train.build_venv``, the registry's builder), evaluate
it greedily at fixed points (pruning on the way) and return its forward velocity, m/s.

The trial's algorithm arguments and env wrapper go into its user attributes (``hyperparams``,
``env_wrapper``) so that any worker, on any machine, can write the best one out as YAML."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any

import optuna

from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_cli.train import (
    DEFAULT_TIMESTEPS,
    PreparedRun,
    TrainConfig,
    build_venv,
    prepare,
    refuse_held_out_seeds,
)
from humanoid_walk_cli.tune.pruning import TrialEvalCallback
from humanoid_walk_cli.tune.spaces import search_space
from humanoid_walk_sb3 import run_policy

#: Sampled keys that are arguments of the env wrapper rather than of the algorithm, per algo:
#: (none now: NNDelayedQ takes its scale set as its own argument).
WRAPPER_KEYS: dict[str, tuple[str, ...]] = {}
#: The user attributes a finished trial carries.
HYPERPARAMS_ATTR = "hyperparams"
WRAPPER_ATTR = "env_wrapper"
#: A trial's evaluations reset with the study's seed plus this.
EVAL_SEED_OFFSET = 10_000


@dataclass
class TuneConfig:
    """What every trial of a study shares.

    :param algo: an algo name with a search space
    :param env_id: the env id
    :param n_timesteps: training budget per trial in agent steps (None: the YAML's n_timesteps)
    :param n_evaluations: evaluations during a trial (the pruner's intermediate values)
    :param eval_steps: control steps per evaluation (greedy, on a fresh env with a fixed seed)
    :param seed: seed of every trial's agent and envs (so trials differ only by their hyperparameters)
    :param env_kwargs: env keyword arguments
    :param hyperparams: fixed overrides of the YAML entry that the search leaves alone
    :param log_folder: folder for the trials' (unsaved) run layout
    :param verbose: 1 prints each evaluation
    """

    algo: str
    env_id: str
    n_timesteps: int | None = None
    n_evaluations: int = 4
    eval_steps: int = 1000
    seed: int = 0
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    hyperparams: dict[str, Any] = field(default_factory=dict)
    log_folder: str = "logs"
    verbose: int = 0

    def check(self) -> None:
        """:raises UsageError: a bad argument, named"""
        search_space(self.algo)
        if self.n_timesteps is not None and self.n_timesteps < 1:
            raise UsageError(f"-n/--n-timesteps: must be >= 1 agent step, got {self.n_timesteps}")
        if self.n_evaluations < 1:
            raise UsageError(f"--n-evaluations: must be >= 1, got {self.n_evaluations}")
        if self.eval_steps < 1:
            raise UsageError(f"--eval-steps: must be >= 1 control step, got {self.eval_steps}")
        # Resolves the algo, the env id, the YAML entry and the env kwargs, raising on bad ones ...
        run = self.prepare({}, None)
        # A search chooses: the held-out reset seeds, kept for headline figures, take no part in it.
        n_envs = int(run.settings.n_envs or 1)
        refuse_held_out_seeds(range(self.seed, self.seed + n_envs), "--seed (the trials' training envs)")
        refuse_held_out_seeds(self.seed + EVAL_SEED_OFFSET, "--seed (the trials' evaluations use --seed + 10000)")
        # ... and builds the agent once with the fixed overrides, so that a bad one is one error now
        # rather than every trial failing later.
        venv = build_venv(run, 1, self.seed, monitor=False)
        try:
            run.spec.build(venv, run.settings, self.seed, None)
        except ValueError as error:
            if isinstance(error, UsageError):
                raise
            raise UsageError(f"--hyperparams: {self.algo} rejects {self.hyperparams}: {error}") from error
        finally:
            venv.close()

    def prepare(self, sampled: dict[str, Any], trial_number: int | None) -> PreparedRun:
        """The run of one trial: the YAML entry, the fixed overrides, then the sampled values.

        :param sampled: the trial's algorithm arguments (and wrapper arguments, see ``WRAPPER_KEYS``)
        :param trial_number: names the run folder (None: a dry run for checking)
        """
        wrapper_keys = WRAPPER_KEYS.get(self.algo, ())
        algo_kwargs = {k: v for k, v in sampled.items() if k not in wrapper_keys}
        run = prepare(
            TrainConfig(
                algo=self.algo,
                env_id=self.env_id,
                n_timesteps=self.n_timesteps,
                seed=self.seed,
                log_folder=f"{self.log_folder}/tune",
                env_kwargs=dict(self.env_kwargs),
                hyperparams={**self.hyperparams, **algo_kwargs},
                eval_steps=self.eval_steps,
                run_id=0 if trial_number is None else trial_number,
                verbose=self.verbose,
            )
        )
        wrapper_kwargs = {k: sampled[k] for k in wrapper_keys if k in sampled}
        if wrapper_kwargs:
            run.settings.env_wrapper = with_wrapper_kwargs(run.settings.env_wrapper, wrapper_kwargs)
        return run

    def budget(self, run: PreparedRun) -> int:
        """Agent steps of training per trial.

        :param run: a trial's run
        """
        if self.n_timesteps is not None:
            return int(self.n_timesteps)
        if run.settings.n_timesteps is not None:
            return int(run.settings.n_timesteps)
        return DEFAULT_TIMESTEPS


def with_wrapper_kwargs(env_wrapper: Any, kwargs: dict[str, Any]) -> list[Any]:
    """The ``env_wrapper`` entry with ``kwargs`` added to its outermost wrapper.

    :param env_wrapper: an rl-zoo3 ``env_wrapper`` entry (a name, a one-key mapping or a list of those)
    :param kwargs: arguments to add
    :raises UsageError: there is no wrapper to add them to
    """
    items = [env_wrapper] if isinstance(env_wrapper, (str, dict)) else list(env_wrapper or [])
    if not items:
        raise UsageError(f"--hyperparams: {sorted(kwargs)} are wrapper arguments, but the entry has no env_wrapper")
    items = copy.deepcopy(items)
    last = items[-1]
    path, existing = (last, {}) if isinstance(last, str) else next(iter(last.items()))
    items[-1] = {path: {**(existing or {}), **kwargs}}
    return items


def greedy_velocity(run: PreparedRun, model: Any, eval_steps: int, seed: int) -> float:
    """Forward velocity (m/s) of a greedy run on a fresh env, in the middle of training.

    The model is pointed at the fresh env while it runs (as ``train.evaluate`` does after training) and back at
    its training env after, without a reset (``force_reset=False``), so that training goes on where it was.

    :param run: the trial's run
    :param model: the agent being trained
    :param eval_steps: control steps of the greedy run
    :param seed: seed of the fresh env (the same at every evaluation, so they compare)
    """
    training_env = model.get_env()
    venv = build_venv(run, 1, seed, monitor=False)
    try:
        model.set_env(venv, force_reset=False)
        metrics = run_policy(model, venv, eval_steps, None, deterministic=True, seed=seed)
        return float(metrics.summary().forward_velocity)
    finally:
        model.set_env(training_env, force_reset=False)
        venv.close()


def objective(config: TuneConfig, trial: optuna.Trial) -> float:
    """Train and score one trial; raises ``optuna.TrialPruned`` when the pruner stops it.

    :param config: the study's shared settings
    :param trial: the trial (its sampler draws the hyperparameters here)
    :return: forward velocity of the last greedy evaluation, m/s
    """
    sampled = search_space(config.algo)(trial)
    run = config.prepare(sampled, trial.number)
    wrapper_keys = WRAPPER_KEYS.get(config.algo, ())
    trial.set_user_attr(HYPERPARAMS_ATTR, {k: v for k, v in sampled.items() if k not in wrapper_keys})
    trial.set_user_attr(WRAPPER_ATTR, run.settings.env_wrapper)
    budget = config.budget(run)
    n_envs = int(run.settings.n_envs or 1)
    venv = build_venv(run, n_envs, config.seed, monitor=False)
    try:
        agent = run.spec.build(venv, run.settings, config.seed, None)
        if not run.spec.learner:
            raise UsageError(f"--algo: {config.algo} does not learn; there is nothing to tune")

        def score(model: Any) -> float:
            return greedy_velocity(run, model, config.eval_steps, config.seed + EVAL_SEED_OFFSET)

        eval_every = max(1, budget // config.n_evaluations)
        callback = TrialEvalCallback(trial, score, eval_every, config.n_evaluations, config.verbose)
        agent.learn(total_timesteps=budget, callback=callback)  # type: ignore[attr-defined]
        if callback.pruned:
            raise optuna.TrialPruned(f"pruned at step {callback.last_step()}")
        # The last scheduled evaluation can fall short of the end (an action repeat's rounding).
        if callback.last_step() < callback.num_timesteps:
            callback.evaluate_now()
        return callback.evaluations[-1][1]
    finally:
        venv.close()
