"""``humanoid-walk``: ``train``, ``enjoy`` and ``compare``, in rl-baselines3-zoo's style.

Bad input ends with argparse's one-line ``usage``/``error`` message and exit code 2, never a traceback.
"""

from __future__ import annotations

import argparse
import math
import shlex
import signal
import sys
from collections.abc import Sequence
from typing import Any

from humanoid_walk_cli.algos import ALGOS
from humanoid_walk_cli.compare.queue import add_queue_arguments
from humanoid_walk_cli.envs import COMPARE_ENV_IDS, ENV_IDS, LATEST_ENV_ID, VEC_ENVS
from humanoid_walk_cli.ladder.command import add_ladder_parser, run_ladder_command
from humanoid_walk_cli.parsing import UsageError, parse_key_values
from humanoid_walk_cli.records import aid_words, env_aid_words
from humanoid_walk_cli.robustness.cmd import add_robustness_parser, run_robustness_command
from humanoid_walk_cli.tune.command import add_tune_parser, run_tune
from humanoid_walk_cli.tune_gait import add_tune_gait_parser, run_tune_gait


def _add_env_kwargs(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--env-kwargs",
        nargs="+",
        metavar="KEY:VALUE",
        default=None,
        help="env keyword arguments, e.g. friction:0.1 balance_assist:false "
        "(default: the agent's YAML entry, else the env's own: no aid; v0's entries ask for the aid)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The command line's parser, with its three subcommands."""
    parser = argparse.ArgumentParser(
        prog="humanoid-walk",
        description="Train, watch and compare the humanoid walkers of the paper and their baselines.",
    )
    commands = "{train,enjoy,compare,tune,tune-gait,ladder,robustness}"
    sub = parser.add_subparsers(dest="command", required=True, metavar=commands)

    train = sub.add_parser("train", help="train one agent; logs/<algo>/<env>_<id>/ as rl-zoo3 lays it out")
    train.add_argument("--algo", required=True, help=f"one of: {', '.join(ALGOS)}")
    train.add_argument("--env", default=LATEST_ENV_ID, help=f"one of: {', '.join(ENV_IDS)}")
    train.add_argument(
        "-n",
        "--n-timesteps",
        type=int,
        default=None,
        help="training budget in agent steps (default: the agent's YAML n_timesteps)",
    )
    train.add_argument("--seed", type=int, default=0)
    train.add_argument("-f", "--log-folder", default="logs")
    train.add_argument("-tb", "--tensorboard-log", default=None, help="tensorboard folder (default: none)")
    _add_env_kwargs(train)
    train.add_argument(
        "--hyperparams",
        nargs="+",
        metavar="KEY:VALUE",
        default=None,
        help="override the agent's YAML, e.g. learning_rate:0.05 gamma:0.9",
    )
    train.add_argument(
        "--assist-curriculum",
        nargs="*",
        metavar="KEY:VALUE",
        default=None,
        help="lower the balance aid in stages while training (AssistCurriculum, docs/balance_aid.md), e.g. "
        "--assist-curriculum factor:0.75 min_episode_length:600 velocity_fraction:0.7",
    )
    train.add_argument(
        "--yaml-entry",
        default=None,
        metavar="NAME",
        help="the agent's hyperparameter entry to use (default: the env id's), e.g. HumanoidWalk-v0-weaning",
    )
    train.add_argument("--n-envs", type=int, default=None)
    train.add_argument("--vec-env", default="dummy", help=f"one of: {', '.join(VEC_ENVS)}")
    train.add_argument("--save-freq", type=int, default=-1, help="agent steps between checkpoints (-1: none)")
    train.add_argument("--eval-steps", type=int, default=1000, help="control steps of evaluation after training")
    train.add_argument(
        "--eval-freq",
        type=int,
        default=0,
        help="a learner's greedy evaluation every N agent steps while it trains: evaluations.csv, best_model.zip "
        "(0: none)",
    )
    train.add_argument("--eval-episodes", type=int, default=1, help="episodes per evaluation of --eval-freq")
    train.add_argument("--interval", type=float, default=10.0, help="seconds per forward-velocity interval")
    train.add_argument("--verbose", type=int, default=0)

    enjoy = sub.add_parser("enjoy", help="run a saved agent, print distance and velocity per episode")
    enjoy.add_argument("--algo", required=True, help=f"one of: {', '.join(ALGOS)}")
    enjoy.add_argument("--env", default=LATEST_ENV_ID, help=f"one of: {', '.join(ENV_IDS)}")
    enjoy.add_argument("-f", "--folder", default="logs", help="the log folder train wrote")
    enjoy.add_argument("--exp-id", type=int, default=0, help="run number (0: the latest)")
    enjoy.add_argument("--episodes", type=int, default=1)
    enjoy.add_argument(
        "--video", default=None, metavar="OUT.mp4|OUT.gif", help="record episode 0 (headless; .gif: a short clip)"
    )
    enjoy.add_argument("--stochastic", action="store_true", help="sample actions instead of the greedy ones")
    enjoy.add_argument(
        "--gait-cycle", default=None, metavar="OUT.png", help="draw hip, knee, ankle over the normalised stride"
    )
    enjoy.add_argument("--seed", type=int, default=0)
    enjoy.add_argument(
        "--load-best",
        action="store_true",
        help="play best_model.zip (with best_vecnormalize.pkl), the model an evaluation kept, instead of <env>.zip",
    )
    enjoy.add_argument(
        "--env-kwargs",
        nargs="+",
        metavar="KEY:VALUE",
        default=None,
        help="env keyword arguments over the ones the run was trained with, as in train, "
        "e.g. balance_assist:false friction:0.1",
    )

    comp = sub.add_parser("compare", help="every agent on both grounds over seeds: figure, results.md/.csv")
    comp.add_argument(
        "--envs", nargs="+", default=None, help=f"default: {' '.join(COMPARE_ENV_IDS)}; any of {' '.join(ENV_IDS)}"
    )
    comp.add_argument("--algos", nargs="+", default=None, help=f"'all' or some of: {' '.join(ALGOS)}")
    comp.add_argument("--seeds", type=int, default=None, help="runs per agent and ground (default 3)")
    comp.add_argument(
        "-n",
        "--n-timesteps",
        type=int,
        default=None,
        help="control steps (1/60 s) of training per run, the same for every agent (default 30000)",
    )
    comp.add_argument("-j", "--jobs", type=int, default=2, help="parallel processes (default 2)")
    comp.add_argument(
        "-o", "--out", default=None, help="output folder (default results/compare, --quick: results/quick)"
    )
    comp.add_argument("--interval", type=float, default=None, help="seconds per velocity interval (default 10)")
    comp.add_argument("--eval-steps", type=int, default=None, help="control steps of evaluation (default 1000)")
    _add_env_kwargs(comp)
    comp.add_argument(
        "--ladder-levels",
        nargs="+",
        default=None,
        metavar="KP",
        help="aid ladder after training, kp levels in N m (default 1500 1000 600 400 200 100 50 0; --quick: "
        "1500 400 0; 'none': no ladder)",
    )
    comp.add_argument(
        "--robustness",
        default=None,
        choices=("tiny", "quick", "full"),
        help="after training, every agent's first seed through the robustness protocol of this preset, no aid "
        "unless --env-kwargs says assist:true (robustness.md/.csv/.png in the output folder; docs/robustness.md)",
    )
    comp.add_argument(
        "--quick",
        action="store_true",
        help="preset: 2 seeds x 2000 control steps, 2 s intervals (a few minutes on 2 cores)",
    )
    comp.add_argument(
        "--demo",
        action="store_true",
        help="preset of `make demo`: on HumanoidWalk-v1 with no aid, BalancedGait, a DAgger student of it trained here "
        "(9,000 labels) and a short residual-PPO training over it (seed 0 each), the shipped DAgger student and "
        "residual-PPO walker on BalancedGait's seeds, then a GIF of the teacher and the students side by side; prints "
        "this machine's bare-loop speed beside the wall time (sized for 5 minutes at a bare loop of 650 steps/s)",
    )
    comp.add_argument(
        "--yaml-entry",
        nargs="+",
        default=None,
        metavar="ALGO:ENTRY",
        help="an agent's YAML entry instead of the env id's; {env} stands for the env id, e.g. "
        "ppo:{env}-residual (PPO's residual over BalancedGait on each v1 ground)",
    )
    comp.add_argument(
        "--pretrained",
        nargs="+",
        default=None,
        metavar="ALGO",
        help="also play these agents' shipped walkers (the latest <folder>/<algo>/<env>_<n>, not trained here) "
        "on the fixed policies' seeds, e.g. ppo",
    )
    comp.add_argument("--pretrained-folder", default="pretrained", help="the shipped walkers' folder")
    comp.add_argument(
        "--eval-freq",
        type=int,
        default=None,
        help="the learners' greedy evaluation every N agent steps while they train: eval_curve.png (default: none)",
    )
    add_queue_arguments(comp)  # --storage/--study-name: the runs shared through an Optuna study
    add_tune_parser(sub)
    add_tune_gait_parser(sub)
    add_ladder_parser(sub)
    add_robustness_parser(sub)
    _add_defaults_and_examples(parser, sub)
    return parser


#: One example per subcommand, shown at the end of its --help.
EXAMPLES: dict[str, str] = {
    "train": "humanoid-walk train --algo ppo --env HumanoidWalk-v2 -n 1000000 -tb tb   # from scratch, no aid\n"
    "  humanoid-walk train --algo ppo --env HumanoidWalk-v1 --yaml-entry HumanoidWalk-v1-residual   # over "
    "BalancedGait",
    "enjoy": "humanoid-walk enjoy --algo ppo --env HumanoidWalk-v1 -f pretrained --video walk.gif",
    "compare": "humanoid-walk compare --quick   # every agent, 2 seeds, a few minutes",
    "tune": "humanoid-walk tune --algo tree-q --env HumanoidWalk-v0 --n-trials 40 -n 4000 -j 2",
    "ladder": "humanoid-walk ladder --algo hand-coded --env HumanoidWalk-v0",
    "robustness": "humanoid-walk robustness --algo balanced-gait --env HumanoidWalk-v1 --preset quick",
}


class _HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Keeps the examples' line breaks and shows each option's default (unless its help already says it)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        hidden = action.default is None or action.default is False or action.default == argparse.SUPPRESS
        if "default" in text or hidden or not action.option_strings:
            return text
        return f"{text} (default: %(default)s)" if text else "(default: %(default)s)"


def _add_defaults_and_examples(parser: argparse.ArgumentParser, sub: argparse._SubParsersAction) -> None:
    parser.formatter_class = _HelpFormatter
    parser.epilog = "examples:\n  " + "\n  ".join(e.split("\n")[0] for e in EXAMPLES.values())
    for name, subparser in sub.choices.items():
        subparser.formatter_class = _HelpFormatter
        if name in EXAMPLES:
            subparser.epilog = "example:\n  " + EXAMPLES[name]


def _train(args: argparse.Namespace) -> int:
    from humanoid_walk_cli.train import TrainConfig, execute, planned_control_steps, prepare

    run = prepare(
        TrainConfig(
            algo=args.algo,
            env_id=args.env,
            n_timesteps=args.n_timesteps,
            seed=args.seed,
            log_folder=args.log_folder,
            tensorboard_log=args.tensorboard_log,
            env_kwargs=parse_key_values(args.env_kwargs, "--env-kwargs"),
            hyperparams=parse_key_values(args.hyperparams, "--hyperparams"),
            n_envs=args.n_envs,
            vec_env=args.vec_env,
            interval_seconds=args.interval,
            eval_steps=args.eval_steps,
            save_freq=args.save_freq,
            verbose=args.verbose,
            assist_curriculum=None
            if args.assist_curriculum is None
            else parse_key_values(args.assist_curriculum, "--assist-curriculum"),
            yaml_entry=args.yaml_entry,
            eval_freq=args.eval_freq,
            eval_episodes=args.eval_episodes,
        )
    )
    import torch  # after the input checks: it takes seconds to import
    from tqdm import tqdm

    # The nets are tiny: a second thread only contends with the simulator for the shared cores.
    torch.set_num_threads(1)
    # A background job (nohup ... &) ignores SIGINT: let `kill <pid>` save the model as Ctrl-C does.
    signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)

    def started() -> None:
        # Flushed at once: a wrapper script (or the tests) waits for this line to know training runs.
        aid = env_aid_words(run.env_kwargs, run.settings.assist_curriculum is not None)
        tqdm.write(f"train: training {run.spec.name} on {run.config.env_id} ({aid}) -> {run.run_dir}")
        sys.stdout.flush()

    try:
        with tqdm(total=planned_control_steps(run), unit="step", desc=run.spec.name, dynamic_ncols=True) as bar:
            summary = execute(run, report=bar.update, on_start=started)
    except KeyboardInterrupt:
        print(f"train: interrupted before training started; nothing saved in {run.run_dir}")
        return 130
    if summary.interrupted:
        where = summary.model_path or "(a fixed policy has no model)"
        print(f"train: interrupted after {summary.control_steps} control steps; last checkpoint: {where}")
        return 130
    print(
        f"train: {summary.control_steps} control steps in {summary.wall_time:.0f} s; final interval "
        f"{summary.final_velocity:.2f} m/s ({aid_words(summary.train.get('assist_kp', math.nan))})"
    )
    if summary.evaluation:
        e = summary.evaluation
        # An evaluation shorter than an episode ends none: say so rather than print nan.
        if math.isnan(e["mean_distance"]):
            episodes = "no episode ended within --eval-steps"
        else:
            before = e.get("mean_distance_before_fall", math.nan)
            episodes = f"{e['mean_distance']:.1f} m per episode ({before:.1f} m before the fall)"
        print(
            f"train: evaluation ({aid_words(e.get('assist_kp', math.nan))}) {e['forward_velocity']:.2f} m/s, "
            f"{episodes}, {e['falls_per_min']:.1f} falls/min"
        )
    print(f"train: saved {summary.model_path or run.run_dir}")
    return 0


