"""Parses the command line's ``key:value`` lists (``--env-kwargs``, ``--hyperparams``) as rl-zoo3 does."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import yaml


class UsageError(ValueError):
    """Bad command-line input: ``__main__`` turns it into a one-line message and exit code 2."""


def parse_value(text: str) -> Any:
    """A YAML scalar or flow value: ``0.1`` -> float, ``true`` -> bool, ``[64, 64]`` -> list, else the string.

    :param text: the value as typed
    """
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        # Not valid YAML (e.g. an unbalanced bracket): keep what was typed, the consumer checks it.
        return text


def parse_key_values(items: Sequence[str] | None, argument: str) -> dict[str, Any]:
    """``["friction:0.1", "balance_assist:false"]`` -> ``{"friction": 0.1, "balance_assist": False}``.

    :param items: the words given after the option
    :param argument: the option's name, for the error message
    :raises UsageError: an item without ``key:value`` form
    """
    parsed: dict[str, Any] = {}
    for item in items or ():
        key, sep, value = item.partition(":")
        key = key.strip()
        if not sep or not key or not value.strip():
            raise UsageError(f"{argument}: expected key:value (e.g. friction:0.1), got {item!r}")
        if not key.replace("_", "").replace(".", "").isalnum():
            raise UsageError(f"{argument}: the key must be a name (letters, digits, _), got {key!r} in {item!r}")
        parsed[key] = parse_value(value)
    return parsed
