"""The gait columns of ``results.csv`` / ``results.md``: each agent's evaluation gait beside typical adult
walking, and the biomechanical word (walk, run, hop, skip) over its seeds."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from humanoid_walk_cli.records import RunSummary

# humanoid_walk_env.metrics brings SB3 and torch: imported only when a table is written.


@dataclass(frozen=True)
class GaitColumn:
    """One gait figure of the evaluation (``summary.json``'s ``gait_<figure>``).

    :param key: the CSV column stem
    :param figure: the evaluation key's figure name
    :param heading: the markdown heading
    :param digits: decimals in the markdown
    :param reference: the field of ``gait_parameters.Reference`` (typical adult walking) for this figure
    """

    key: str
    figure: str
    heading: str
    digits: int
    reference: str

    def value(self, run: RunSummary) -> float:
        """The figure of one run, NaN where it is n/a (the table prints "n/a")."""
        value = (run.evaluation or {}).get(f"gait_{self.figure}")
        return math.nan if value is None else float(value)


GAIT_COLUMNS = (
    GaitColumn("eval_gait_cadence", "cadence", "cadence (steps/min)", 0, "cadence"),
    GaitColumn("eval_gait_step_length", "step_length", "step length (m)", 2, "step_length"),
    GaitColumn("eval_gait_stride_length", "stride_length", "stride length (m)", 2, "stride_length"),
    GaitColumn("eval_gait_duty_factor_left", "duty_factor_left", "duty factor L", 2, "duty_factor"),
    GaitColumn("eval_gait_duty_factor_right", "duty_factor_right", "duty factor R", 2, "duty_factor"),
    GaitColumn("eval_gait_double_support", "double_support", "double support", 2, "double_support"),
    GaitColumn("eval_gait_flight", "flight", "flight", 2, "flight"),
    GaitColumn("eval_gait_step_time_si", "step_time_si", "step time SI (%)", 0, "symmetry"),
    GaitColumn("eval_gait_step_length_si", "step_length_si", "step length SI (%)", 0, "symmetry"),
    GaitColumn("eval_gait_step_width", "step_width", "step width (m)", 2, ""),
    GaitColumn("eval_gait_heading_drift", "heading_drift", "heading drift (m/m)", 3, ""),
)

def legend() -> str:
    """What the gait words mean, below a gait table."""
    from humanoid_walk_env.metrics.gait_parameters import (
        FLIGHT_TOLERANCE,
        LIMP_DUTY_DIFFERENCE,
        LIMP_SYMMETRY_INDEX,
        WALK_ALTERNATION,
        WALK_DUTY_FACTOR,
    )

    return (
        f"*walk*: no flight phase (both feet off the ground at most {FLIGHT_TOLERANCE:.0%} of the time, stance "
        f"debounced over gaps under 50 ms), duty factor >= {WALK_DUTY_FACTOR} and at least {WALK_ALTERNATION:.0%} "
        f"of successive heel strikes by the other foot, step length and step time symmetry indices within "
        f"+-{LIMP_SYMMETRY_INDEX:g}% and duty factors within {LIMP_DUTY_DIFFERENCE:g} of each other; *limp*: "
        "such a walk beyond one of those symmetry bounds (an asymmetric walk); *shuffle*: no flight, but the "
        "strikes do not alternate; "
        "*run*: alternating feet with flight; *hop*: both feet land together, or one foot again and again; "
        "*skip*: each foot lands twice in a row. Flight is the debounced figure. Double support: both feet down "
        "after one landed while the other stood. SI: symmetry index, 100 (L - R) / mean. Contacts counted at the "
        "physics rate; the reference and its sources: docs/gait_lab.md."
    )


def gait_word(runs: Sequence[RunSummary]) -> str:
    """The seeds' gait words: one word if they agree, else each with its count ("run 2, hop 1").

    :param runs: the runs of one agent on one ground
    """
    words = Counter(str((r.evaluation or {}).get("gait") or "n/a") for r in runs)
    if len(words) == 1:
        return next(iter(words))
    return ", ".join(f"{word} {n}" for word, n in words.most_common())


def gait_heading() -> str:
    """The markdown heading line of a gait table."""
    return "| agent | gait | " + " | ".join(c.heading for c in GAIT_COLUMNS) + " |"


def reference_row() -> str:
    """The markdown row of typical adult walking."""
    from humanoid_walk_env.metrics.gait_parameters import REFERENCE

    cells = " | ".join(getattr(REFERENCE, c.reference) if c.reference else "-" for c in GAIT_COLUMNS)
    return f"| *adult walking, {REFERENCE.speed} (reference)* | {REFERENCE.gait} | {cells} |"
