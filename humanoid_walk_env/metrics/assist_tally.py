"""The balance aid's account over a stretch of steps (an interval, an episode, a whole run): how hard
it pushed on the torso, how much work it did each way, and that push as a share of gravity's
toppling stiffness m*g*h (the *aid reliance*: 0 is no help, 1 is the aid carrying gravity's whole
toppling moment at one radian of tilt)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any


class AssistTally:
    """Sums of the env's ``assist_*`` info over control steps.

    An info without them (an env without the aid, an older env) counts as no aid at all.
    """

    __slots__ = ("kp", "negative_work", "positive_work", "steps", "tilt_torque")

    def __init__(self) -> None:
        self.steps = 0
        self.tilt_torque = 0.0  # sum over control steps of |(tau_x, tau_y)|, N*m
        self.positive_work = 0.0  # J
        self.negative_work = 0.0  # J, <= 0
        self.kp = 0.0  # sum over control steps of assist_kp

    def add(self, info: Mapping[str, Any], n: int, dt: float) -> None:
        """Add one (agent) step that spanned ``n`` control steps of ``dt`` seconds.

        :param info: the step's info (``assist_*`` are means over its control steps)
        :param n: control steps it spanned
        :param dt: seconds per control step
        """
        self.steps += n
        torque = info.get("assist_torque")
        if torque is None:
            return
        # The wrappers that repeat an action pass the mean of |tau_xy| over the repeat; one env step
        # gives the torque itself.
        tilt = info.get("assist_tilt_torque")
        self.tilt_torque += n * (float(tilt) if tilt is not None else math.hypot(torque[0], torque[1]))
        power = float(info.get("assist_power", 0.0))
        positive = float(info.get("assist_positive_power", max(power, 0.0)))
        self.positive_work += positive * dt * n
        self.negative_work += (power - positive) * dt * n
        self.kp += n * float(info.get("assist_kp", 0.0))

    def mean_torque(self) -> float:
        """Mean |roll/pitch torque| per control step, N*m (NaN before any step)."""
        return self.tilt_torque / self.steps if self.steps else math.nan

    def mean_kp(self) -> float:
        """Mean roll/pitch stiffness over the steps, N*m (NaN before any step)."""
        return self.kp / self.steps if self.steps else math.nan

    def reliance(self, toppling_stiffness: float) -> float:
        """Mean |roll/pitch torque| / (m g h); NaN if m g h is unknown.

        :param toppling_stiffness: m g h of the body, N*m
        """
        if not toppling_stiffness > 0:  # NaN included
            return math.nan
        return self.mean_torque() / toppling_stiffness
