"""'Did you mean' hints for misspelt names: a mistyped env argument or sensor channel names the nearest right one,
as the command line does for its options (``gymnasium.make("HumanoidWalk-v1", groud_friction=0.5)``: "unknown
argument 'groud_friction'; did you mean 'ground_friction'?").
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable


def did_you_mean(name: str, allowed: Iterable[str]) -> str:
    """``"; did you mean 'ground_friction'?"`` for the closest of ``allowed``, or ``""`` when none is close.

    :param name: the name as given
    :param allowed: the names that exist
    """
    close = difflib.get_close_matches(name, list(allowed), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""