def _raise_keyboard_interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def _enjoy(args: argparse.Namespace) -> int:
    from humanoid_walk_cli.enjoy import watch

    results = watch(
        args.folder,
        args.algo,
        args.env,
        args.episodes,
        args.exp_id,
        args.video,
        deterministic=not args.stochastic,
        seed=args.seed,
        env_kwargs=parse_key_values(args.env_kwargs, "--env-kwargs"),
        gait_cycle=args.gait_cycle,
        load_best=args.load_best,
    )
    for k, r in enumerate(results):
        end = "fell" if r.fell else "time limit"
        print(f"episode {k}: distance {r.distance:.2f} m, velocity {r.velocity:.2f} m/s, {r.length} steps ({end})")
        if r.gait is not None:
            print(f"  gait: {r.gait.describe()}")
    if args.video:
        print(f"enjoy: video of episode 0 written to {args.video}")
    if args.gait_cycle:
        print(f"enjoy: gait cycle written to {args.gait_cycle}")
    return 0


def _compare(args: argparse.Namespace, argv: Sequence[str]) -> int:
    from humanoid_walk_cli.compare.run import DEMO, QUICK, CompareConfig, compare

    if args.quick and args.demo:
        raise UsageError("--quick and --demo are two presets: give one of them")
    if args.demo:
        base = CompareConfig(**DEMO)
    else:
        base = CompareConfig(**QUICK, out="results/quick") if args.quick else CompareConfig()
    algos = args.algos or list(base.algos)
    if algos == ["all"]:
        algos = list(ALGOS)
    config = CompareConfig(
        envs=args.envs or list(base.envs),
        algos=algos,
        seeds=args.seeds if args.seeds is not None else base.seeds,
        fixed_seeds=None if args.seeds is not None else base.fixed_seeds,
        control_steps=args.n_timesteps if args.n_timesteps is not None else base.control_steps,
        jobs=args.jobs,
        out=args.out or base.out,
        interval_seconds=args.interval if args.interval is not None else base.interval_seconds,
        eval_steps=args.eval_steps if args.eval_steps is not None else base.eval_steps,
        env_kwargs=parse_key_values(args.env_kwargs, "--env-kwargs"),
        command="humanoid-walk " + shlex.join(argv),
        ladder_levels=_ladder_levels(args.ladder_levels, base.ladder_levels),
        yaml_entries=_yaml_entries(args.yaml_entry) if args.yaml_entry is not None else dict(base.yaml_entries),
        pretrained=list(args.pretrained) if args.pretrained is not None else list(base.pretrained),
        pretrained_folder=args.pretrained_folder,
        pretrained_runs=dict(base.pretrained_runs) if args.pretrained is None else {},  # --pretrained: the latest
        fixed_control_steps=base.fixed_control_steps if args.n_timesteps is None else None,
        eval_freq=args.eval_freq if args.eval_freq is not None else base.eval_freq,
        per_algo=_per_algo(algos, base.per_algo, args),
    )
    if config.control_steps < 1:
        raise UsageError(f"-n/--n-timesteps: must be >= 1 control step, got {config.control_steps}")
    if args.storage is not None:
        from humanoid_walk_cli.compare.queue import compare_on_study

        if config.pretrained:
            raise UsageError("--pretrained: not with --storage (a shared study queues training runs only)")

        return compare_on_study(config, args.storage, args.study_name, args.heartbeat)
    if args.demo:
        from humanoid_walk_cli.compare.demo import run_demo

        code = run_demo(config)  # the comparison timed against this machine's bare loop, then the clip
    else:
        code = compare(config)
    if code == 0:
        print(
            f"compare: wrote {config.out}/forward_velocity.png, results.md, results.csv; "
            f"tensorboard --logdir {config.out}/tb"
        )
    if code == 0 and args.robustness is not None:
        _compare_robustness(config, args.robustness)
    return code


