"""The reset seeds kept back for headline figures: no search, tuning or best-model selection may use them.

Every figure that a README or docs page leads with is measured on ``HELD_OUT_SEEDS``. Searches, tuning
runs and the evaluations that pick a best model call :func:`refuse_held_out` on the seeds they are
given, so a held-out seed cannot leak into a choice by accident.
"""

from __future__ import annotations

from collections.abc import Iterable

#: 100 reset seeds that nothing chooses with: evaluation only.
HELD_OUT_SEEDS = range(90_000, 90_100)


def is_held_out(seed: int) -> bool:
    """True if ``seed`` is one of :data:`HELD_OUT_SEEDS`."""
    return int(seed) in HELD_OUT_SEEDS


def held_out_seeds(n: int) -> list[int]:
    """The first ``n`` held-out reset seeds (1 <= n <= 100)."""
    if not 1 <= int(n) <= len(HELD_OUT_SEEDS):
        raise ValueError(f"n must be between 1 and {len(HELD_OUT_SEEDS)}, got {n!r}")
    return list(HELD_OUT_SEEDS[: int(n)])


def refuse_held_out(seeds: Iterable[int] | int | None, what: str) -> None:
    """Raise ValueError if any of ``seeds`` is held out; ``what`` names the argument (e.g. ``"eval_seeds"``)."""
    if seeds is None:
        return
    seeds = [seeds] if isinstance(seeds, int) else list(seeds)
    leaked = [int(s) for s in seeds if is_held_out(s)]
    if leaked:
        raise ValueError(
            f"{what} must not use the held-out reset seeds {HELD_OUT_SEEDS.start}-{HELD_OUT_SEEDS.stop - 1} "
            f"(kept for headline figures only), got {leaked}"
        )
