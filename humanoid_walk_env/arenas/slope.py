"""``ground_slope``: the plane tilted about the y axis, in degrees; positive values put +x uphill.

The world frame stays level (gravity along -z, the torso's roll and pitch measured against gravity, as an IMU
would), and ``x_position`` stays the horizontal distance (along the slope it is ``x / cos(slope)``). Heights are
measured from the ground under the torso: ``torso_z`` (observation and ``info``) and the healthy range use
``z - x tan(slope)``, so a body walking uphill is not taken for one rising out of the range.
"""

from __future__ import annotations

import math
from typing import Any

from humanoid_walk_env.checks import is_number

#: Steeper slopes are refused: past them the start pose itself slides or tips.
MAX_SLOPE_DEG = 30.0


def check_ground_slope(value: Any) -> float:
    """:param value: degrees, within +-MAX_SLOPE_DEG
    :raises ValueError: naming ``ground_slope``"""
    if not is_number(value) or not math.isfinite(value) or abs(value) > MAX_SLOPE_DEG:
        raise ValueError(
            f"ground_slope must be a finite number of degrees in [-{MAX_SLOPE_DEG:g}, {MAX_SLOPE_DEG:g}] "
            f"(positive: +x uphill), got {value!r}"
        )
    return float(value)


def plane_orientation(slope_deg: float) -> tuple[float, float, float, float]:
    """The plane's quaternion (x, y, z, w): a rotation by ``-slope`` about +y lifts the ground ahead (+x)."""
    half = -0.5 * math.radians(slope_deg)
    return (0.0, math.sin(half), 0.0, math.cos(half))


def ground_height(x: float, slope_deg: float) -> float:
    """The ground's height (m) at horizontal position ``x`` (the plane passes through the origin)."""
    return x * math.tan(math.radians(slope_deg))


def start_lift(link_boxes, slope_deg: float) -> float:
    """How far to raise a body standing on level ground so that no link is below the sloped plane.

    :param link_boxes: each link's axis-aligned box ``((x0, y0, z0), (x1, y1, z1))`` in the level start pose
    :param slope_deg: the slope
    :return: metres, >= 0
    """
    t = math.tan(math.radians(slope_deg))
    # The ground is highest under a box at one of its x ends; the box's bottom must clear it.
    return max([0.0] + [max(lo[0] * t, hi[0] * t) - lo[2] for lo, hi in link_boxes])
