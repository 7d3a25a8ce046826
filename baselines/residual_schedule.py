"""ResidualScaleSchedule: an SB3 callback that moves a ``ResidualActions``' scale (how far the learned
residual may reach from the controller's action) linearly from ``start`` to ``end`` over a fraction of
training, through ``env_method("set_scale", s)`` on the training VecEnv. A small reach early keeps an untrained
policy's noise from knocking the controller over; the full reach later lets it correct more.

In a YAML entry (rl-zoo3's ``callback`` key)::

    callback:
      - baselines.residual_schedule.ResidualScaleSchedule: {start: 0.05, end: 0.15, fraction: 0.5}
"""

from __future__ import annotations

import math
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback

#: ``ResidualActions.set_scale``'s range.
MAX_SCALE = 2.0


def _scale(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name} must be a number in [0, {MAX_SCALE:g}], got {value!r}")
    if not 0.0 <= value <= MAX_SCALE:
        raise ValueError(f"{name} must be a number in [0, {MAX_SCALE:g}], got {value!r}")
    return float(value)


class ResidualScaleSchedule(BaseCallback):
    """Linear residual scale from ``start`` (first step) to ``end`` (at ``fraction`` of the training budget),
    then ``end``; logged as ``train/residual_scale``.

    :param start: scale at the first training step, in [0, 2]
    :param end: scale from ``fraction`` of the budget on, in [0, 2]
    :param fraction: share of the budget over which the scale moves, in (0, 1]
    :param update_every: agent steps (summed over envs) between two ``set_scale`` calls (>= 1)
    :param verbose: SB3's verbosity
    """

    def __init__(
        self, start: float, end: float, fraction: float = 1.0, update_every: int = 1000, verbose: int = 0
    ) -> None:
        super().__init__(verbose)
        self.start = _scale("start", start)
        self.end = _scale("end", end)
        if isinstance(fraction, bool) or not isinstance(fraction, (int, float)) or not 0.0 < fraction <= 1.0:
            raise ValueError(f"fraction must be a number in (0, 1], got {fraction!r}")
        self.fraction = float(fraction)
        if isinstance(update_every, bool) or not isinstance(update_every, int) or update_every < 1:
            raise ValueError(f"update_every must be an integer >= 1, got {update_every!r}")
        self.update_every = update_every
        self.scale = self.start
        self._first = 0
        self._span = 1
        self._next_update = 0

    def scale_at(self, num_timesteps: int) -> float:
        """The scale after ``num_timesteps`` agent steps of this ``learn`` call.

        :param num_timesteps: the model's step count
        """
        progress = min(1.0, max(0.0, (num_timesteps - self._first) / self._span))
        return self.start + (self.end - self.start) * progress

    def _on_training_start(self) -> None:
        total = int(self.locals["total_timesteps"])  # learn's, after SB3 added the steps already taken
        self._first = int(self.model.num_timesteps)
        self._span = max(1, math.ceil((total - self._first) * self.fraction))
        self._next_update = self._first
        self._apply(self.scale_at(self._first))

    def _on_step(self) -> bool:
        if self.model.num_timesteps >= self._next_update:
            self._apply(self.scale_at(self.model.num_timesteps))
        return True

    def _apply(self, scale: float) -> None:
        if not self.training_env.has_attr("set_scale"):
            raise ValueError("ResidualScaleSchedule: the training env has no set_scale (wrap it in ResidualActions)")
        self.training_env.env_method("set_scale", scale)
        self.scale = scale
        self._next_update = int(self.model.num_timesteps) + self.update_every
        self.logger.record("train/residual_scale", scale)