def _compare_robustness(config: Any, preset: str) -> None:
    """The robustness protocol over the comparison's first seed of every agent (run 1 of its log folder)."""
    import pathlib

    from humanoid_walk_cli.envs import normalise_env_kwargs
    from humanoid_walk_cli.robustness.cmd import robustness_of, write_robustness_outputs
    from humanoid_walk_cli.robustness.protocol import PRESETS

    overrides = normalise_env_kwargs(config.env_kwargs)
    results = []
    for env_id in config.envs:
        algos = [a for a in config.algos if ALGOS[a].supports(env_id)]
        folder = str(pathlib.Path(config.out) / "logs")
        results += robustness_of(algos, env_id, PRESETS[preset], folder, 1, overrides, config.jobs)
    aid = "aided" if overrides.get("balance_assist") else "no aid"
    header = f"Command: `{config.command}` (the robustness of each agent's first seed, after training)"
    written = write_robustness_outputs(results, PRESETS[preset], pathlib.Path(config.out), header, aid)
    print(f"compare: wrote {', '.join(str(p) for p in written)}")


def _per_algo(algos: Sequence[str], per_algo: dict[str, Any], args: argparse.Namespace) -> dict[str, Any]:
    """A preset's per-agent settings for the agents compared, less the budget where -n gives one and the
    evaluation frequency where --eval-freq does."""
    given = {"control_steps": args.n_timesteps, "eval_freq": args.eval_freq}
    return {
        algo: {key: value for key, value in settings.items() if given.get(key) is None}
        for algo, settings in per_algo.items()
        if algo in algos
    }


