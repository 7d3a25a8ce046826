"""``humanoid-walk ladder``: trained agents (from ``train``'s log folder) and fixed policies evaluated at
descending aid levels; writes ``ladder.md``, ``ladder.csv``, ``ladder.json`` and ``ladder.png``."""

from __future__ import annotations

import argparse
import json
import pathlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from humanoid_walk_cli.algos import ALGOS, get_algo
from humanoid_walk_cli.envs import ENV_IDS, check_env_id, make_vec_env, normalise_env_kwargs
from humanoid_walk_cli.ladder.run import DEFAULT_LEVELS, Ladder, check_levels, describe_level, run_ladder
from humanoid_walk_cli.normalize import stats_path, used_normalize
from humanoid_walk_cli.parsing import UsageError, parse_key_values


def add_ladder_parser(sub: Any) -> None:
    """Add the ``ladder`` subcommand.

    :param sub: the subparsers of the main parser
    """
    p = sub.add_parser("ladder", help="evaluate agents at descending balance-aid levels: how much help they need")
    p.add_argument("--algo", nargs="+", required=True, help=f"one or more of: {', '.join(ALGOS)}")
    p.add_argument("--env", default="HumanoidWalk-v0", help=f"one of: {', '.join(ENV_IDS)}")
    p.add_argument("-f", "--folder", default="logs", help="the log folder train wrote (learners)")
    p.add_argument("--exp-id", type=int, default=0, help="run number (0: the latest)")
    p.add_argument(
        "--levels",
        nargs="+",
        default=None,
        metavar="KP",
        help=f"aid levels kp in N m, kd = kp / 10 (default: {' '.join(f'{v:g}' for v in DEFAULT_LEVELS)})",
    )
    p.add_argument("--episodes", type=int, default=3, help="episodes (seeds) per level (default 3)")
    p.add_argument("--seed", type=int, default=0, help="the first episode's seed")
    p.add_argument("-o", "--out", default="ladder", help="output folder (default: ladder)")
    p.add_argument(
        "--env-kwargs", nargs="+", metavar="KEY:VALUE", default=None, help="env keyword arguments over the run's"
    )


@dataclass
class AgentSource:
    """How to rebuild one agent and the envs it acts in (``ladder`` and ``robustness`` share it).

    :param env_kwargs: the env's keyword arguments (the run's, then the overrides)
    :param env_wrapper: the rl-zoo3 ``env_wrapper`` entry the agent acts through
    :param build: makes the agent for an env (a VecEnv or a wrapped gymnasium env)
    :param learner: True for a saved learner (``build`` loads its zip), False for a fixed policy
    :param stats: the learner's VecNormalize statistics (``<run>/<env>/vecnormalize.pkl``) when it trained with
        ``normalize``, else None; :meth:`play_env` applies them
    """

    env_kwargs: dict[str, Any]
    env_wrapper: Any
    build: Callable[[Any], Any]
    learner: bool
    stats: pathlib.Path | None = None

    def play_env(self, env: Any) -> Any:
        """``env`` as the agent acts in it: with the run's VecNormalize statistics, frozen, for a learner trained
        with ``normalize`` (``VecNormalize`` over a VecEnv, ``NormalizedObservations`` over one env); else itself.

        :param env: a VecEnv or a gymnasium env of the agent's env id and wrappers
        """
        if self.stats is None:
            return env
        from stable_baselines3.common.vec_env import VecEnv

        from humanoid_walk_cli.normalize import NormalizedObservations, load_for_eval

        return load_for_eval(env, self.stats) if isinstance(env, VecEnv) else NormalizedObservations(env, self.stats)


def agent_source(
    algo: str, env_id: str, folder: str, exp_id: int, overrides: Mapping[str, Any], seed: int = 0,
    balance_assist: bool | None = True, hyperparams: Mapping[str, Any] | None = None,
) -> AgentSource:  # fmt: skip
    """Where an agent comes from: a learner's run folder (``train``'s), or a fixed policy's settings.

    :param algo: the algo name
    :param env_id: the env id
    :param folder: ``train``'s log folder (learners)
    :param exp_id: the run number, 0 for the latest
    :param overrides: env kwargs over the run's
    :param seed: seed of a fixed policy that draws random numbers
    :param balance_assist: the aid forced on or off; None: as the run and the overrides say
    :param hyperparams: a fixed policy's settings over its YAML entry (``--hyperparams``; a learner's come from its
        run)
    """
    from humanoid_walk_cli.enjoy import find_run, load_agent, read_config
    from humanoid_walk_cli.train import TrainConfig, prepare

    spec = get_algo(algo)
    aid = {} if balance_assist is None else {"balance_assist": balance_assist}
    if spec.learner:
        if hyperparams:
            raise UsageError(f"--hyperparams: {algo} is loaded from its run; only fixed policies take settings here")
        run_dir = find_run(folder, algo, env_id, exp_id)
        config = read_config(run_dir, env_id)
        env_kwargs = {**(config.get("env_kwargs") or {}), **overrides, **aid}
        load = lambda env: load_agent(spec, run_dir, env_id, config, env)  # noqa: E731
        stats = stats_path(run_dir, env_id) if used_normalize(config) else None
        return AgentSource(env_kwargs, config.get("env_wrapper"), load, True, stats)
    config = TrainConfig(algo=algo, env_id=env_id, env_kwargs=dict(overrides), hyperparams=dict(hyperparams or {}))
    run = prepare(config)
    build = lambda env: spec.build(env, run.settings, seed, None)  # noqa: E731
    return AgentSource({**run.env_kwargs, **aid}, run.settings.env_wrapper, build, False)


