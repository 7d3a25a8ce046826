"""``train --eval-freq N``: a learning curve of the greedy policy, as rl-zoo3's ``--eval-freq`` gives one, in this
project's terms. At the start of training and every ``N`` agent steps (summed over envs) the greedy policy walks
``--eval-episodes`` full episodes' worth of control steps on a fresh env seeded apart from training (with the
training VecNormalize statistics, frozen, when the run normalises); each evaluation's distance per episode,
episode length and falls go into ``<run>/evaluations.csv``, and the farthest evaluation without a fall keeps its
model as ``best_model.zip`` (with ``best_vecnormalize.pkl``), which ``enjoy --load-best`` plays."""

from __future__ import annotations

import csv
import math
import pathlib
from collections.abc import Callable
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback

from humanoid_walk_sb3.model_files import atomic_save

EVALUATIONS_FILE = "evaluations.csv"
FIELDS = ("agent_steps", "control_steps", "mean_distance", "mean_episode_length", "episodes", "falls", "velocity")
#: Control steps of one full episode (the envs' time limit).
EPISODE_STEPS = 1000


class GreedyEvalCallback(BaseCallback):
    """Greedy evaluations during training, written as a curve; the best model without a fall kept.

    :param make_venv: a fresh one-env VecEnv for each evaluation (seeded apart from training)
    :param run_dir: the run folder (``evaluations.csv``, ``best_model.zip``, ``best_vecnormalize.pkl``)
    :param every: agent steps (summed over envs) between evaluations (>= 1)
    :param episodes: full episodes' worth of control steps per evaluation (>= 1)
    :param interval: control steps per agent step (an action-repeat wrapper's decision interval)
    :param seed: reset seed of each evaluation's env
    """

    def __init__(
        self,
        make_venv: Callable[[], Any],
        run_dir: pathlib.Path,
        every: int,
        episodes: int = 1,
        interval: int = 1,
        seed: int | None = None,
    ) -> None:
        super().__init__()
        if every < 1:
            raise ValueError(f"--eval-freq: must be >= 1 agent step, got {every}")
        if episodes < 1:
            raise ValueError(f"--eval-episodes: must be >= 1, got {episodes}")
        self.make_venv, self.run_dir, self.every, self.episodes = make_venv, pathlib.Path(run_dir), every, episodes
        self.interval, self.seed = interval, seed
        self.best = -math.inf
        self.rows: list[dict[str, float]] = []
        self._next = 0

    def _on_training_start(self) -> None:
        with (self.run_dir / EVALUATIONS_FILE).open("w", newline="") as stream:
            csv.writer(stream).writerow(FIELDS)
        self._evaluate()  # where training starts from
        self._next = self.model.num_timesteps + self.every

    def _on_step(self) -> bool:
        if self.model.num_timesteps >= self._next:
            self._evaluate()
            self._next = self.model.num_timesteps + self.every
        return True

    def _evaluate(self) -> None:
        from humanoid_walk_cli.normalize import BEST_VECNORMALIZE_FILE, frozen_copy
        from humanoid_walk_sb3 import run_policy

        venv = self.make_venv()
        train_norm = self.model.get_vec_normalize_env()
        if train_norm is not None:
            # Training's normalisation as it stands now (settings and statistics), frozen for the evaluation.
            venv = frozen_copy(venv, train_norm)
        try:
            metrics = run_policy(self.model, venv, self.episodes * EPISODE_STEPS, None, 1e9, True, self.seed)
        finally:
            venv.close()
        summary = metrics.summary()
        row = {
            "agent_steps": int(self.model.num_timesteps),
            "control_steps": int(self.model.num_timesteps) * self.interval,
            "mean_distance": summary.mean_distance,
            "mean_episode_length": summary.mean_episode_length,
            "episodes": summary.episodes,
            "falls": summary.falls,
            "velocity": summary.forward_velocity,
        }
        self.rows.append(row)
        with (self.run_dir / EVALUATIONS_FILE).open("a", newline="") as stream:
            csv.writer(stream).writerow([row[k] for k in FIELDS])
        self.logger.record("eval/mean_distance", summary.mean_distance)
        self.logger.record("eval/falls", summary.falls)
        if summary.falls == 0 and summary.mean_distance > self.best:
            self.best = summary.mean_distance
            atomic_save(self.model, self.run_dir / "best_model.zip")  # never half a best model
            if train_norm is not None:
                atomic_save(train_norm, self.run_dir / BEST_VECNORMALIZE_FILE)


def read_evaluations(path: pathlib.Path) -> dict[str, list[float]]:
    """An ``evaluations.csv`` as columns (empty lists when there is none).

    :param path: the file
    """
    if not path.exists():
        return {name: [] for name in FIELDS}
    with path.open() as stream:
        rows = list(csv.DictReader(stream))
    return {name: [float(r[name]) if r[name] not in ("", "nan") else math.nan for r in rows] for name in FIELDS}
