"""``humanoid-walk robustness``: fixed policies and trained agents (``train``'s log folder or ``pretrained/``)
through the robustness protocol; writes ``robustness.md``, ``robustness.csv`` and ``robustness.png``."""

from __future__ import annotations

import argparse
import pathlib
import time
from collections.abc import Sequence
from typing import Any

from humanoid_walk_cli.algos import ALGOS, get_algo
from humanoid_walk_cli.envs import ENV_IDS, check_env_id, normalise_env_kwargs
from humanoid_walk_cli.parsing import UsageError, parse_key_values
from humanoid_walk_cli.robustness.protocol import DIRECTIONS, PRESETS, SENSOR_CONDITIONS, Protocol, with_overrides
from humanoid_walk_cli.robustness.runner import AgentSpec, TrialResult, run_protocol


def add_robustness_parser(sub: Any) -> None:
    """Add the ``robustness`` subcommand.

    :param sub: the subparsers of the main parser
    """
    p = sub.add_parser(
        "robustness", help="pushes, unseen friction, slopes and ice for each agent: survival tables and a plot"
    )
    p.add_argument("--algo", nargs="+", required=True, help=f"one or more of: {', '.join(ALGOS)}")
    p.add_argument("--env", default="HumanoidWalk-v1", help=f"one of: {', '.join(ENV_IDS)}")
    p.add_argument("-f", "--folder", default="logs", help="the log folder train wrote, or pretrained (learners)")
    p.add_argument("--exp-id", type=int, default=0, help="run number (0: the latest)")
    p.add_argument("--preset", default="full", choices=sorted(PRESETS), help="the protocol (default: full)")
    p.add_argument("--seeds", type=int, nargs="+", default=None, help="reset seeds (default: the preset's)")
    p.add_argument("--directions", nargs="+", default=None, help=f"push directions: {', '.join(DIRECTIONS)}")
    p.add_argument("--impulses", type=float, nargs="+", default=None, help="push impulses, N s (over 0.2 s)")
    p.add_argument("--phases", type=float, nargs="+", default=None, help="gait phases to push at, in [0, 1)")
    p.add_argument("--frictions", type=float, nargs="+", default=None, help="ground frictions from the start")
    p.add_argument("--slopes", type=float, nargs="+", default=None, help="ground slopes, degrees (+ uphill)")
    p.add_argument(
        "--sensors", nargs="+", default=None, metavar="NAME",
        help=f"sensor conditions on the nominal ground (none by default): {', '.join(SENSOR_CONDITIONS)}",
    )  # fmt: skip
    p.add_argument("-j", "--jobs", type=int, default=1, help="worker processes, one seed each (default 1)")
    p.add_argument("-o", "--out", default="robustness", help="output folder (default: robustness)")
    p.add_argument(
        "--hyperparams", nargs="+", metavar="KEY:VALUE", default=None,
        help="a fixed policy's settings over its YAML entry, e.g. recovery:true (BalancedGait's push recovery)",
    )  # fmt: skip
    p.add_argument(
        "--env-kwargs", nargs="+", metavar="KEY:VALUE", default=None,
        help="env keyword arguments over the run's (the aid is off unless assist:true)",
    )  # fmt: skip


def protocol_of(args: argparse.Namespace) -> Protocol:
    """The preset with the command line's settings over it.

    :param args: the parsed arguments
    :raises UsageError: a bad setting
    """
    try:
        return with_overrides(
            PRESETS[args.preset], seeds=args.seeds, directions=args.directions, impulses=args.impulses,
            phases=args.phases, frictions=args.frictions, slopes=args.slopes, sensors=args.sensors,
        )  # fmt: skip
    except TypeError as error:
        raise UsageError(f"robustness: {error}") from error


def robustness_of(
    algos: Sequence[str], env_id: str, protocol: Protocol, folder: str = "logs", exp_id: int = 0,
    overrides: dict[str, Any] | None = None, jobs: int = 1, hyperparams: dict[str, Any] | None = None,
) -> list[TrialResult]:  # fmt: skip
    """Every agent's episodes.

    :param algos: algo names
    :param env_id: the env id
    :param protocol: the protocol
    :param folder: the log folder (learners)
    :param exp_id: the run number
    :param overrides: env kwargs
    :param jobs: worker processes
    :param hyperparams: fixed policies' settings over their YAML entries
    """
    out: list[TrialResult] = []
    for algo in algos:
        spec = AgentSpec(algo, env_id, folder, exp_id, dict(overrides or {}), hyperparams=dict(hyperparams or {}))
        out += run_protocol(spec, protocol, jobs, report=_progress(algo, len(protocol.seeds)))
    return out


def _progress(algo: str, seeds: int):
    started = time.monotonic()
    return lambda k: print(f"robustness: {algo}: seed {k}/{seeds} ({time.monotonic() - started:.0f} s)", flush=True)


def write_robustness_outputs(
    results: Sequence[TrialResult], protocol: Protocol, out: pathlib.Path, header: str = "", aid: str = "no aid"
) -> list[pathlib.Path]:
    """``robustness.md``, ``.csv`` and ``.png`` in ``out``.

    :param results: every agent's episodes
    :param protocol: the protocol
    :param out: the folder
    :param header: lines above the tables (the command, the machine)
    :param aid: the aid level, in words
    """
    from humanoid_walk_cli.robustness.report import plot_robustness, robustness_markdown, write_robustness_csv

    out.mkdir(parents=True, exist_ok=True)
    labels = {name: spec.label for name, spec in ALGOS.items()}
    md = out / "robustness.md"
    md.write_text((header + "\n\n" if header else "") + robustness_markdown(results, protocol, labels, aid))
    csv_path = write_robustness_csv(results, out / "robustness.csv")
    subtitle = f"seeds {', '.join(map(str, protocol.seeds))}, {aid}"
    return [md, csv_path, plot_robustness(results, out / "robustness.png", labels, subtitle)]


def run_robustness_command(args: argparse.Namespace, argv: Sequence[str] = ()) -> int:
    """The ``robustness`` subcommand.

    :param args: the parsed arguments
    :param argv: the command line, for the report
    """
    from humanoid_walk_cli.robustness.report import goals

    check_env_id(args.env)
    for algo in args.algo:
        if not get_algo(algo).supports(args.env):
            raise UsageError(f"--algo: {algo} acts only in {', '.join(get_algo(algo).env_ids or ())}, not {args.env}")
    if args.jobs < 1:
        raise UsageError(f"-j/--jobs: must be >= 1, got {args.jobs}")
    protocol = protocol_of(args)
    overrides = normalise_env_kwargs(parse_key_values(args.env_kwargs, "--env-kwargs"))
    aid = "aided" if overrides.get("balance_assist") else "no aid"
    hyperparams = parse_key_values(args.hyperparams, "--hyperparams")
    results = robustness_of(args.algo, args.env, protocol, args.folder, args.exp_id, overrides, args.jobs, hyperparams)
    header = f"Command: `humanoid-walk {' '.join(argv)}`" if argv else ""
    written = write_robustness_outputs(results, protocol, pathlib.Path(args.out), header, aid)
    for algo in args.algo:
        runs = [r for r in results if r.algo == algo]
        for goal, measured, verdict in goals(runs, protocol):
            print(f"robustness: {algo}: {goal}: {measured} ({verdict})")
    print(f"robustness: wrote {', '.join(str(p) for p in written)}")
    return 0
