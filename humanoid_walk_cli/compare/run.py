"""``compare``: trains and evaluates every agent on every ground over several seeds, in parallel
processes, then writes ``forward_velocity.png``, ``results.md`` and ``results.csv`` (and leaves each
run's rl-zoo3 folder under ``logs/`` and its tensorboard run under ``tb/<env>/``)."""

from __future__ import annotations

import math
import multiprocessing as mp
import os
import pathlib
import platform
import signal
import sys
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field, replace
from typing import Any

from tqdm import tqdm

from humanoid_walk_cli.algos import ALGOS, get_algo
from humanoid_walk_cli.envs import COMPARE_ENV_IDS, check_env_id, make_env
from humanoid_walk_cli.ladder import DEFAULT_LEVELS, QUICK_LEVELS, pooled_ladders
from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_cli.records import INTERVALS_FILE, RunSummary, aid_words, read_intervals, run_aid_kp
from humanoid_walk_cli.results import rows, write_csv, write_markdown
from humanoid_walk_cli.train import PreparedRun, TrainConfig, execute, planned_control_steps, prepare


@dataclass
class CompareConfig:
    """One comparison.

    :param envs: env ids, one panel each
    :param algos: algo names
    :param seeds: runs per (env, algo), seeds 0 .. seeds-1
    :param fixed_seeds: runs of the fixed policies (random, hand-coded), which do not learn; None: ``seeds``
    :param control_steps: training budget of every run in control steps (the same simulated time for
        every agent, whatever its decision interval)
    :param jobs: parallel worker processes
    :param out: output folder
    :param interval_seconds: simulated seconds per forward-velocity interval
    :param eval_steps: control steps of deterministic evaluation after training
    :param env_kwargs: env keyword arguments for every run
    :param save_freq: agent steps between checkpoints of the learners (<= 0: only the final save)
    :param command: the command line, written into results.md
    :param ladder_levels: the aid ladder's kp levels each trained agent is evaluated at (empty: none)
    :param yaml_entries: algo -> the YAML entry its runs use instead of the env id's; ``{env}`` in it stands for
        the env id (``{"ppo": "{env}-residual"}``: PPO's residual over BalancedGait on each v1 ground)
    :param pretrained: algos whose shipped walker (``<pretrained_folder>/<algo>/<env>_<n>/``, the latest) is
        played beside the trained agents on every ground that has one, from the fixed policies' seeds
    :param pretrained_folder: the folder of shipped walkers
    :param pretrained_runs: algo -> the run number ``n`` of its shipped walker to play instead of the latest
    :param eval_freq: the learners' greedy evaluation every this many agent steps while they train (their curve
        drawn in ``eval_curve.png`` beside the fixed policies' and the shipped walkers' evaluations); 0: none
    :param fixed_control_steps: the fixed policies' budget (they learn nothing: a shorter run shows their level);
        None: ``control_steps``
    :param per_algo: algo -> settings of its runs over the comparison's (``PER_ALGO_KEYS``): ``control_steps`` (a
        DAgger student's labelled steps cost more than PPO's: the teacher acts and labels each), ``eval_freq``, and
        ``hyperparams`` (overrides of its YAML entry, as ``train --hyperparams``)
    """

    envs: Sequence[str] = COMPARE_ENV_IDS
    algos: Sequence[str] = tuple(ALGOS)
    seeds: int = 3
    fixed_seeds: int | None = None
    control_steps: int = 30_000
    jobs: int = 2
    out: str = "results/compare"
    interval_seconds: float = 10.0
    eval_steps: int = 1000
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    save_freq: int = 10_000
    command: str = ""
    ladder_levels: Sequence[float] = DEFAULT_LEVELS
    yaml_entries: dict[str, str] = field(default_factory=dict)
    pretrained: Sequence[str] = ()
    pretrained_folder: str = "pretrained"
    pretrained_runs: dict[str, int] = field(default_factory=dict)
    fixed_control_steps: int | None = None
    eval_freq: int = 0
    per_algo: dict[str, dict[str, Any]] = field(default_factory=dict)


#: What ``CompareConfig.per_algo`` may set for one agent.
PER_ALGO_KEYS = ("control_steps", "eval_freq", "hyperparams")


