"""``compare --storage URL --study-name NAME``: the comparison's runs spread over processes and machines
through one Optuna study used as a work queue (``study.queue``). Each (env, algo, seed) run is a queued
trial; a worker runs it with ``train.execute`` and stores its summary and forward-velocity curve in
the trial, so every machine, once the queue is empty, writes the same merged table and figure with
``compare.run.write_outputs``, whichever machine ran which run."""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import multiprocessing as mp
from typing import Any

from humanoid_walk_cli.study.storage import STORAGE_FORMS, Liveness, open_storage

RUN_ATTR = "run"
SUMMARY_ATTR = "summary"
INTERVALS_ATTR = "intervals"


def add_queue_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--storage``, ``--study-name`` and ``--heartbeat`` to ``compare``.

    :param parser: the ``compare`` subparser
    """
    parser.add_argument(
        "--storage",
        default=None,
        help=f"share the runs with other processes or machines through an Optuna study: {STORAGE_FORMS}",
    )
    parser.add_argument("--study-name", default=None, help="the shared study (default: compare)")
    parser.add_argument("--heartbeat", type=int, default=30, help="seconds between a running run's signs of life")


def _json_safe(value: Any) -> Any:
    # Trial attributes are JSON: NaN is not, so it travels as null.
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_safe(v) for v in value]
    return value


def _nan(value: Any) -> Any:
    if value is None:
        return math.nan
    if isinstance(value, dict):
        return {k: _nan(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_nan(v) for v in value]
    return value


def _purpose(config: Any, run_configs: list[dict[str, Any]]) -> dict[str, Any]:
    # Workers join only a study made for the very same runs (algos, envs, seeds, budget, env arguments).
    digest = hashlib.sha1(json.dumps(run_configs, sort_keys=True, default=str).encode()).hexdigest()[:12]
    return {
        "command": "compare",
        "algos": list(config.algos),
        "envs": list(config.envs),
        "seeds": config.seeds,
        "control_steps": config.control_steps,
        "runs": digest,
    }


def run_trial_run(trial: Any) -> float:
    """A worker's objective: run the trial's (env, algo, seed) and store what it measured.

    :param trial: a claimed trial of the comparison's study
    :return: the run's greedy evaluation velocity (else its final training interval's; 0 if neither)
    """
    from humanoid_walk_cli.records import INTERVALS_FILE, aid_words, read_intervals, run_aid_kp
    from humanoid_walk_cli.train import TrainConfig, execute, prepare

    run = prepare(TrainConfig(**trial.user_attrs[RUN_ATTR]))
    summary = execute(run)
    if summary.interrupted:
        raise KeyboardInterrupt  # queued again by the worker loop, for the next worker
    trial.set_user_attr(SUMMARY_ATTR, _json_safe(dataclasses.asdict(summary)))
    trial.set_user_attr(INTERVALS_ATTR, _json_safe(read_intervals(run.run_dir / INTERVALS_FILE)))
    name = f"{summary.algo} on {summary.env_id}, seed {summary.seed}"
    aid = aid_words(run_aid_kp(summary))
    print(f"compare: trial {trial.number}: {name} ({aid}): final interval {summary.final_velocity:.2f} m/s", flush=True)
    for value in ((summary.evaluation or {}).get("forward_velocity", math.nan), summary.final_velocity):
        if not math.isnan(value):
            return float(value)
    return 0.0


def _work(storage_url: str, study_name: str, liveness: Liveness) -> None:
    import optuna
    import torch

    from humanoid_walk_cli.study.queue import StudyHandle, work

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    torch.set_num_threads(1)  # the processes are the parallelism
    try:
        work(StudyHandle(open_storage(storage_url, liveness), study_name, liveness), run_trial_run)
    except KeyboardInterrupt:
        pass


def merge(config: Any, study: Any) -> tuple[list[Any], list[str]]:
    """The runs' summaries from the study, their curves written back under ``<out>/logs`` where
    ``compare.run.write_outputs`` reads them, and the runs that failed.

    :param config: the comparison (``compare.CompareConfig``)
    :param study: its study
    """
    from optuna.trial import TrialState

    from humanoid_walk_cli.records import INTERVAL_FIELDS, INTERVALS_FILE, SUMMARY_FILE, RunSummary, write_summary
    from humanoid_walk_cli.train import TrainConfig, prepare

    summaries, failed = [], []
    for trial in study.get_trials(deepcopy=False):
        if trial.state != TrialState.COMPLETE:
            if trial.state == TrialState.FAIL and "error" in trial.user_attrs:
                failed.append(f"compare: trial {trial.number} failed: {trial.user_attrs['error']}")
            continue
        data = dict(trial.user_attrs[SUMMARY_ATTR])
        for key in ("final_velocity", "train", "evaluation"):
            data[key] = _nan(data[key])
        summary = RunSummary(**data)
        run_dir = prepare(TrainConfig(**trial.user_attrs[RUN_ATTR])).run_dir
        run_dir.mkdir(parents=True, exist_ok=True)
        columns = _nan(trial.user_attrs[INTERVALS_ATTR])
        rows = zip(*(columns[name] for name in INTERVAL_FIELDS))
        (run_dir / INTERVALS_FILE).write_text(
            ",".join(INTERVAL_FIELDS) + "\n" + "".join(",".join(map(str, row)) + "\n" for row in rows)
        )
        write_summary(run_dir / SUMMARY_FILE, summary)
        summaries.append(summary)
    return summaries, failed


def compare_on_study(config: Any, storage_url: str, study_name: str | None, heartbeat: int = 30) -> int:
    """Run ``compare``'s runs through a shared study, then write the merged outputs.

    :param config: the comparison (``compare.CompareConfig``; ``jobs`` processes work here)
    :param storage_url: the ``--storage`` argument
    :param study_name: the study (None: ``compare``)
    :param heartbeat: seconds between signs of life of a running run (stale after 3x)
    :return: 0, 1 if a run failed or none finished, 130 if interrupted
    """
    import optuna

    from humanoid_walk_cli.compare.run import _check_envs, runs_of, write_outputs
    from humanoid_walk_cli.study.queue import UNFINISHED, StudyHandle, counts, create_or_join

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    liveness = Liveness(heartbeat, 3 * heartbeat)
    name = study_name if study_name is not None else "compare"
    runs = runs_of(config)
    _check_envs(runs)  # compare's own check: a bad --env-kwargs is a usage error before any run starts
    run_configs = [dataclasses.asdict(r.config) for r in runs]
    handle = StudyHandle(open_storage(storage_url, liveness), name, liveness)

    def queue(study: Any) -> int:
        for run_config in run_configs:
            study.enqueue_trial({}, user_attrs={RUN_ATTR: run_config})
        return len(run_configs)

    create_or_join(handle, _purpose(config, run_configs), queue)
    print(f"compare: study {name!r} in {storage_url}: {len(runs)} runs, {config.jobs} process(es) here")
    try:
        if config.jobs == 1:
            _work(storage_url, name, liveness)
        else:
            ctx = mp.get_context("spawn")
            workers = [ctx.Process(target=_work, args=(storage_url, name, liveness)) for _ in range(config.jobs)]
            for worker in workers:
                worker.start()
            for worker in workers:
                worker.join()
    except KeyboardInterrupt:
        print("compare: interrupted; the running runs are queued again for the next worker")
        return 130
    study = handle.load()
    if study.get_trials(deepcopy=False, states=UNFINISHED):
        print("compare: interrupted; the unfinished runs stay queued for the next worker")
        return 130
    summaries, failed = merge(config, study)
    for line in failed:
        print(line)
    if not summaries:
        print(f"compare: study {name!r} holds no finished run")
        return 1
    written = write_outputs(config, summaries)
    tally = ", ".join(f"{n} {state}" for state, n in sorted(counts(study).items()))
    print(f"compare: {tally}; merged {len(summaries)} runs into {', '.join(str(p) for p in written)}")
    return 1 if failed else 0
