"""One training run of one agent on one env, laid out as rl-baselines3-zoo lays it out:
``<log_folder>/<algo>/<env>_<id>/`` holds the model zip, the Monitor CSVs, checkpoints, the config used
(``<env>/config.yml``, ``<env>/args.yml``) and this project's measured records (``intervals.csv``,
``summary.json``). Fixed policies (random, hand-coded) run through ``run_policy`` with the same records."""

from __future__ import annotations

import importlib
import inspect
import math
import pathlib
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

import yaml

from humanoid_walk_cli.algos import AlgoSpec, get_algo
from humanoid_walk_cli.envs import check_env_id, decision_interval, make_vec_env, normalise_env_kwargs
from humanoid_walk_cli.hyperparams import RunSettings, callback_chain, read_entry, settings
from humanoid_walk_cli.normalize import load_for_eval, stats_path, wrap_for_training
from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_cli.records import (
    INTERVALS_FILE,
    SUMMARY_FILE,
    RunSummary,
    summary_dict,
    write_intervals,
    write_summary,
)
from humanoid_walk_sb3.model_files import atomic_save

if TYPE_CHECKING:
    from stable_baselines3.common.vec_env import VecEnv

    from humanoid_walk_env.metrics import WalkingMetrics

# SB3, torch and tensorboard take seconds to import: they are imported inside the functions that
# build envs and agents, so that bad input is refused at once.
#: Agent steps when neither ``-n`` nor the agent's YAML gives a budget (one aided episode is 1,000).
DEFAULT_TIMESTEPS = 10_000
#: ``--eval-freq``'s evaluations reset with ``--seed`` plus this (apart from training's seeds).
EVAL_SEED_OFFSET = 30_000


def refuse_held_out_seeds(seeds: Any, what: str) -> None:
    """``humanoid_walk_env.seeds.refuse_held_out`` as a one-line usage error naming the option.

    :param seeds: the reset seeds a search, a tuning run or a best-model selection would use
    :param what: the option they come from
    """
    from humanoid_walk_env.seeds import refuse_held_out

    try:
        refuse_held_out(seeds, what)
    except ValueError as error:
        raise UsageError(str(error)) from None


@dataclass
class TrainConfig:
    """Everything one run needs.

    :param algo: an algo name of ``humanoid_walk_cli.algos.ALGOS``
    :param env_id: ``HumanoidWalk-v0`` or ``HumanoidWalkSlippery-v0``
    :param n_timesteps: training budget in agent steps (``learn``'s total_timesteps); None: the YAML's
    :param control_steps: training budget in control steps of simulated time instead (``compare`` uses
        it so that agents with different decision intervals get the same time); wins over n_timesteps
    :param seed: random seed of the agent and the envs, or None
    :param log_folder: the rl-zoo3 log folder
    :param tensorboard_log: the tensorboard folder (runs go in ``<folder>/<env>/<algo>_s<seed>_<k>``), or None
    :param env_kwargs: env keyword arguments on top of the defaults and the YAML's
    :param hyperparams: overrides of the YAML entry
    :param n_envs: parallel envs (None: the YAML's, else 1)
    :param vec_env: ``"dummy"`` or ``"subproc"``
    :param interval_seconds: simulated seconds per forward-velocity interval
    :param eval_steps: control steps of deterministic evaluation after training (0: none)
    :param save_freq: agent steps between checkpoints (<= 0: none)
    :param run_id: the ``<env>_<id>`` folder number; None: one more than the latest
    :param verbose: SB3's verbosity
    :param assist_curriculum: ``AssistCurriculum`` keyword arguments over the YAML's (``{}``: on with the
        YAML's or the defaults); None: as the YAML says (off without an ``assist_curriculum`` entry)
    :param ladder_levels: after the evaluation, run the aid ladder at these kp levels (one episode per
        env and level: ``humanoid_walk_cli.ladder``); None: no ladder
    :param yaml_entry: the agent's YAML entry to read (e.g. ``HumanoidWalk-v0-weaning``); None: ``env_id``'s
    :param eval_freq: a learner's greedy evaluation every this many agent steps during training, its curve in
        ``evaluations.csv`` and its best model kept (``eval_curve.GreedyEvalCallback``); 0: none
    :param eval_episodes: full episodes' worth of control steps per evaluation during training
    """

    algo: str
    env_id: str
    n_timesteps: int | None = None
    control_steps: int | None = None
    seed: int | None = None
    log_folder: str = "logs"
    tensorboard_log: str | None = None
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    hyperparams: dict[str, Any] = field(default_factory=dict)
    n_envs: int | None = None
    vec_env: str = "dummy"
    interval_seconds: float = 10.0
    eval_steps: int = 0
    save_freq: int = -1
    run_id: int | None = None
    verbose: int = 0
    assist_curriculum: dict[str, Any] | None = None
    yaml_entry: str | None = None
    ladder_levels: list[float] | None = None
    eval_freq: int = 0
    eval_episodes: int = 1


