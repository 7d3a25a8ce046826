"""``compare --pretrained ALGO``: a shipped walker (``pretrained/<algo>/<env>_<n>/``, the latest ``n``) played,
not trained, beside the agents ``compare`` trains: the same greedy evaluation on the same reset seeds as a
fixed policy's (one env, seed ``s + 10000`` for run ``s``), with the run's VecNormalize statistics loaded when it
trained with ``normalize``. Its row in the tables is ``<algo>-shipped``; it has no training curve."""

from __future__ import annotations

import math
import pathlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

#: The suffix of a shipped walker's algo key in ``results.csv`` (``ppo-shipped``).
SHIPPED_SUFFIX = "-shipped"


@dataclass(frozen=True)
class ShippedPlay:
    """One shipped walker played on one ground from one seed.

    :param algo: the algo name (``pretrained/<algo>/``)
    :param env_id: the env id
    :param folder: the folder of shipped runs (``pretrained``)
    :param seed: the run's seed: its evaluation resets from ``seed + 10000``, as ``train``'s evaluation does
    :param eval_steps: control steps of greedy evaluation
    :param interval_seconds: simulated seconds per forward-velocity interval
    :param exp_id: the run number, 0 for the latest
    """

    algo: str
    env_id: str
    folder: str
    seed: int
    eval_steps: int
    interval_seconds: float = 10.0
    exp_id: int = 0

    @property
    def key(self) -> str:
        """Its algo key in the tables: ``<algo>-shipped``."""
        return f"{self.algo}{SHIPPED_SUFFIX}"

    def run_dir(self) -> pathlib.Path:
        """The shipped run's folder.

        :raises UsageError: none shipped for this algo and env
        """
        from humanoid_walk_cli.enjoy import find_run

        return find_run(self.folder, self.algo, self.env_id, self.exp_id)


def has_shipped(folder: str, algo: str, env_id: str, exp_id: int = 0) -> bool:
    """Whether ``<folder>/<algo>/<env>_<exp_id>/`` exists, or with ``exp_id`` 0 ``<env>_<n>`` for some ``n``.

    :param folder: the folder of shipped runs
    :param algo: the algo name
    :param env_id: the env id
    :param exp_id: the run number, 0 for any
    """
    algo_dir = pathlib.Path(folder) / algo
    if exp_id:
        return (algo_dir / f"{env_id}_{exp_id}").is_dir()
    return any(p.is_dir() and p.name.rpartition("_")[2].isdigit() for p in algo_dir.glob(f"{env_id}_*"))


def play_shipped(
    play: ShippedPlay,
    report: Callable[[int], Any] | None = None,
    should_stop: Callable[[], bool] | None = None,
) -> Any:
    """Play a shipped walker greedily and measure it as ``train``'s evaluation measures a trained one.

    :param play: what to play
    :param report: progress (control steps), or None
    :param should_stop: polled every step, or None
    :return: its ``RunSummary`` (algo ``<algo>-shipped``, no training: 0 control steps of it)
    """
    from humanoid_walk_cli.algos import get_algo
    from humanoid_walk_cli.enjoy import load_agent, read_config
    from humanoid_walk_cli.envs import make_vec_env, normalise_env_kwargs
    from humanoid_walk_cli.normalize import maybe_load, stats_path
    from humanoid_walk_cli.progress import ProgressVecEnv, StopRequested
    from humanoid_walk_cli.records import RunSummary, summary_dict
    from humanoid_walk_sb3 import run_policy

    spec = get_algo(play.algo)
    run_dir = play.run_dir()
    config = read_config(run_dir, play.env_id)
    seed = play.seed + 10_000
    env_kwargs = normalise_env_kwargs(config.get("env_kwargs") or {})
    progress = ProgressVecEnv(
        make_vec_env(play.env_id, env_kwargs, config.get("env_wrapper"), n_envs=1, seed=seed), report, should_stop
    )
    venv = maybe_load(progress, config, stats_path(run_dir, play.env_id))
    interrupted, evaluation = False, None
    try:
        agent = load_agent(spec, run_dir, play.env_id, config, venv)
        if spec.learner:
            agent.set_env(venv)  # as train's evaluation: a learner may equip its env with what it learned
        metrics = run_policy(agent, venv, play.eval_steps, None, play.interval_seconds, True, seed)
        evaluation = summary_dict(metrics.summary())
    except (KeyboardInterrupt, StopRequested):
        interrupted = True
    finally:
        progress.flush()
        venv.close()
    return RunSummary(
        algo=play.key,
        env_id=play.env_id,
        seed=play.seed,
        control_steps=0,
        agent_steps=0,
        wall_time=math.nan,  # the tables' wall time is training's: a shipped walker's was spent elsewhere
        interrupted=interrupted,
        final_velocity=math.nan,
        train={},
        evaluation=evaluation,
        model_path=str(run_dir / f"{play.env_id}.zip"),
    )
