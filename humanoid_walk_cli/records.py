"""A run's measured records on disk: ``intervals.csv`` (the forward-velocity curve) and ``summary.json``
(training and evaluation totals, budget, wall time), written by ``train`` and read by ``compare``."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import pathlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from humanoid_walk_env.metrics import IntervalRecord, WalkingSummary

INTERVALS_FILE = "intervals.csv"
SUMMARY_FILE = "summary.json"
INTERVAL_FIELDS = (
    "control_steps",
    "sim_time",
    "forward_velocity",
    "falls_per_min",
    "cost_of_transport",
    "assist_kp",
    "assist_torque",
    "assist_reliance",
    "assist_positive_work",
    "assist_negative_work",
    "cost_of_transport_with_assist",
)


@dataclass
class RunSummary:
    """What one run of one agent on one env measured.

    :param algo: the algo name
    :param env_id: the env id
    :param seed: the seed
    :param control_steps: control steps simulated in training (all envs)
    :param agent_steps: agent steps of training (``learn``'s timesteps)
    :param wall_time: seconds of training
    :param interrupted: True if the run was stopped before its budget
    :param final_velocity: forward velocity of the last full interval of training, m/s (NaN if none)
    :param train: the training totals (``WalkingSummary`` as a dict)
    :param evaluation: the evaluation totals after training, or None if there was none
    :param model_path: the saved model zip, or None for a fixed policy
    :param assist_curriculum: what an aid curriculum reached (final and lowest walking kp, its history),
        or None for a fixed aid
    :param ladder: the aid ladder after training (``Ladder.to_dict``), or None
    """

    algo: str
    env_id: str
    seed: int | None
    control_steps: int
    agent_steps: int
    wall_time: float
    interrupted: bool
    final_velocity: float
    train: dict[str, float]
    evaluation: dict[str, float] | None
    model_path: str | None
    assist_curriculum: dict[str, Any] | None = None
    ladder: dict[str, Any] | None = None


def aid_words(kps: Any) -> str:
    """The aid level of one run or of several, in words: ``no aid`` (kp 0), ``aid kp 1500`` (N m, the mean
    roll/pitch stiffness measured over the episodes), ``aid kp 200-1500`` over runs that differ, ``aid n/a``
    where it was not measured.

    :param kps: one kp or an iterable of them (NaN: not measured)
    """
    values = [float(k) for k in (kps if isinstance(kps, (list, tuple)) else [kps])]
    measured = sorted({round(k, 1) for k in values if not math.isnan(k)})
    if not measured:
        return "aid n/a"
    if measured == [0.0]:
        return "no aid"
    if len(measured) == 1:
        return f"aid kp {measured[0]:g}"
    return f"aid kp {measured[0]:g}-{measured[-1]:g}"


def env_aid_words(env_kwargs: dict[str, Any], curriculum: bool = False) -> str:
    """The aid level a run's env is built with, in words, before anything is measured.

    :param env_kwargs: the env's keyword arguments (the env's default: no aid; kp 1500 N m when on)
    :param curriculum: an ``AssistCurriculum`` lowers the aid during training
    """
    if not env_kwargs.get("balance_assist", False):
        return "no aid"
    words = f"aid kp {float(env_kwargs.get('assist_kp', 1500.0)):g}"
    return words + ", lowered by AssistCurriculum" if curriculum else words


def run_aid_kp(summary: RunSummary) -> float:
    """The aid level a run was judged at: its evaluation's mean kp, else its training's (NaN if neither).

    :param summary: the run
    """
    source = summary.evaluation if summary.evaluation else summary.train
    return float((source or {}).get("assist_kp", math.nan))


def summary_dict(summary: WalkingSummary) -> dict[str, Any]:
    """A ``WalkingSummary`` as plain floats (numpy scalars do not go into JSON), its gait flattened:
    ``gait`` (the word), ``gait_reason``, ``gait_contact_rate`` and ``gait_<figure>`` (None where n/a).

    :param summary: the totals
    """
    out: dict[str, Any] = {}
    for f in dataclasses.fields(summary):
        value = getattr(summary, f.name)
        if f.name == "gait":
            if value is not None:
                out.update(value.as_dict())
        else:
            out[f.name] = float(value)
    return out


def write_intervals(path: pathlib.Path, intervals: list[IntervalRecord]) -> None:
    """:param path: the CSV file
    :param intervals: the finished intervals of a run"""
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(INTERVAL_FIELDS)
        for record in intervals:
            writer.writerow([getattr(record, name) for name in INTERVAL_FIELDS])


def read_intervals(path: pathlib.Path) -> dict[str, list[float]]:
    """:param path: a CSV written by :func:`write_intervals`
    :return: one list per column"""
    columns: dict[str, list[float]] = {name: [] for name in INTERVAL_FIELDS}
    with path.open(newline="") as stream:
        for row in csv.DictReader(stream):
            for name in INTERVAL_FIELDS:
                # Files written before the aid was accounted for lack its columns: NaN there.
                columns[name].append(float(row.get(name) or "nan"))
    return columns


def _json_safe(value: Any) -> Any:
    # JSON has no NaN: store it as null and read it back as NaN.
    if isinstance(value, float) and math.isnan(value):
        return None
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    return value


def write_summary(path: pathlib.Path, summary: RunSummary) -> None:
    """:param path: the JSON file
    :param summary: the run's summary"""
    path.write_text(json.dumps(_json_safe(dataclasses.asdict(summary)), indent=2) + "\n")


def read_summary(path: pathlib.Path) -> RunSummary:
    """:param path: a JSON file written by :func:`write_summary`"""
    data = json.loads(path.read_text())

    def nan(value: Any) -> Any:
        if value is None:
            return math.nan
        if isinstance(value, dict):
            return {k: nan(v) for k, v in value.items()}
        return value

    for key in ("final_velocity", "train"):
        data[key] = nan(data[key])
    if data["evaluation"] is not None:
        data["evaluation"] = nan(data["evaluation"])
    return RunSummary(**data)