@dataclass
class PreparedRun:
    """A checked config, resolved against the agent's YAML entry.

    :param config: the config as given
    :param spec: the agent
    :param settings: the merged settings
    :param env_kwargs: the env's keyword arguments
    :param run_dir: the run's folder
    """

    config: TrainConfig
    spec: AlgoSpec
    settings: RunSettings
    env_kwargs: dict[str, Any]
    run_dir: pathlib.Path


def prepare(config: TrainConfig) -> PreparedRun:
    """Check the config and resolve it (no env is built yet).

    :param config: the run's config
    :raises UsageError: bad input, naming the argument
    """
    spec = get_algo(config.algo)
    check_env_id(config.env_id)
    if not spec.supports(config.env_id):
        raise UsageError(f"--env: {spec.name} acts only in {', '.join(spec.env_ids)}, got {config.env_id!r}")
    for name in ("n_timesteps", "control_steps"):
        value = getattr(config, name)
        if value is not None and value < 1:
            raise UsageError(f"-n/--n-timesteps: must be >= 1 step, got {value}")
    if config.eval_freq < 0:
        raise UsageError(f"--eval-freq: must be >= 0 agent steps (0: none), got {config.eval_freq}")
    if config.eval_episodes < 1:
        raise UsageError(f"--eval-episodes: must be >= 1, got {config.eval_episodes}")
    if config.eval_freq > 0 and config.seed is not None:
        # The evaluations pick the best model: a choice, which the held-out reset seeds never take part in.
        refuse_held_out_seeds(config.seed + EVAL_SEED_OFFSET, "--seed (--eval-freq evaluates on --seed + 30000)")
    if config.eval_steps < 0:
        raise UsageError(f"--eval-steps: must be >= 0, got {config.eval_steps}")
    if not config.interval_seconds > 0:
        raise UsageError(f"--interval: must be > 0 seconds, got {config.interval_seconds}")
    entry_name = config.yaml_entry or config.env_id
    entry = read_entry(spec.hyperparams_path(), entry_name)
    if config.yaml_entry is not None and not entry:
        raise UsageError(f"--yaml-entry: {spec.name}'s YAML has no entry {config.yaml_entry!r}")
    run_settings = settings(entry, spec.with_preset(config.hyperparams))
    run_settings.env_id = config.env_id
    if run_settings.env_wrapper is None:
        run_settings.env_wrapper = spec.default_wrapper
    env_kwargs = normalise_env_kwargs({**run_settings.env_kwargs, **config.env_kwargs})
    # No aid is added here: the env's default holds (no aid) unless the agent's YAML entry (every v0 entry
    # that needs the aid says so) or --env-kwargs asks for it.
    if config.n_envs is not None:
        run_settings.n_envs = config.n_envs
    if run_settings.n_envs is None:
        run_settings.n_envs = 1
    if run_settings.n_envs < 1:
        raise UsageError(f"--n-envs: must be >= 1, got {run_settings.n_envs}")
    if config.assist_curriculum is not None:
        run_settings.assist_curriculum = {**(run_settings.assist_curriculum or {}), **config.assist_curriculum}
    if run_settings.assist_curriculum is not None:
        make_curriculum(run_settings.assist_curriculum)  # bad settings are refused before any env is built
        if not env_kwargs.get("balance_assist", False):
            raise UsageError("--assist-curriculum: needs the aid to lower (--env-kwargs balance_assist:true)")
    if run_settings.callback is not None:
        if not spec.learner:
            raise UsageError(f"--hyperparams: callback: {spec.name} is a fixed policy and does not train")
        make_callbacks(run_settings.callback)  # bad names or arguments are refused before any env is built
    if run_settings.normalize is not None and not spec.learner:
        raise UsageError(f"--hyperparams: normalize: {spec.name} is a fixed policy; it acts on the raw observation")
    from stable_baselines3.common.utils import get_latest_run_id

    algo_dir = pathlib.Path(config.log_folder) / spec.name
    run_id = config.run_id if config.run_id is not None else get_latest_run_id(str(algo_dir), config.env_id) + 1
    return PreparedRun(config, spec, run_settings, env_kwargs, algo_dir / f"{config.env_id}_{run_id}")