#: ``--quick``: every agent on both grounds, 2 seeds, 2,000 control steps (33 s simulated) per run.
QUICK = {
    "seeds": 2,
    "control_steps": 2000,
    "interval_seconds": 2.0,
    "eval_steps": 1000,
    "ladder_levels": QUICK_LEVELS,
}

#: ``--demo`` (``make demo``): the unaided v1 headline within 5 minutes on a 2-core machine whose bare PyBullet loop
#: runs 650 control steps/s (``compare.demo``): BalancedGait (the hand-made controller, no aid); a DAgger student
#: of it trained here (dagger.yml's HumanoidWalk-v1 with a small budget: 3 rounds of 3,000 labels, its best round
#: chosen on one episode of at most 10 s), which walks with no controller at run time; a short residual-PPO
#: training over BalancedGait (ppo.yml's HumanoidWalk-v1-residual: its learning curve); and the shipped DAgger
#: student (pretrained/dagger/HumanoidWalk-v1_3, 160k labels) and residual-PPO walker (pretrained/ppo, trained for
#: longer) played beside BalancedGait on the same reset seeds. Then the clip (``compare.demo.GIF_NAME``): the
#: teacher, the student trained here and the shipped student side by side. One seed of each learner, so that the
#: two fit the two cores side by side. Left out: the slippery ground, the other learners, the aided v0 comparison
#: (``compare`` without ``--demo``) and the aid ladder.
DEMO = {
    "envs": ("HumanoidWalk-v1",),
    "algos": ("balanced-gait", "dagger", "ppo"),
    "yaml_entries": {"ppo": "{env}-residual"},
    "pretrained": ("dagger", "ppo"),
    # BalancedGait's own student at the full budget beside it (run 2 is the residual walker's student, run 1 the
    # first, 100k-label student), and the latest residual PPO.
    "pretrained_runs": {"dagger": 3},
    "seeds": 1,
    "fixed_seeds": 2,  # BalancedGait and the shipped walkers on the same 2 reset seeds
    "control_steps": 12_000,
    "fixed_control_steps": 3_000,  # BalancedGait learns nothing: 50 s of walking shows its level
    "per_algo": {
        "dagger": {
            "control_steps": 9_000,  # labelled control steps: 3 rounds of 3,000
            "eval_freq": 0,  # it evaluates itself after every round (on eval_seeds) and keeps the best round
            "hyperparams": {"steps_per_round": 3_000, "eval_seeds": [500], "eval_max_steps": 600},
        }
    },
    "eval_freq": 6_000,  # residual PPO's learning curve: a greedy evaluation at 0, 6k and 12k steps
    "interval_seconds": 10.0,
    "eval_steps": 1000,
    "out": "results/demo",
    "ladder_levels": (),  # no aid on v1: the ladder (aid levels) is v0's story
}


def runs_of(config: CompareConfig) -> list[PreparedRun]:
    """Every (env, algo, seed) run, checked; the learners first so that the slow ones start early.

    :param config: the comparison
    :raises UsageError: bad input
    """
    if config.seeds < 1:
        raise UsageError(f"--seeds: must be >= 1, got {config.seeds}")
    if config.jobs < 1:
        raise UsageError(f"-j/--jobs: must be >= 1, got {config.jobs}")
    for env_id in config.envs:
        check_env_id(env_id)
    for algo in config.algos:
        get_algo(algo)
    for algo in config.yaml_entries:
        if algo not in config.algos:
            raise UsageError(f"--yaml-entry: {algo!r} is not one of the compared --algos {list(config.algos)}")
    for algo, settings in config.per_algo.items():
        get_algo(algo)
        unknown = sorted(set(settings) - set(PER_ALGO_KEYS))
        if unknown:
            raise UsageError(f"per_algo: {algo}: unknown setting(s) {unknown}; allowed: {', '.join(PER_ALGO_KEYS)}")
        if settings.get("control_steps", 1) < 1:
            raise UsageError(f"per_algo: {algo}'s control_steps must be >= 1, got {settings['control_steps']}")
    out = pathlib.Path(config.out)
    runs = [
        prepare(
            TrainConfig(
                algo=algo,
                env_id=env_id,
                control_steps=_budget_of(config, algo),
                seed=seed,
                log_folder=str(out / "logs"),
                tensorboard_log=str(out / "tb"),
                env_kwargs=dict(config.env_kwargs),
                hyperparams=dict(config.per_algo.get(algo, {}).get("hyperparams", {})),
                interval_seconds=config.interval_seconds,
                eval_steps=config.eval_steps,
                save_freq=config.save_freq,
                run_id=seed + 1,
                ladder_levels=list(config.ladder_levels) or None,
                yaml_entry=_entry_of(config, algo, env_id),
                eval_freq=_eval_freq_of(config, algo),
            )
        )
        for env_id in config.envs
        for algo in config.algos
        if get_algo(algo).supports(env_id)  # e.g. balanced-gait acts only in the v1 envs
        for seed in range(_seeds_of(config, algo))
    ]
    if not runs:
        raise UsageError(f"--algos/--envs: none of {list(config.algos)} acts in {list(config.envs)}")
    return sorted(runs, key=lambda r: not r.spec.learner)


