"""One way to give a controller's optional part its settings: an instance, a mapping of its fields, True (the
defaults) or None / False (off). BalancedGait's ``sensing`` and ``recovery`` arguments both take it."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from typing import Any, TypeVar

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