def make_curriculum(kwargs: dict[str, Any]) -> Any:
    """An ``AssistCurriculum`` from its settings.

    :param kwargs: its keyword arguments
    :raises UsageError: an unknown or bad setting, named
    """
    import inspect

    from humanoid_walk_sb3.assist_curriculum import AssistCurriculum

    allowed = [p for p in inspect.signature(AssistCurriculum.__init__).parameters if p != "self"]
    unknown = [k for k in kwargs if k not in allowed]
    if unknown:
        raise UsageError(f"--assist-curriculum: unknown setting(s) {unknown}; allowed: {', '.join(allowed)}")
    try:
        return AssistCurriculum(**kwargs)
    except ValueError as error:
        raise UsageError(f"--assist-curriculum: {error}") from error


def _budget(run: PreparedRun, interval: int) -> int:
    """Training agent steps (summed over envs), from the control-step budget, -n, the YAML or the default."""
    if run.config.control_steps is not None:
        return max(1, math.ceil(run.config.control_steps / interval))
    if run.config.n_timesteps is not None:
        return int(run.config.n_timesteps)
    if run.settings.n_timesteps is not None:
        return int(run.settings.n_timesteps)
    return DEFAULT_TIMESTEPS


def planned_control_steps(run: PreparedRun) -> int:
    """Control steps the run will simulate (training and evaluation), for a progress bar's total.

    :param run: the prepared run
    """
    # An agent that holds each decision itself (NNDelayedQ on the plain env) counts its budget in decisions too.
    interval = _wrapper_interval(run.settings.env_wrapper) * int(run.settings.algo_kwargs.get("decision_interval", 1))
    ladder = len(run.config.ladder_levels or ()) * 1000  # at most: a full episode per level and env
    rollout = _rollout_steps(run)
    trained = math.ceil(_budget(run, interval) / rollout) * rollout
    return trained * interval + (run.config.eval_steps + ladder) * int(run.settings.n_envs or 1)


def _rollout_steps(run: PreparedRun) -> int:
    """Agent steps an on-policy learner collects per update (``n_steps`` x envs), 1 for any other agent. SB3's
    on-policy ``learn`` runs whole rollouts until it has at least the budget: PPO with 1024 steps on 2 envs takes
    24,576 steps for a budget of 24,000."""
    if run.spec.algo_class is None:
        return 1
    from stable_baselines3.common.on_policy_algorithm import OnPolicyAlgorithm

    module_name, _, class_name = run.spec.algo_class.rpartition(".")
    cls = getattr(importlib.import_module(module_name), class_name)
    if not (isinstance(cls, type) and issubclass(cls, OnPolicyAlgorithm)):
        return 1
    n_steps = run.settings.algo_kwargs.get("n_steps", inspect.signature(cls).parameters["n_steps"].default)
    return max(1, int(n_steps) * int(run.settings.n_envs or 1))


