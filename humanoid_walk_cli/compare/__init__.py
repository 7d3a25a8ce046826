"""``humanoid-walk compare``: every agent on every ground over several seeds (``run``), locally in
``-j`` processes or spread over machines through an Optuna study (``queue``).

``compare``, ``CompareConfig`` and ``QUICK`` are importable from here; they load on first use, so
that parsing the command line does not import the training stack."""

from __future__ import annotations

from typing import Any

__all__ = ["QUICK", "CompareConfig", "compare"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from humanoid_walk_cli.compare import run

        return getattr(run, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
