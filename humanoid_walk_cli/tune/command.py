"""``humanoid-walk tune``: an Optuna study over an algo's search space, shared through a storage by
``-j`` local processes and by any number of machines running the same command, ending with the best
trial's hyperparameters written in the package's YAML format."""

from __future__ import annotations

import argparse
import dataclasses
import multiprocessing as mp
import pathlib
from dataclasses import dataclass
from typing import Any

from humanoid_walk_cli.parsing import UsageError, parse_key_values
from humanoid_walk_cli.study.storage import STORAGE_FORMS, Liveness, open_storage
from humanoid_walk_cli.tune.spaces import SEARCH_SPACES

SAMPLERS = ("tpe", "random")
PRUNERS = ("median", "none")


def add_tune_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``tune`` to the command line's subcommands.

    :param subparsers: the result of ``ArgumentParser.add_subparsers``
    :return: the new subparser
    """
    tune = subparsers.add_parser(
        "tune",
        help="Optuna hyperparameter search shared by processes and machines; best trial -> YAML",
        description="Tune an agent with Optuna. Every worker (-j processes here, and the same command on other "
        "machines) pulls trials from one study in --storage until the study's --n-trials are done.",
    )
    tune.add_argument("--algo", required=True, help=f"one of: {', '.join(SEARCH_SPACES)}")
    tune.add_argument("--env", default="HumanoidWalk-v0", help="the env id (default HumanoidWalk-v0)")
    tune.add_argument("--n-trials", type=int, default=20, help="trials of the whole study, all workers together")
    tune.add_argument(
        "--storage",
        default=None,
        help=f"where the study lives: {STORAGE_FORMS} (default: <log folder>/tune/studies.db)",
    )
    tune.add_argument("--study-name", default=None, help="the study (default: <algo>-<env>)")
    tune.add_argument("-j", "--jobs", type=int, default=1, help="worker processes on this machine (default 1)")
    tune.add_argument("-n", "--n-timesteps", type=int, default=None, help="agent steps per trial (default: YAML)")
    tune.add_argument("--n-evaluations", type=int, default=4, help="greedy evaluations per trial, for pruning")
    tune.add_argument("--eval-steps", type=int, default=1000, help="control steps per evaluation")
    tune.add_argument("--sampler", default="tpe", help=f"one of: {', '.join(SAMPLERS)}")
    tune.add_argument("--pruner", default="median", help=f"one of: {', '.join(PRUNERS)}")
    tune.add_argument("--n-startup-trials", type=int, default=5, help="trials before TPE and pruning start")
    tune.add_argument("--heartbeat", type=int, default=30, help="seconds between a running trial's signs of life")
    tune.add_argument(
        "--grace", type=int, default=None, help="a trial silent this long is stale (default 3x --heartbeat)"
    )
    tune.add_argument("--max-retry", type=int, default=3, help="times a stale trial is run again")
    tune.add_argument("--seed", type=int, default=0, help="seed of every trial's agent and envs")
    tune.add_argument("-f", "--log-folder", default="logs")
    tune.add_argument("-o", "--output", default=None, help="best YAML (default: <log folder>/tune/<study>/<algo>.yml)")
    tune.add_argument("--env-kwargs", nargs="+", metavar="KEY:VALUE", default=None, help="env keyword arguments")
    tune.add_argument(
        "--hyperparams", nargs="+", metavar="KEY:VALUE", default=None, help="fixed overrides the search leaves alone"
    )
    tune.add_argument("--verbose", type=int, default=0)
    return tune


@dataclass
class TunePlan:
    """Everything a worker process needs (it pickles into a spawned process).

    :param storage_url: the ``--storage`` argument
    :param study_name: the study
    :param liveness: heartbeat and retry settings
    :param config: the trials' shared settings
    :param n_trials: trials of the whole study
    :param sampler: ``"tpe"`` or ``"random"``
    :param pruner: ``"median"`` or ``"none"``
    :param n_startup_trials: trials before TPE models and the pruner prunes
    :param output: the best YAML
    """

    storage_url: str
    study_name: str
    liveness: Liveness
    config: Any
    n_trials: int
    sampler: str
    pruner: str
    n_startup_trials: int
    output: pathlib.Path

    def handle(self) -> Any:
        """The study handle of this process (its own storage connection, sampler and pruner)."""
        import optuna

        # Optuna logs every trial at INFO; the command prints its own line per trial.
        optuna.logging.set_verbosity(optuna.logging.WARNING)

        from humanoid_walk_cli.study.queue import StudyHandle

        sampler = (
            optuna.samplers.RandomSampler()
            if self.sampler == "random"
            # constant_liar: a worker's TPE counts the trials running elsewhere, so that workers
            # starting together do not all propose the same point.
            else optuna.samplers.TPESampler(n_startup_trials=self.n_startup_trials, constant_liar=True)
        )
        pruner = (
            optuna.pruners.NopPruner()
            if self.pruner == "none"
            else optuna.pruners.MedianPruner(n_startup_trials=self.n_startup_trials, n_warmup_steps=0)
        )
        storage = open_storage(self.storage_url, self.liveness)
        return StudyHandle(storage, self.study_name, self.liveness, sampler, pruner)


def plan_from_args(args: argparse.Namespace) -> TunePlan:
    """Check the arguments and make the plan.

    :param args: the parsed ``tune`` arguments
    :raises UsageError: bad input, naming the argument
    """
    from humanoid_walk_cli.tune.objective import TuneConfig

    if args.n_trials < 1:
        raise UsageError(f"--n-trials: must be >= 1, got {args.n_trials}")
    if args.jobs < 1:
        raise UsageError(f"-j/--jobs: must be >= 1, got {args.jobs}")
    if args.sampler not in SAMPLERS:
        raise UsageError(f"--sampler: unknown {args.sampler!r}; allowed: {', '.join(SAMPLERS)}")
    if args.pruner not in PRUNERS:
        raise UsageError(f"--pruner: unknown {args.pruner!r}; allowed: {', '.join(PRUNERS)}")
    if args.n_startup_trials < 0:
        raise UsageError(f"--n-startup-trials: must be >= 0, got {args.n_startup_trials}")
    config = TuneConfig(
        algo=args.algo,
        env_id=args.env,
        n_timesteps=args.n_timesteps,
        n_evaluations=args.n_evaluations,
        eval_steps=args.eval_steps,
        seed=args.seed,
        env_kwargs=parse_key_values(args.env_kwargs, "--env-kwargs"),
        hyperparams=parse_key_values(args.hyperparams, "--hyperparams"),
        log_folder=args.log_folder,
        verbose=args.verbose,
    )
    config.check()
    liveness = Liveness(args.heartbeat, args.grace if args.grace is not None else 3 * args.heartbeat, args.max_retry)
    study_name = args.study_name if args.study_name is not None else f"{args.algo}-{args.env}"
    if not study_name.strip():
        raise UsageError("--study-name: must not be empty")
    tune_dir = pathlib.Path(args.log_folder) / "tune"
    storage_url = args.storage
    if storage_url is None:
        tune_dir.mkdir(parents=True, exist_ok=True)
        storage_url = str(tune_dir / "studies.db")
    output = pathlib.Path(args.output) if args.output else tune_dir / study_name / f"{args.algo.replace('-', '_')}.yml"
    return TunePlan(
        storage_url,
        study_name,
        liveness,
        config,
        args.n_trials,
        args.sampler,
        args.pruner,
        args.n_startup_trials,
        output,
    )


def _queue_empty_trials(study: Any, n: int) -> int:
    # Empty parameters: the sampler draws every value when a worker claims the trial.
    for _ in range(n):
        study.enqueue_trial({})
    return n


def _work(plan: TunePlan) -> list[int]:
    """One worker: pull trials until the study is done.

    :param plan: the plan
    :return: the numbers of the trials this worker ran
    """
    import optuna

    from humanoid_walk_cli.study.queue import work
    from humanoid_walk_cli.tune.objective import objective

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        import torch

        torch.set_num_threads(1)  # the processes are the parallelism
    except ImportError:
        pass
    handle = plan.handle()

    def run(trial: optuna.Trial) -> float:
        try:
            value = objective(plan.config, trial)
        except optuna.TrialPruned as pruned:
            print(f"tune: trial {trial.number}: {pruned}", flush=True)
            raise
        print(f"tune: trial {trial.number}: {value:.3f} m/s", flush=True)
        return value

    return work(handle, run)


def _worker_main(plan: TunePlan) -> None:
    try:
        _work(plan)
    except KeyboardInterrupt:
        pass


def run_tune(args: argparse.Namespace) -> int:
    """Run ``tune``: join or create the study, work through it with ``-j`` processes, write the best.

    :param args: the parsed arguments
    :return: the exit code: 0 with a best trial written and the study done, 1 if no trial completed
        or the study is unfinished, 130 if interrupted
    """
    from humanoid_walk_cli.study.queue import UNFINISHED, counts, create_or_join, extend_queue
    from humanoid_walk_cli.tune.best import write_best

    plan = plan_from_args(args)
    handle = plan.handle()
    purpose = {"command": "tune", **dataclasses.asdict(plan.config)}
    # Where a worker logs and how verbose it is do not change what a trial measures.
    for private in ("log_folder", "verbose"):
        purpose.pop(private)
    study = create_or_join(handle, purpose, lambda s: _queue_empty_trials(s, plan.n_trials))
    size = extend_queue(study, plan.n_trials, _queue_empty_trials)
    from humanoid_walk_cli.records import env_aid_words

    run = plan.config.prepare({}, None)
    aid = env_aid_words(run.env_kwargs, run.settings.assist_curriculum is not None)
    print(
        f"tune: study {plan.study_name!r} in {plan.storage_url}: {size} trials of {plan.config.algo} on "
        f"{plan.config.env_id} ({aid}), {args.jobs} process(es) here"
    )
    try:
        if args.jobs == 1:
            _work(plan)
        else:
            ctx = mp.get_context("spawn")  # fresh interpreters: no forked PyBullet, torch or database state
            workers = [ctx.Process(target=_worker_main, args=(plan,)) for _ in range(args.jobs)]
            for worker in workers:
                worker.start()
            for worker in workers:
                worker.join()
    except KeyboardInterrupt:
        print("tune: interrupted; the running trials are queued again for the next worker")
        return 130
    study = handle.load()
    best = write_best(plan.output, plan.config, study)
    tally = ", ".join(f"{n} {state}" for state, n in sorted(counts(study).items()))
    if best is None:
        print(f"tune: no trial completed ({tally})")
        return 1
    print(f"tune: {tally}; best trial {best.number}: {best.value:.3f} m/s ({aid}); hyperparameters -> {plan.output}")
    if study.get_trials(deepcopy=False, states=UNFINISHED):
        # A worker process died before the study was done (its trials go stale and are rerun).
        print("tune: the study is not finished (a worker stopped early); run the command again to finish it")
        return 1
    return 0