def _wrapper_interval(env_wrapper: Any) -> int:
    # Read from the spec without building an env (the progress bar needs it before the run starts).
    items = [env_wrapper] if isinstance(env_wrapper, (str, dict)) else list(env_wrapper or [])
    for item in items:
        if isinstance(item, dict):
            for kwargs in item.values():
                if isinstance(kwargs, dict) and "decision_interval" in kwargs:
                    return int(kwargs["decision_interval"])
    return 1


def _write_config(run: PreparedRun) -> None:
    config_dir = run.run_dir / run.config.env_id
    config_dir.mkdir(parents=True, exist_ok=True)
    used = {
        "algo": run.spec.name,
        "env_id": run.config.env_id,
        "policy": run.settings.policy,
        "n_timesteps": run.settings.n_timesteps,
        "env_wrapper": run.settings.env_wrapper,
        "env_kwargs": run.env_kwargs,
        "n_envs": run.settings.n_envs,
        **({"assist_curriculum": run.settings.assist_curriculum} if run.settings.assist_curriculum is not None else {}),
        # rl-zoo3's key, as written: enjoy, compare and ladder load <env>/vecnormalize.pkl when it is set.
        **({"normalize": run.settings.normalize_entry} if run.settings.normalize is not None else {}),
        **({"callback": run.settings.callback} if run.settings.callback is not None else {}),
        **run.settings.algo_kwargs,
    }
    (config_dir / "config.yml").write_text(yaml.safe_dump(used, sort_keys=False))
    (config_dir / "args.yml").write_text(yaml.safe_dump(asdict(run.config), sort_keys=False))


def build_venv(run: PreparedRun, n_envs: int, seed: int | None, monitor: bool) -> VecEnv:
    """The run's VecEnv (its Monitor CSVs in the run folder if ``monitor``).

    :param run: the prepared run
    :param n_envs: number of envs
    :param seed: seed of the first env
    :param monitor: write Monitor CSVs
    """
    try:
        return make_vec_env(
            run.config.env_id,
            run.env_kwargs,
            run.settings.env_wrapper,
            n_envs=n_envs,
            seed=seed,
            monitor_dir=str(run.run_dir) if monitor else None,
            vec_env=run.config.vec_env,
        )
    except (TypeError, ValueError) as error:
        if isinstance(error, UsageError):
            raise
        # The env or a wrapper rejected an argument (e.g. a negative friction): the user's input.
        raise UsageError(f"--env-kwargs/--hyperparams: the env rejects {run.env_kwargs}: {error}") from error


def _tb_run_dir(tb_root: str, name: str) -> str:
    from stable_baselines3.common.utils import get_latest_run_id

    # The same numbering SB3 gives its own runs (<name>_1, <name>_2, ...), so every agent lines up.
    return str(pathlib.Path(tb_root) / f"{name}_{get_latest_run_id(tb_root, name) + 1}")