def _entry_of(config: CompareConfig, algo: str, env_id: str) -> str | None:
    template = config.yaml_entries.get(algo)
    return None if template is None else template.replace("{env}", env_id)


def shipped_plays(config: CompareConfig) -> list[Any]:
    """The shipped walkers to play: each ``pretrained`` algo on every ground it was shipped for, from the
    fixed policies' seeds.

    :param config: the comparison
    :raises UsageError: an unknown algo, a fixed policy, or one shipped for none of the grounds
    """
    from humanoid_walk_cli.compare.shipped import ShippedPlay, has_shipped

    plays = []
    for algo in config.pretrained:
        if not get_algo(algo).learner:
            raise UsageError(f"--pretrained: {algo} is a fixed policy; nothing of it is shipped")
        run = config.pretrained_runs.get(algo, 0)
        envs = [e for e in config.envs if has_shipped(config.pretrained_folder, algo, e, run)]
        if not envs:
            which = f"run {run} of " if run else ""
            where = f"{config.pretrained_folder}/{algo}"
            raise UsageError(f"--pretrained: no shipped {which}{algo} for {list(config.envs)} under {where}")
        seeds = config.fixed_seeds if config.fixed_seeds is not None else config.seeds
        plays += [
            ShippedPlay(algo, e, config.pretrained_folder, s, config.eval_steps, config.interval_seconds, run)
            for e in envs
            for s in range(seeds)
        ]
    return plays


def _eval_freq_of(config: CompareConfig, algo: str) -> int:
    if not get_algo(algo).learner:
        return 0
    return int(config.per_algo.get(algo, {}).get("eval_freq", config.eval_freq))


def _budget_of(config: CompareConfig, algo: str) -> int:
    if "control_steps" in config.per_algo.get(algo, {}):
        return int(config.per_algo[algo]["control_steps"])
    if config.fixed_control_steps is not None and not get_algo(algo).learner:
        return config.fixed_control_steps
    return config.control_steps


def _seeds_of(config: CompareConfig, algo: str) -> int:
    if config.fixed_seeds is not None and not get_algo(algo).learner:
        return config.fixed_seeds
    return config.seeds


def _fixed_budget_text(config: CompareConfig) -> str:
    own = {a: s["control_steps"] for a, s in config.per_algo.items() if a in config.algos and "control_steps" in s}
    parts = [f"{algo}: {n}" for algo, n in own.items()]
    if config.fixed_control_steps is not None and config.fixed_control_steps != config.control_steps:
        parts.append(f"{config.fixed_control_steps} for the fixed policies")
    return f" ({'; '.join(parts)})" if parts else ""


def _seeds_text(config: CompareConfig) -> str:
    if config.fixed_seeds is None or config.fixed_seeds == config.seeds:
        return f"{config.seeds} seeds"
    return f"{config.seeds} seeds ({config.fixed_seeds} for the fixed policies)"


