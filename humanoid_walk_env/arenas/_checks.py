"""Shared checks of the perturbation options: every bad value raises a ValueError that names the option."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from humanoid_walk_env.checks import is_number


def entries(option: str, value: Any, width: int, shape: str) -> list[tuple[float, ...]]:
    """``value`` as a list of ``width``-tuples of finite floats.

    :param option: the option's name, for the message
    :param value: a sequence of sequences (lists, tuples or a 2-d array)
    :param width: numbers per entry
    :param shape: how an entry reads, for the message (e.g. ``"[time_s, friction]"``)
    :raises ValueError: anything else, naming the option and the bad entry
    """
    if value is None:
        return []
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)):
        raise ValueError(f"{option} must be a list of {shape} entries, got {value!r}")
    out = []
    for i, entry in enumerate(value):
        if isinstance(entry, (str, bytes)) or not isinstance(entry, (Sequence, np.ndarray)) or len(entry) != width:
            raise ValueError(f"{option}[{i}] must be {shape} ({width} numbers), got {entry!r}")
        if not all(is_number(v) and math.isfinite(v) for v in entry):
            raise ValueError(f"{option}[{i}] must hold finite numbers {shape}, got {entry!r}")
        out.append(tuple(float(v) for v in entry))
    return out