def execute(
    run: PreparedRun,
    report: Callable[[int], Any] | None = None,
    should_stop: Callable[[], bool] | None = None,
    on_start: Callable[[], Any] | None = None,
) -> RunSummary:
    """Train (or, for a fixed policy, run), save, evaluate and write the records.

    Ctrl-C (KeyboardInterrupt) or ``should_stop`` ends training early; the model trained so far is
    saved in the run folder and the summary says ``interrupted``.

    :param run: the prepared run
    :param report: called with new control steps (progress), or None
    :param should_stop: polled every step, or None
    :param on_start: called once the agent is built, just before training starts
    :return: the run's summary (also in ``summary.json``)
    """
    from humanoid_walk_cli.progress import ProgressVecEnv

    config, spec = run.config, run.spec
    run.run_dir.mkdir(parents=True, exist_ok=True)
    _write_config(run)
    n_envs = int(run.settings.n_envs or 1)
    progress = ProgressVecEnv(build_venv(run, n_envs, config.seed, monitor=True), report, should_stop)
    venv: Any = progress
    if run.settings.normalize is not None:
        venv = wrap_for_training(progress, run.settings.normalize)
    interval = decision_interval(venv)
    agent_steps = _budget(run, interval)
    tb_root = None if config.tensorboard_log is None else str(pathlib.Path(config.tensorboard_log) / config.env_id)
    agent = spec.build(venv, run.settings, config.seed, tb_root)
    start = time.perf_counter()
    try:
        if spec.learner:
            trained = _train_learner(run, agent, venv, agent_steps, interval, on_start)
        else:
            trained = _run_fixed_policy(run, agent, venv, agent_steps * interval, tb_root, on_start)
    finally:
        wall_time = time.perf_counter() - start
        progress.flush()
        venv.close()
    counts = progress.control_steps, agent_steps, wall_time
    summary = _after_training(run, agent, trained, counts, report, should_stop)
    write_intervals(run.run_dir / INTERVALS_FILE, trained.metrics.intervals if trained.metrics is not None else [])
    write_summary(run.run_dir / SUMMARY_FILE, summary)
    return summary


def _after_training(run: PreparedRun, agent: Any, trained: _Trained, counts: tuple[int, int, float],
                    report: Callable[[int], Any] | None, should_stop: Callable[[], bool] | None,
                    ) -> RunSummary:  # fmt: skip
    """The curriculum's level recorded, the evaluation and the ladder (unless interrupted), and the summary.

    :param counts: control steps run, the agent-step budget, wall time (s)
    """
    config, metrics = run.config, trained.metrics
    reached = _curriculum_result(trained.curriculum)
    if reached is not None:
        _record_reached(run, reached)
    evaluation, ladder = None, None
    if config.eval_steps > 0 and not trained.interrupted:
        # A weaned agent is evaluated at the level its training ended at, not the one it started from.
        kp = None if reached is None else reached["final_kp"]
        evaluation = evaluate(run, agent, report, should_stop, assist_kp=kp)
    if config.ladder_levels and not trained.interrupted:
        ladder = ladder_after_training(run, agent, report, should_stop)
    return RunSummary(
        algo=run.spec.name,
        env_id=config.env_id,
        seed=config.seed,
        control_steps=counts[0],
        agent_steps=counts[1],
        wall_time=counts[2],
        interrupted=trained.interrupted,
        final_velocity=metrics.intervals[-1].forward_velocity if metrics and metrics.intervals else math.nan,
        train=summary_dict(metrics.summary()) if metrics is not None else {},
        evaluation=evaluation,
        model_path=trained.model_path,
        assist_curriculum=reached,
        ladder=ladder,
    )


@dataclass
class _Trained:
    """What training (or a fixed policy's run) left: its metrics, the saved model, the curriculum, a stop."""

    metrics: WalkingMetrics | None
    model_path: str | None = None
    curriculum: Any = None
    interrupted: bool = False


def _train_learner(run: PreparedRun, agent: Any, venv: Any, agent_steps: int, interval: int,
                   on_start: Callable[[], Any] | None) -> _Trained:  # fmt: skip
    """``learn`` with the run's callbacks, then the model (and its normalisation statistics) saved atomically."""
    from humanoid_walk_cli.progress import StopRequested
    from humanoid_walk_sb3 import WalkingMetricsCallback

    config = run.config
    callback = WalkingMetricsCallback(interval_seconds=config.interval_seconds)
    curriculum = None
    if run.settings.assist_curriculum is not None:
        # Each level's walker is kept: the last model may have lost its walk at a level it could not learn.
        curriculum = make_curriculum({"save_path": str(run.run_dir / "curriculum"), **run.settings.assist_curriculum})
    callbacks = [callback, *([curriculum] if curriculum is not None else []), *make_callbacks(run.settings.callback)]
    callbacks += _evaluation_callbacks(run, interval)
    interrupted = False
    try:
        # Inside the try: a Ctrl-C right after the "training" notice still saves the model.
        if on_start is not None:
            on_start()
        tb_name = f"{run.spec.name}_s{config.seed}"
        agent.learn(total_timesteps=agent_steps, callback=callbacks, tb_log_name=tb_name)
    except (KeyboardInterrupt, StopRequested):
        interrupted = True
    model_path = str(run.run_dir / f"{config.env_id}.zip")
    atomic_save(agent, model_path)  # a save cut short keeps the last model whole
    if run.settings.normalize is not None:
        # The running statistics the policy was trained on, where rl-zoo3 keeps them.
        atomic_save(venv, stats_path(run.run_dir, config.env_id))
    return _Trained(callback.metrics, model_path, curriculum, interrupted)