def _check_envs(runs: Sequence[PreparedRun]) -> None:
    # Build each distinct env once here, so a bad --env-kwargs fails before any worker starts.
    seen = set()
    for run in runs:
        key = (run.config.env_id, repr(sorted(run.env_kwargs.items())))
        if key in seen:
            continue
        seen.add(key)
        try:
            make_env(run.config.env_id, run.env_kwargs, None).close()
        except (TypeError, ValueError) as error:
            raise UsageError(f"--env-kwargs: the env rejects {run.env_kwargs}: {error}") from error


# ----------------------------------------------------------------------- worker processes
_queue: Any = None
_stop: Any = None


def _init_worker(queue: Any, stop: Any) -> None:
    global _queue, _stop
    _queue, _stop = queue, stop
    # Ctrl-C reaches the whole process group: the parent alone handles it and sets ``stop``, so
    # that every worker saves its model at its next step instead of dying mid-write.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import torch

    torch.set_num_threads(1)  # the jobs are the parallelism; more threads only contend for the cores


def _run_job(index: int, config: TrainConfig) -> RunSummary:
    # The config travels, not the prepared run: the registry's builders are closures, which do not pickle.
    return execute(prepare(config), report=lambda n: _queue.put((index, n)), should_stop=_stop.is_set)


def _play_job(index: int, play: Any) -> RunSummary:
    from humanoid_walk_cli.compare.shipped import play_shipped

    return play_shipped(play, report=lambda n: _queue.put((index, n)), should_stop=_stop.is_set)


# ----------------------------------------------------------------------- the comparison
def compare(config: CompareConfig) -> int:
    """Run the comparison and write its outputs.

    :param config: the comparison
    :return: the exit code: 0, 1 if some run failed, 130 if interrupted
    """
    runs = runs_of(config)
    plays = shipped_plays(config)
    _check_envs(runs)
    # A background job (nohup ... &) ignores SIGINT: let `kill <pid>` stop it as gracefully as Ctrl-C.
    previous_term = signal.signal(signal.SIGTERM, _interrupt)
    out = pathlib.Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    ctx = mp.get_context("spawn")  # a fresh interpreter per worker: no forked PyBullet or torch state
    queue, stop = ctx.Queue(), ctx.Event()
    summaries: list[RunSummary] = []
    failures: list[str] = []
    total = sum(planned_control_steps(r) for r in runs) + sum(p.eval_steps for p in plays)
    played = f" and {len(plays)} plays of shipped walkers ({', '.join(config.pretrained)})" if plays else ""
    tqdm.write(
        f"compare: {len(runs)} runs ({len(config.algos)} agents x {len(config.envs)} grounds x "
        f"{_seeds_text(config)}, {config.control_steps} control steps each{_fixed_budget_text(config)}){played} "
        f"on {config.jobs} processes "
        f"-> {out}"
    )
    bar = tqdm(total=total, unit="step", desc="compare", dynamic_ncols=True, smoothing=0.05)
    pool = ProcessPoolExecutor(config.jobs, mp_context=ctx, initializer=_init_worker, initargs=(queue, stop))
    futures: dict[Future[RunSummary], str] = {
        pool.submit(_run_job, i, r.config): f"{r.spec.name} on {r.config.env_id}, seed {r.config.seed}"
        for i, r in enumerate(runs)
    }
    for i, play in enumerate(plays, start=len(runs)):
        futures[pool.submit(_play_job, i, play)] = f"shipped {play.algo} on {play.env_id}, seed {play.seed}"
    pending = set(futures)
    interrupted = False
    try:
        while pending:
            done, pending = wait(pending, timeout=0.25, return_when=FIRST_COMPLETED)
            _drain(queue, bar)
            for future in done:
                _collect(future, futures[future], summaries, failures)
    except KeyboardInterrupt:
        interrupted = True
        stop.set()
        tqdm.write("compare: interrupted; the running jobs save their models and stop ...")
        for future in pending:
            future.cancel()
        for future in pending:
            if not future.cancelled():
                try:
                    _collect(future, futures[future], summaries, failures, timeout=120)
                except KeyboardInterrupt:
                    break
    finally:
        pool.shutdown(wait=not interrupted, cancel_futures=True)
        _drain(queue, bar)
        bar.close()
        signal.signal(signal.SIGTERM, previous_term)
    if interrupted:
        saved = [s.model_path for s in summaries if s.interrupted and s.model_path]
        for path in saved:
            tqdm.write(f"compare: last checkpoint kept at {path}")
        tqdm.write(f"compare: finished runs are under {out / 'logs'}; rerun compare for the figure and table")
        return 130
    if summaries:
        write_outputs(config, summaries)
    for failure in failures:
        tqdm.write(failure)
    return 1 if failures else 0


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def _drain(queue: Any, bar: tqdm) -> None:
    while True:
        try:
            _, n = queue.get_nowait()
        except Exception:  # queue.Empty (a multiprocessing queue raises the stdlib one)
            return
        bar.update(n)


