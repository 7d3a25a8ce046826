"""``humanoid-walk tune-gait``: a separable CMA-ES over BalancedGait's settings for a human stride (the search
that found ``BalancedGaitGains.human_stride()``), one JSON line per candidate, the best settings at the end."""

from __future__ import annotations

import argparse
import json
import pathlib
from typing import Any

from baselines.gait_gains import BalancedGaitGains
from baselines.stride_search import StrideSearch, as_json, from_json, search_stride
from humanoid_walk_cli.parsing import UsageError

_DEFAULTS = StrideSearch()


def add_tune_gait_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``tune-gait`` to the command line's subcommands.

    :param subparsers: the result of ``ArgumentParser.add_subparsers``
    """
    p = subparsers.add_parser(
        "tune-gait",
        help="search BalancedGait's settings for a human stride (separable CMA-ES, HumanoidWalk-v1, no aid)",
        description="A separable CMA-ES (the cmaes package) over BalancedGait's settings: each candidate walks "
        "HumanoidWalk-v1 with no aid at every --speeds on two --seeds per generation and is scored on falls, speed, "
        "cadence, step length, cost of transport and drift (docs/balanced_gait.md). The held-out seeds are refused.",
    )
    p.add_argument("--seeds", type=int, nargs="+", default=list(_DEFAULTS.seeds), help="reset seeds to tune on")
    p.add_argument("--speeds", type=float, nargs="+", default=list(_DEFAULTS.speeds), help="commanded speeds, m/s")
    p.add_argument("--steps", type=int, default=_DEFAULTS.steps, help="control steps per episode (60 per second)")
    p.add_argument("--generations", type=int, default=_DEFAULTS.generations)
    p.add_argument("--popsize", type=int, default=_DEFAULTS.popsize, help="candidates per generation")
    p.add_argument("--sigma", type=float, default=_DEFAULTS.sigma, help="first step size, in the search's units")
    p.add_argument("--seed", type=int, default=_DEFAULTS.rng, help="the CMA-ES's random seed")
    p.add_argument("--cadence-weight", type=float, default=_DEFAULTS.cadence_weight,
                   help="score lost per step/min above 118")  # fmt: skip
    p.add_argument("--start", default=None, help="a search's JSONL: start from its last line's settings "
                   "(default: the human stride)")  # fmt: skip
    p.add_argument("-o", "--out", default="tune_gait.jsonl", help="the JSONL to append every candidate to")
    return p


def run_tune_gait(args: argparse.Namespace) -> int:
    """Run the search the arguments describe; print each generation and the best settings.

    :raises UsageError: bad settings (a held-out seed, a bad number) or an unreadable ``--start``
    """
    try:
        search = StrideSearch(seeds=tuple(args.seeds), speeds=tuple(args.speeds), steps=args.steps,
                              generations=args.generations, popsize=args.popsize, sigma=args.sigma, rng=args.seed,
                              cadence_weight=args.cadence_weight)  # fmt: skip
        start = BalancedGaitGains.human_stride() if args.start is None else _last_settings(args.start)
    except ValueError as error:
        raise UsageError(str(error)) from None
    out = pathlib.Path(args.out)

    def log(line: dict) -> None:
        with out.open("a") as f:
            f.write(json.dumps(line) + "\n")
        if line.get("mean"):
            print(f"generation {line['generation']}: best {line['best']:.2f}", flush=True)

    best, value = search_stride(start, search, log)
    print(f"tune-gait: best score {value:.2f} (higher is better; each candidate on its generation's seeds); "
          f"its settings: {json.dumps(as_json(best))}; every candidate in {out}")  # fmt: skip
    return 0


def _last_settings(path: str) -> BalancedGaitGains:
    try:
        lines = pathlib.Path(path).read_text().splitlines()
    except OSError as error:
        raise ValueError(f"--start: cannot read {path} ({error.strerror})") from None
    if not lines:
        raise ValueError(f"--start: {path} is empty")
    try:
        return from_json(lines[-1])
    except ValueError as error:
        raise ValueError(f"--start: {path}: {error}") from None