def _evaluation_callbacks(run: PreparedRun, interval: int) -> list[Any]:
    """The greedy evaluations while it trains (``--eval-freq``) and the checkpoints (``--save-freq``)."""
    from stable_baselines3.common.callbacks import CheckpointCallback

    config, out = run.config, []
    if config.eval_freq > 0:
        from humanoid_walk_cli.eval_curve import GreedyEvalCallback

        eval_seed = None if config.seed is None else config.seed + EVAL_SEED_OFFSET

        def make() -> Any:
            return build_venv(run, 1, eval_seed, monitor=False)

        out.append(GreedyEvalCallback(make, run.run_dir, config.eval_freq, config.eval_episodes, interval, eval_seed))
    if config.save_freq > 0:
        # With VecNormalize, each checkpoint keeps its statistics too (rl_model_vecnormalize_<n>_steps.pkl).
        every = max(config.save_freq // int(run.settings.n_envs or 1), 1)
        out.append(CheckpointCallback(every, str(run.run_dir), name_prefix="rl_model", save_vecnormalize=True))
    return out


def _run_fixed_policy(run: PreparedRun, agent: Any, venv: Any, control_steps: int, tb_root: str | None,
                      on_start: Callable[[], Any] | None) -> _Trained:  # fmt: skip
    """A fixed policy run for the budget's control steps (no model to save)."""
    from humanoid_walk_cli.progress import StopRequested
    from humanoid_walk_sb3 import run_policy

    config = run.config
    per_env = max(1, math.ceil(control_steps / int(run.settings.n_envs or 1)))
    log_dir = None if tb_root is None else _tb_run_dir(tb_root, f"{run.spec.name}_s{config.seed}")
    try:
        if on_start is not None:
            on_start()
        return _Trained(run_policy(agent, venv, per_env, log_dir, config.interval_seconds, True, config.seed))
    except (KeyboardInterrupt, StopRequested):
        return _Trained(None, interrupted=True)


def evaluate(
    run: PreparedRun,
    agent: Any,
    report: Callable[[int], Any] | None = None,
    should_stop: Callable[[], bool] | None = None,
    assist_kp: float | None = None,
) -> dict[str, float] | None:
    """Deterministic evaluation on fresh envs with their own seeds (``eval_steps`` control steps each);
    None if it was interrupted.

    :param run: the prepared run
    :param agent: the trained agent
    :param report: progress, or None
    :param should_stop: polled every step, or None
    :param assist_kp: evaluate at this aid level (``set_assist``, kd = kp / 10); None: the env's own
    """
    from humanoid_walk_cli.progress import ProgressVecEnv, StopRequested
    from humanoid_walk_sb3 import run_policy

    seed = None if run.config.seed is None else run.config.seed + 10_000
    # As many envs as in training: SB3's set_env refuses any other number.
    n_envs = int(run.settings.n_envs or 1)
    progress = ProgressVecEnv(build_venv(run, n_envs, seed, monitor=False), report, should_stop)
    venv = played_venv(run, progress)
    if assist_kp is not None:
        venv.env_method("set_assist", assist_kp, assist_kp / 10.0)
    if run.spec.learner:
        # SB3's way to point a learner at the fresh env (none writes into it).
        agent.set_env(venv)
    try:
        metrics = run_policy(agent, venv, run.config.eval_steps, None, run.config.interval_seconds, True, seed)
    except (KeyboardInterrupt, StopRequested):
        return None
    finally:
        progress.flush()
        venv.close()
    return summary_dict(metrics.summary())


def played_venv(run: PreparedRun, venv: VecEnv) -> VecEnv:
    """``venv`` as the trained learner plays it: with the run's saved VecNormalize statistics, frozen,
    when it trained with ``normalize`` (else ``venv`` itself).

    :param run: the prepared run (trained and saved)
    :param venv: a fresh VecEnv of the run
    """
    if run.settings.normalize is None or not run.spec.learner:
        return venv
    return load_for_eval(venv, stats_path(run.run_dir, run.config.env_id))


def make_callbacks(spec: Any) -> list[Any]:
    """The SB3 callbacks of an rl-zoo3 ``callback`` entry (e.g. ``baselines.residual_schedule.ResidualScaleSchedule``).

    :param spec: the entry's ``callback``, or None
    :raises UsageError: a name that cannot be imported, or arguments the class rejects
    """
    import importlib

    out = []
    for path, kwargs in callback_chain(spec) if spec is not None else []:
        module_name, _, name = path.rpartition(".")
        try:
            cls = getattr(importlib.import_module(module_name), name)
        except (ImportError, AttributeError, ValueError) as error:
            raise UsageError(f"callback: cannot import {path!r} ({error})") from error
        try:
            out.append(cls(**kwargs))
        except (TypeError, ValueError) as error:
            raise UsageError(f"callback: {path} rejects {kwargs}: {error}") from error
    return out


def _curriculum_result(curriculum: Any) -> dict[str, Any] | None:
    """What an ``AssistCurriculum`` reached (None without one, or before it started)."""
    if curriculum is None or not curriculum.state:
        return None
    state = curriculum.state
    return {
        "final_kp": float(state["kp"]),
        "lowest_walking_kp": float(state["lowest_met_kp"]),
        "start_kp": float(state["start_kp"]),
        "stages": int(state["stage"]),
        "history": [[int(step), float(kp)] for step, kp in state["history"]],
    }


def _record_reached(run: PreparedRun, reached: dict[str, Any]) -> None:
    """Add the aid level the curriculum reached to the run's ``config.yml`` (``enjoy`` and readers see it)."""
    path = run.run_dir / run.config.env_id / "config.yml"
    used = yaml.safe_load(path.read_text()) or {}
    used["assist_reached"] = {k: v for k, v in reached.items() if k != "history"}
    path.write_text(yaml.safe_dump(used, sort_keys=False))


def ladder_after_training(
    run: PreparedRun,
    agent: Any,
    report: Callable[[int], Any] | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> dict[str, Any] | None:
    """The trained agent's aid ladder (``run.config.ladder_levels``), one episode per env and level on
    fresh aided envs; None if it was interrupted.

    :param run: the prepared run
    :param agent: the trained agent
    :param report: progress, or None
    :param should_stop: polled every step, or None
    """
    from dataclasses import replace

    from humanoid_walk_cli.ladder import run_ladder
    from humanoid_walk_cli.progress import ProgressVecEnv, StopRequested

    seed = 20_000 if run.config.seed is None else run.config.seed + 20_000
    n_envs = int(run.settings.n_envs or 1)
    aided = replace(run, env_kwargs={**run.env_kwargs, "balance_assist": True})  # every level settable
    progress = ProgressVecEnv(build_venv(aided, n_envs, seed, monitor=False), report, should_stop)
    venv = played_venv(run, progress)
    prepare = agent.set_env if run.spec.learner else None
    try:
        ladder = run_ladder(
            agent, venv, run.config.ladder_levels or (), n_envs, seed, run.spec.name, run.config.env_id, prepare
        )
    except (KeyboardInterrupt, StopRequested):
        return None
    finally:
        progress.flush()
        venv.close()
    return ladder.to_dict()