def _collect(
    future: Future[RunSummary],
    name: str,
    summaries: list[RunSummary],
    failures: list[str],
    timeout: float | None = None,
) -> None:
    try:
        summary = future.result(timeout=timeout)
    except Exception as error:  # a crashed run must not take the others down: report it at the end
        failures.append(f"compare: {name} failed: {type(error).__name__}: {error}")
        tqdm.write(failures[-1])
        return
    summaries.append(summary)
    tqdm.write(run_line(summary, name))


def run_line(summary: RunSummary, name: str) -> str:
    """The console line of a finished run: what it measured, leaving out what it has not (a shipped walker was
    played, not trained here: no training interval, no training time).

    :param summary: the run's summary
    :param name: the run's display name
    """
    evaluation = summary.evaluation or {}
    parts = []
    if math.isfinite(summary.final_velocity):
        parts.append(f"final interval {summary.final_velocity:.2f} m/s")
    elif summary.control_steps == 0:
        parts.append("played, not trained")
    eval_v = evaluation.get("forward_velocity", math.nan)
    if math.isfinite(eval_v):
        walking = evaluation.get("walking_velocity", math.nan)
        falls = evaluation.get("falls", math.nan)
        eval_text = f"eval {eval_v:.2f} m/s falls counted"
        if math.isfinite(walking) and falls:
            eval_text += f" ({walking:.2f} m/s walking, {falls:.0f} fell)"
        parts.append(eval_text)
    distance = evaluation.get("mean_distance", math.nan)
    if math.isfinite(distance):
        parts.append(f"{distance:.1f} m / episode")
    if math.isfinite(summary.wall_time):
        parts.append(f"{summary.wall_time:.0f} s")
    state = "interrupted" if summary.interrupted else "done"
    return f"  {state}: {name} ({aid_words(run_aid_kp(summary))}): " + ", ".join(parts)


def machine() -> str:
    """A one-line description of this machine, for results.md."""
    return f"{platform.system()} {platform.machine()}, {os.cpu_count()} CPUs, Python {sys.version.split()[0]}"