def agent_and_env(
    algo: str, env_id: str, folder: str, exp_id: int, overrides: Mapping[str, Any], seed: int = 0
) -> tuple[Any, Any, Any]:
    """The agent, a one-env VecEnv with the aid (so every level can be set) and, for a learner, the
    ``set_env`` to call after each level is set.

    :param algo: the algo name
    :param env_id: the env id
    :param folder: ``train``'s log folder (learners)
    :param exp_id: the run number, 0 for the latest
    :param overrides: env kwargs over the run's
    :param seed: seed of a fixed policy that draws random numbers
    """
    source = agent_source(algo, env_id, folder, exp_id, overrides, seed, balance_assist=True)
    # A run trained on normalised observations is played with its statistics, frozen.
    venv = source.play_env(make_vec_env(env_id, source.env_kwargs, source.env_wrapper, n_envs=1))
    agent = source.build(venv)
    return agent, venv, agent.set_env if source.learner else None


def ladders_of(
    algos: Sequence[str],
    env_id: str,
    folder: str,
    exp_id: int,
    levels: Sequence[float],
    episodes: int,
    seed: int,
    overrides: Mapping[str, Any],
) -> list[Ladder]:
    """Every agent's ladder.

    :param algos: algo names
    :param env_id: the env id
    :param folder: the log folder
    :param exp_id: the run number
    :param levels: aid levels
    :param episodes: episodes per level
    :param seed: the first seed
    :param overrides: env kwargs
    """
    out = []
    for algo in algos:
        agent, venv, prepare = agent_and_env(algo, env_id, folder, exp_id, overrides, seed)
        try:
            out.append(run_ladder(agent, venv, levels, episodes, seed, algo, env_id, prepare))
        finally:
            venv.close()
    return out


def write_ladder_outputs(ladders: Sequence[Ladder], out: pathlib.Path, subtitle: str = "") -> list[pathlib.Path]:
    """``ladder.md``, ``.csv``, ``.json`` and ``.png`` in ``out``.

    :param ladders: the ladders
    :param out: the folder
    :param subtitle: a line under the figure's title
    """
    from humanoid_walk_cli.ladder.report import ladder_markdown, plot_ladders, write_ladder_csv

    out.mkdir(parents=True, exist_ok=True)
    labels = {name: spec.label for name, spec in ALGOS.items()}
    md = out / "ladder.md"
    md.write_text(ladder_markdown(ladders, labels))
    js = out / "ladder.json"
    js.write_text(json.dumps([lad.to_dict() for lad in ladders], indent=1) + "\n")
    csv_path = write_ladder_csv(ladders, out / "ladder.csv")
    return [md, js, csv_path, plot_ladders(ladders, out / "ladder.png", labels, subtitle)]


def run_ladder_command(args: argparse.Namespace) -> int:
    """The ``ladder`` subcommand.

    :param args: the parsed arguments
    """
    check_env_id(args.env)
    for algo in args.algo:
        get_algo(algo)
    levels = check_levels(args.levels if args.levels is not None else DEFAULT_LEVELS)
    if args.episodes < 1:
        raise UsageError(f"--episodes: must be >= 1, got {args.episodes}")
    overrides = normalise_env_kwargs(parse_key_values(args.env_kwargs, "--env-kwargs"))
    ladders = ladders_of(args.algo, args.env, args.folder, args.exp_id, levels, args.episodes, args.seed, overrides)
    subtitle = f"{args.env}, {args.episodes} episodes per level from seed {args.seed}, deterministic actions"
    written = write_ladder_outputs(ladders, pathlib.Path(args.out), subtitle)
    for ladder in ladders:
        level = describe_level(ladder.lowest_walking_level, ladder.toppling_stiffness)
        print(f"ladder: {ladder.algo} on {ladder.env_id}: lowest walking aid {level}")
        for row in ladder.rows():
            print(
                f"  kp {row['level']:6.0f}: {row['distance_iqm']:6.1f} m, {row['episode_length_iqm']:5.0f} steps, "
                f"{row['velocity_iqm']:5.2f} m/s, {row['falls_per_min']:5.1f} falls/min (IQM over episodes)"
            )
    print(f"ladder: wrote {', '.join(str(p) for p in written)}")
    return 0
