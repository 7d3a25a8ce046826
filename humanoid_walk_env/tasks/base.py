"""What every task offers the env: reward and termination in one place, and every reward term for ``info``."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def check_z_range(value: Any) -> tuple[float, float]:
    """``healthy_z_range`` as a pair of floats. :raises ValueError: naming it"""
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"healthy_z_range must be a pair (low, high), got {value!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and low < high):
        raise ValueError(f"healthy_z_range must be finite with low < high, got {value!r}")
    return low, high


class Task:
    """A task: what the body should do, scored once per control step.

    The env builds the body and the arena, then calls :meth:`bind` once, :meth:`reset` at every reset and
    :meth:`step` at every control step with what the step did. A task keeps its episode's state (whether the
    body stood on the last step), so every env owns its own copy. Both the reward and the episode's end are
    decided here; the env adds ``terms`` to ``info``.

    :param healthy_z_range: torso heights above the ground (m) that count as standing
    :param terminate_when_unhealthy: end the episode on the step the torso leaves the range (a fall)
    """

    #: Keyword arguments of the constructor (the env's ``task={...}`` mapping and flat keywords name them).
    options: tuple[str, ...] = ("healthy_z_range", "terminate_when_unhealthy")
    #: ``info`` keys of the reward terms, in the order ``terms`` holds them.
    term_names: tuple[str, ...] = ()
    #: The task reads ``mechanical_power`` (so the env measures it before the reward).
    needs_power: bool = False

    def __init__(self, healthy_z_range: Any = (0.8, 2.0), terminate_when_unhealthy: bool = True) -> None:
        self.healthy_z_range = check_z_range(healthy_z_range)
        self.terminate_when_unhealthy = bool(terminate_when_unhealthy)
        #: The last step's reward terms (the reset's: the terms of standing still).
        self.terms: dict[str, float] = {}
        self._was_healthy = True

    def bind(self, env: Any) -> None:
        """Once, after the env's body is built (a task may need the body's mass)."""

    def is_healthy(self, height: float) -> bool:
        """Whether a torso at ``height`` above the ground stands."""
        low, high = self.healthy_z_range
        return low < height < high

    def reset(self, height: float) -> None:
        """A new episode whose start pose has the torso at ``height``."""
        raise NotImplementedError

    def step(self, action: np.ndarray, x_velocity: float, height: float, power: float) -> tuple[float, bool]:
        """Score a control step; ``terms`` then holds its terms.

        :param action: the checked action (clipped to [-1, 1])
        :param x_velocity: the torso's forward velocity over the step, m/s
        :param height: the torso's height above the ground after it, m
        :param power: the mechanical power of the step, W (0.0 unless ``needs_power``)
        :return: the reward and whether the episode terminates
        """
        raise NotImplementedError

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={getattr(self, k)!r}" for k in self.options)
        return f"{type(self).__name__}({args})"