def write_outputs(config: CompareConfig, summaries: Sequence[RunSummary]) -> list[pathlib.Path]:
    """The figure and the tables from the runs' records.

    :param config: the comparison
    :param summaries: the runs' summaries
    :return: the written files
    """
    from humanoid_walk_cli.compare.shipped import SHIPPED_SUFFIX
    from humanoid_walk_cli.plots import plot_forward_velocity  # matplotlib: only when there is a figure to draw

    out = pathlib.Path(config.out)
    labels = {name: spec.label for name, spec in ALGOS.items()}
    for algo in config.pretrained:
        run = config.pretrained_runs.get(algo, 0)
        where = f"{config.pretrained_folder}/{algo}" + (f"/<env>_{run}" if run else "")
        labels[f"{algo}{SHIPPED_SUFFIX}"] = f"{ALGOS[algo].label}, shipped ({where})"
    for algo, template in config.yaml_entries.items():
        labels[algo] = f"{ALGOS[algo].label} (YAML entry {template.replace('{env}', '<env>')})"
    keys = [*config.algos, *(f"{a}{SHIPPED_SUFFIX}" for a in config.pretrained)]
    order = {algo: k for k, algo in enumerate(keys)}
    ordered = sorted(summaries, key=lambda s: (list(config.envs).index(s.env_id), order.get(s.algo, 99), s.seed or 0))
    curves: dict[str, dict[str, list[tuple[list[float], list[float]]]]] = {e: {} for e in config.envs}
    for s in ordered:
        if s.algo.endswith(SHIPPED_SUFFIX):
            continue  # played, not trained here: no training curve
        run_dir = pathlib.Path(config.out) / "logs" / s.algo / f"{s.env_id}_{(s.seed or 0) + 1}"
        columns = read_intervals(run_dir / INTERVALS_FILE)
        curves[s.env_id].setdefault(labels[s.algo], []).append((columns["sim_time"], columns["forward_velocity"]))
    budget = (
        f"{_seeds_text(config)}, {config.control_steps} control steps "
        f"({config.control_steps / 60:.0f} s simulated) per run{_fixed_budget_text(config)}, "
        f"{config.interval_seconds:g} s intervals"
    )
    # Two lines in the figures: one, with per-agent budgets, runs past a figure's width.
    subtitle = budget.replace(" per run", "\nper run", 1)
    figure = plot_forward_velocity(curves, out / "forward_velocity.png", subtitle=subtitle)
    extra = [] if config.eval_freq <= 0 else [_eval_curve_figure(config, ordered, labels, out, subtitle)]
    header = "\n".join(
        [
            f"Command: `{config.command}`" if config.command else "",
            f"Budget: {budget}; evaluation: {config.eval_steps} deterministic control steps after training.",
            f"Shipped walkers played (not trained here), from the fixed policies' reset seeds: "
            f"{', '.join(config.pretrained)}." if config.pretrained else "",
            f"Machine: {machine()}, {config.jobs} parallel processes.",
        ]
    ).strip()
    table = rows(ordered, labels)
    written = [figure, *extra, write_csv(table, out / "results.csv")]
    ladders = pooled_ladders([s.ladder for s in ordered if s.ladder])
    ladder_section = ""
    if ladders:
        from humanoid_walk_cli.ladder.command import write_ladder_outputs
        from humanoid_walk_cli.ladder.report import ladder_markdown

        written += write_ladder_outputs(ladders, out, subtitle=f"after training; {budget}")
        ladder_section = "\n## How much help each agent needs: the aid ladder (episodes pooled over seeds)\n\n"
        ladder_section += ladder_markdown(ladders, labels)
    md = write_markdown(table, out / "results.md", header)
    if ladder_section:
        md.write_text(md.read_text() + ladder_section)
    return [*written, md]


def _eval_curve_figure(
    config: CompareConfig, ordered: Sequence[RunSummary], labels: dict[str, str], out: pathlib.Path, budget: str
) -> pathlib.Path:
    """``eval_curve.png``: each learner seed's greedy evaluations while it trained, beside the evaluations of the
    agents that did not train here (fixed policies, shipped walkers) as levels."""
    from humanoid_walk_cli.compare.shipped import SHIPPED_SUFFIX
    from humanoid_walk_cli.eval_curve import EVALUATIONS_FILE, read_evaluations
    from humanoid_walk_cli.plots import plot_eval_curves
    from humanoid_walk_cli.stats import bootstrap_ci

    curves: dict[str, dict[str, list[Any]]] = {e: {} for e in config.envs}
    flat: dict[str, dict[str, list[float]]] = {e: {} for e in config.envs}
    for s in ordered:
        run_dir = out / "logs" / s.algo / f"{s.env_id}_{(s.seed or 0) + 1}"
        columns = read_evaluations(run_dir / EVALUATIONS_FILE)
        if columns["control_steps"]:
            curves[s.env_id].setdefault(labels[s.algo], []).append(
                (columns["control_steps"], columns["mean_distance"], columns["falls"])
            )
        elif s.evaluation and (s.algo.endswith(SHIPPED_SUFFIX) or not get_algo(s.algo).learner):
            flat[s.env_id].setdefault(labels[s.algo], []).append(float(s.evaluation.get("mean_distance", "nan")))
    levels = {e: {label: float(bootstrap_ci(v)[0]) for label, v in d.items()} for e, d in flat.items()}
    subtitle = f"{budget};\none greedy episode per evaluation every {config.eval_freq} agent steps"
    return plot_eval_curves(curves, levels, out / "eval_curve.png", subtitle)


def with_quick(config: CompareConfig) -> CompareConfig:
    """``config`` with the ``--quick`` preset applied.

    :param config: the comparison
    """
    return replace(config, **QUICK)
