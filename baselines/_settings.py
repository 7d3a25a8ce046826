"""The controllers' settings checked in one place: numbers in range and flags (a ValueError naming the setting),
and one way to give an optional part its settings (an instance, a mapping of its fields, True, None / False)."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import fields
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")


def settings_of(value: Any, cls: type[T], argument: str) -> T | None:
    """``value`` made an instance of the dataclass ``cls``, or None where it is None or False (the part is off).

    :param value: an instance of ``cls``, a mapping of its field names to values, True (its defaults), None or False
    :param cls: the settings' dataclass
    :param argument: the argument's name, for the error
    :raises ValueError: anything else, or a mapping with an unknown setting, naming ``argument``
    """
    if value is None or value is False:
        return None
    if value is True:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, Mapping):
        known = [f.name for f in fields(cls)]
        unknown = sorted(set(value) - set(known))
        if unknown:
            raise ValueError(f"{argument}: unknown settings {unknown}; allowed: {', '.join(known)}")
        return cls(**dict(value))
    raise ValueError(
        f"{argument} must be a {cls.__name__}, a mapping of its settings, True, False or None, got {value!r}"
    )


def check_number(
    value: Any,
    name: str,
    *,
    low: float | None = None,
    high: float | None = None,
    above: bool = False,
    infinite: bool = False,
    integer: bool = False,
) -> None:
    """Refuse a setting that is not a number in its range, with a ValueError naming it.

    :param value: the setting's value (a bool is not a number)
    :param name: its name in the error, e.g. ``"PushRecovery.max_angle"``
    :param low: the smallest allowed value (None: no bound)
    :param high: the largest allowed value (None: no bound)
    :param above: ``low`` itself is not allowed (the value must be > low)
    :param infinite: +-inf is allowed (NaN never is)
    :param integer: the value must be a whole number (an int)
    :raises ValueError: naming ``name``, the range and the value
    """
    kinds = (int, np.integer) if integer else (int, float, np.integer, np.floating)
    if isinstance(value, bool) or not isinstance(value, kinds) or math.isnan(value):
        raise ValueError(f"{name} must be {'an integer' if integer else 'a number'}, got {value!r}")
    if not infinite and not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if low is not None and (value <= low if above else value < low):
        raise ValueError(f"{name} must be {'>' if above else '>='} {low:g}, got {value!r}")
    if high is not None and value > high:
        raise ValueError(f"{name} must be <= {high:g}, got {value!r}")


def check_flag(value: Any, name: str) -> None:
    """Refuse a setting that is not True or False, with a ValueError naming it."""
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be True or False, got {value!r}")


def check_fields(settings: Any, ranges: Mapping[str, tuple], **kinds: Iterable[str]) -> None:
    """Check every field of a settings dataclass: flags are True or False, optional fields may be None, and every
    other field is a finite number (or a tuple or mapping of them) in its range.

    :param settings: the dataclass instance (its class name prefixes the field's in errors)
    :param ranges: field name -> ``(low, high)`` or ``(low, high, above)`` (see :func:`check_number`); a field
        not named here may be any finite number
    :param kinds: ``flags``, ``optional`` (None allowed), ``integers``, ``infinite`` (+-inf allowed): field names
    :raises ValueError: naming ``Class.field``
    """
    flags, optional = set(kinds.get("flags", ())), set(kinds.get("optional", ()))
    integers, infinite = set(kinds.get("integers", ())), set(kinds.get("infinite", ()))
    for f in fields(settings):
        value, name = getattr(settings, f.name), f"{type(settings).__name__}.{f.name}"
        if f.name in flags:
            check_flag(value, name)
            continue
        if value is None and f.name in optional:
            continue
        values = value.values() if isinstance(value, Mapping) else value if isinstance(value, tuple) else (value,)
        rule = ranges.get(f.name, (None, None))
        low, high, above = rule[0], rule[1], len(rule) > 2 and rule[2]
        for v in values:
            check_number(v, name, low=low, high=high, above=above, infinite=f.name in infinite,
                         integer=f.name in integers)  # fmt: skip