def _yaml_entries(given: list[str]) -> dict[str, str]:
    """``["ppo:{env}-residual"]`` -> ``{"ppo": "{env}-residual"}`` (the entry kept as typed, not parsed as YAML).

    :param given: the ``--yaml-entry`` words
    :raises UsageError: a word without ``ALGO:ENTRY``
    """
    out = {}
    for item in given:
        algo, sep, entry = item.partition(":")
        if not sep or not algo or not entry:
            raise UsageError(f"--yaml-entry: expected ALGO:ENTRY (e.g. ppo:{{env}}-residual), got {item!r}")
        out[algo] = entry
    return out


def _ladder_levels(given: list[str] | None, default: Sequence[float]) -> list[float]:
    from humanoid_walk_cli.ladder import check_levels

    if given is None:
        return list(default)
    if [g.lower() for g in given] == ["none"]:
        return []
    return check_levels(given, "--ladder-levels")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``humanoid-walk`` console script.

    :param argv: the arguments (default: ``sys.argv[1:]``)
    :return: the exit code
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    args = parser.parse_args(argv)
    subparser = parser._subparsers._group_actions[0].choices[args.command]  # type: ignore[union-attr]
    try:
        if args.command == "train":
            return _train(args)
        if args.command == "enjoy":
            return _enjoy(args)
        if args.command == "tune":
            return run_tune(args)
        if args.command == "tune-gait":
            return run_tune_gait(args)
        if args.command == "ladder":
            return run_ladder_command(args)
        if args.command == "robustness":
            return run_robustness_command(args, argv)
        return _compare(args, argv)
    except UsageError as error:
        subparser.error(str(error))  # prints usage and the one-line message, exits with code 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
