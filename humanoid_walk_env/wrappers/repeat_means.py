"""The means over one agent decision's control steps that every repeating wrapper passes on in ``info``.

Gymnasium's ``RepeatAction`` returns only the last step's info; the walking metrics need the whole repeat.
``control_steps`` is the repeat's length; ``mechanical_power`` and ``x_velocity`` are means over it, as are
the balance aid's ``assist_power``, ``assist_positive_power``, ``assist_torque`` and ``assist_tilt_torque``
(the mean of ``|(tau_x, tau_y)|``: the norm of the mean torque would hide a torque that changes sign).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any


class RepeatMeans:
    """Sums the per-control-step figures of one repeat; :meth:`info` gives the means."""

    def __init__(self) -> None:
        self.n = 0
        self.power = self.x_velocity = 0.0
        self.assist_power = self.assist_positive = self.tilt = self.tx = self.ty = self.tz = 0.0
        self.aided = False

    def add(self, info: Mapping[str, Any]) -> None:
        """Add one control step.

        :param info: the env's info of that step
        """
        self.n += 1
        self.power += float(info.get("mechanical_power", 0.0))
        self.x_velocity += float(info.get("x_velocity", 0.0))
        torque = info.get("assist_torque")
        if torque is not None:
            self.aided = True
            self.tx, self.ty, self.tz = self.tx + torque[0], self.ty + torque[1], self.tz + torque[2]
            tilt = info.get("assist_tilt_torque")
            self.tilt += float(tilt) if tilt is not None else math.hypot(torque[0], torque[1])
            self.assist_power += float(info["assist_power"])
            self.assist_positive += float(info.get("assist_positive_power", max(float(info["assist_power"]), 0.0)))

    def info(self, last: Mapping[str, Any]) -> dict[str, Any]:
        """The last control step's info with the repeat's means in place of its own figures.

        :param last: the info of the repeat's last control step
        """
        n = max(self.n, 1)
        out = {**last, "control_steps": self.n, "mechanical_power": self.power / n, "x_velocity": self.x_velocity / n}
        if self.aided:
            out["assist_torque"] = (self.tx / n, self.ty / n, self.tz / n)
            out["assist_tilt_torque"] = self.tilt / n
            out["assist_power"] = self.assist_power / n
            out["assist_positive_power"] = self.assist_positive / n
        return out
