"""The SB3 callback that logs the walking metrics for any algorithm under the shared ``walk/*`` keys."""

from __future__ import annotations

from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import TensorBoardOutputFormat
from torch.utils.tensorboard import SummaryWriter

from humanoid_walk_env.metrics.records_writer import (
    ScalarWriter,
    episode_scalars,
    interval_scalars,
    write_records,
)
from humanoid_walk_env.metrics.walking_metrics import WalkingMetrics
from humanoid_walk_sb3.env_facts import dt_and_mass, reset_infos, toppling_stiffness


class WalkingMetricsCallback(BaseCallback):
    """Feeds every VecEnv step to a :class:`WalkingMetrics` and writes its records to tensorboard.

    The scalars go into the model's own tensorboard run (``tensorboard_log=...``), or into ``log_dir``
    if given, with pooled control steps as the x-axis; ``run_policy`` writes the same keys the same way,
    so baselines overlay the learners. The records also stay in ``self.metrics`` for tables and tests.

    :param interval_seconds: simulated seconds per forward-velocity interval
    :param log_dir: write to this tensorboard directory instead of the model's run
    :param count_fall_resets: count the jump back after a fall's reset as progress (the paper's plots)
    :param verbose: 0 silent; 1 also records the means into the model's logger for stdout/csv
    """

    def __init__(
        self,
        interval_seconds: float = 10.0,
        log_dir: str | None = None,
        count_fall_resets: bool = True,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose=verbose)
        if not interval_seconds > 0:
            raise ValueError(f"interval_seconds must be > 0, got {interval_seconds}")
        self.interval_seconds = interval_seconds
        self.log_dir = log_dir
        self.count_fall_resets = count_fall_resets
        self.metrics: WalkingMetrics | None = None
        self._writer: ScalarWriter | None = None
        self._own_writer: SummaryWriter | None = None

    def _on_training_start(self) -> None:
        if self.metrics is not None and self.metrics.n_envs == self.training_env.num_envs:
            # A second learn() call on the same model: keep counting intervals and episodes. With
            # ``reset_num_timesteps=True`` (SB3's default) learn() has reset the envs, so the episodes
            # in flight are gone: restart them from the new reset positions, or the first step would
            # count the jump back from the old episode's position as progress.
            if self.locals.get("reset_num_timesteps", False) or self.model.num_timesteps == 0:
                self.metrics.start(reset_infos(self.training_env))
            return
        dt, mass = dt_and_mass(self.training_env)
        self.metrics = WalkingMetrics(
            dt,
            mass,
            n_envs=self.training_env.num_envs,
            interval_seconds=self.interval_seconds,
            count_fall_resets=self.count_fall_resets,
            toppling_stiffness=toppling_stiffness(self.training_env),
        )
        self.metrics.start(reset_infos(self.training_env))
        self._writer = self._find_writer()

    def _find_writer(self) -> ScalarWriter | None:
        if self.log_dir is not None:
            self._own_writer = SummaryWriter(self.log_dir)
            return self._own_writer
        for fmt in self.logger.output_formats:
            if isinstance(fmt, TensorBoardOutputFormat):
                return fmt.writer
        return None

    def _on_step(self) -> bool:
        assert self.metrics is not None, "the callback's training start did not run"
        intervals, episodes = self.metrics.update(
            self.locals["infos"], self.locals["dones"], reset_infos(self.training_env)
        )
        if self._writer is not None:
            write_records(self._writer, intervals, episodes)
        if self.verbose:
            # Excluded from tensorboard: there the scalars already sit on the control-step axis.
            for record in intervals:
                for key, value in interval_scalars(record).items():
                    self.logger.record_mean(key, value, exclude="tensorboard")
            for record in episodes:
                for key, value in episode_scalars(record).items():
                    self.logger.record_mean(key, value, exclude="tensorboard")
        return True

    def _on_training_end(self) -> None:
        # SB3 flushes its tensorboard writer only when the logger dumps; the records written after the
        # last dump would wait in the writer's queue (and a reader would miss them) without this.
        flush = getattr(self._writer, "flush", None)
        if flush is not None:
            flush()
