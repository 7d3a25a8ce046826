"""The number checks every layer shares (the env's arguments, the aid, the wrappers, the curriculum, the agents), so
the same kind of argument is judged the same way everywhere.

Each check raises a ``ValueError`` naming the argument and what is allowed, and returns the value converted to
its plain Python type. Bools are not numbers here (``True`` is an ``int`` to Python, never a gain to a user).
"""

from __future__ import annotations

import math
import numbers
from typing import Any


def is_number(value: Any) -> bool:
    """A real number (Python's or NumPy's) that is not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def check_number(name: str, value: Any, minimum: float = -math.inf, strict: bool = False) -> float:
    """A finite number >= ``minimum`` (> it when ``strict``).

    :param name: the argument's name, for the message
    :param value: the value to check
    :param minimum: the least allowed value (-inf: any finite number)
    :param strict: ``minimum`` itself is not allowed
    """
    ok = is_number(value) and math.isfinite(value) and (value > minimum if strict else value >= minimum)
    if not ok:
        bound = "" if minimum == -math.inf else f" {'>' if strict else '>='} {minimum:g}"
        raise ValueError(f"{name} must be a finite number{bound}, got {value!r}")
    return float(value)


def check_int(name: str, value: Any, minimum: int, whole_floats: bool = False) -> int:
    """An integer >= ``minimum``.

    :param name: the argument's name, for the message
    :param value: the value to check
    :param minimum: the least allowed value
    :param whole_floats: also accept a whole float such as 4.0 (as YAML gives)
    """
    if whole_floats:
        ok = is_number(value) and math.isfinite(value) and int(value) == value
    else:
        ok = isinstance(value, numbers.Integral) and not isinstance(value, bool)
    if not ok or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def check_fraction(name: str, value: Any, low_open: bool = False, high_open: bool = False) -> float:
    """A number in [0, 1], or with ``low_open``/``high_open`` in (0, 1], [0, 1) or (0, 1).

    :param name: the argument's name, for the message
    :param value: the value to check
    :param low_open: 0 itself is not allowed
    :param high_open: 1 itself is not allowed
    """
    ok = is_number(value) and math.isfinite(value)
    if ok:
        ok = (value > 0.0 if low_open else value >= 0.0) and (value < 1.0 if high_open else value <= 1.0)
    if not ok:
        interval = f"{'(' if low_open else '['}0, 1{')' if high_open else ']'}"
        raise ValueError(f"{name} must be a number in {interval}, got {value!r}")
    return float(value)
