"""``results.csv`` and ``results.md``: per ground and agent, the IQM over seeds and its interval (the seeds' range
below 5 seeds, a 95% bootstrap interval from 5: ``stats.seed_interval``) of the final interval's velocity,
the evaluation's velocity, distance, falls and cost of transport, and the budget and wall time of training;
and each agent's gait (``gait_results``) beside typical adult walking."""

from __future__ import annotations

import csv
import math
import pathlib
from collections.abc import Sequence
from dataclasses import dataclass, field

from humanoid_walk_cli.gait_results import GAIT_COLUMNS, gait_heading, gait_word, legend, reference_row
from humanoid_walk_cli.records import RunSummary, aid_words, run_aid_kp
from humanoid_walk_cli.stats import INTERVAL_NOTE, format_interval, interval_kind, runs_measured, seed_interval

_NAN = math.nan


@dataclass(frozen=True)
class Column:
    """One measured quantity: one place for its CSV name, its markdown heading and how a run gives it.

    :param key: the CSV column stem (``<key>_iqm``, ``<key>_low``, ``<key>_high``, ``<key>_interval``)
    :param heading: the markdown heading
    :param digits: decimals in the markdown
    """

    key: str
    heading: str
    digits: int

    def value(self, run: RunSummary) -> float:
        """The quantity of one run (NaN where it was not measured).

        :param run: a run's summary
        """
        evaluation = run.evaluation or {}
        return {
            "final_velocity": run.final_velocity,
            "eval_velocity": evaluation.get("forward_velocity", _NAN),
            "eval_walking_velocity": evaluation.get("walking_velocity", _NAN),
            "eval_distance": evaluation.get("mean_distance", _NAN),
            "eval_distance_before_fall": evaluation.get("mean_distance_before_fall", _NAN),
            "eval_falls_per_min": evaluation.get("falls_per_min", _NAN),
            "eval_cost_of_transport": evaluation.get("cost_of_transport", _NAN),
            "eval_cost_of_transport_with_assist": evaluation.get("cost_of_transport_with_assist", _NAN),
            "eval_assist_kp": evaluation.get("assist_kp", _NAN),
            "eval_assist_torque": evaluation.get("assist_torque", _NAN),
            "eval_assist_reliance": evaluation.get("assist_reliance", _NAN),
            "eval_assist_positive_work": evaluation.get("assist_positive_work", _NAN),
            "eval_assist_negative_work": evaluation.get("assist_negative_work", _NAN),
            "eval_episode_length": evaluation.get("mean_episode_length", _NAN),
            "ladder_lowest_walking_kp": _lowest_walking(run),
            "curriculum_lowest_walking_kp": (run.assist_curriculum or {}).get("lowest_walking_kp", _NAN),
            "train_falls_per_min": run.train.get("falls_per_min", _NAN),
            "control_steps": float(run.control_steps),
            "wall_time": run.wall_time,
        }[self.key]


def _lowest_walking(run: RunSummary) -> float:
    """The run's lowest walking aid on its ladder; NaN without a ladder or if it walked at no level."""
    level = (run.ladder or {}).get("lowest_walking_level")
    return _NAN if level is None else float(level)


#: What the evaluation's figures measure, under every table: the velocity and the distance differ when a run falls.
MEASURES_NOTE = (
    "The evaluation runs the policy greedily for the eval steps in each of the run's envs, starting a new episode "
    "after each end. *eval velocity, falls counted*: forward progress over the simulated time, a fall's jump back "
    "to the start counted as negative progress (the paper's measure: a fall costs the distance it walked), so a "
    "run that falls near the end of a long walk scores low; *eval walking speed*: the same progress without the "
    "jumps back, how fast it moves while up; *eval distance / episode* and *episode length*: means over the "
    "episodes that ended within the evaluation (one that falls at step 961 of 1000 counts its whole distance)."
)

COLUMNS = (
    Column("final_velocity", "velocity, final interval (m/s)", 2),
    Column("eval_velocity", "eval velocity, falls counted (m/s)", 2),
    Column("eval_walking_velocity", "eval walking speed (m/s)", 2),
    Column("eval_distance", "eval distance / episode (m)", 1),
    Column("eval_distance_before_fall", "eval distance before the fall (m)", 1),
    Column("eval_falls_per_min", "eval falls / min", 1),
    Column("eval_episode_length", "eval episode length (steps)", 0),
    Column("eval_cost_of_transport", "eval cost of transport", 2),
    Column("eval_cost_of_transport_with_assist", "eval CoT + aid's positive work", 2),
    Column("eval_assist_kp", "eval aid kp (N m)", 0),
    Column("eval_assist_torque", "eval aid mean |roll/pitch torque| (N m)", 0),
    Column("eval_assist_reliance", "eval aid reliance (per m g h)", 2),
    Column("eval_assist_positive_work", "eval aid work + (J)", 0),
    Column("eval_assist_negative_work", "eval aid work - (J)", 0),
    Column("ladder_lowest_walking_kp", "ladder: lowest walking aid (N m)", 0),
    Column("curriculum_lowest_walking_kp", "curriculum: lowest aid walked in training (N m)", 0),
    Column("train_falls_per_min", "training falls / min", 1),
    Column("control_steps", "training control steps", 0),
    Column("wall_time", "wall time (s)", 0),
)


@dataclass(frozen=True)
class Row:
    """One agent on one ground.

    :param env_id: the env id
    :param algo: the algo name
    :param label: the agent's display name
    :param seeds: number of runs
    :param interrupted: runs stopped early
    :param stats: per column key (``COLUMNS`` and ``GAIT_COLUMNS``), (IQM, low, high) over seeds
    :param kinds: per column key, what (low, high) is: ``stats.RANGE`` (below 5 seeds) or ``stats.CI95``
    :param gait: the evaluation's biomechanical gait word over the seeds (``gait_results.gait_word``)
    :param aid: the aid level the runs were judged at, in words (``records.aid_words``: "no aid", "aid kp 1500")
    """

    env_id: str
    algo: str
    label: str
    seeds: int
    interrupted: int
    stats: dict[str, tuple[float, float, float]]
    gait: str = "n/a"
    aid: str = "aid n/a"
    kinds: dict[str, str] = field(default_factory=dict)


def rows(runs: Sequence[RunSummary], labels: dict[str, str]) -> list[Row]:
    """Group runs by (env, algo), in the order they first appear.

    :param runs: every run's summary
    :param labels: algo name -> display name
    """
    groups: dict[tuple[str, str], list[RunSummary]] = {}
    for run in runs:
        groups.setdefault((run.env_id, run.algo), []).append(run)
    out = []
    for (env_id, algo), group in groups.items():
        stats, kinds = {}, {}
        for column in (*COLUMNS, *GAIT_COLUMNS):
            values = [column.value(r) for r in group]
            point, low, high = seed_interval(values)
            stats[column.key] = (float(point), float(low), float(high))
            kinds[column.key] = interval_kind(runs_measured(values))
        interrupted = sum(r.interrupted for r in group)
        aid = aid_words([run_aid_kp(r) for r in group])
        label = labels.get(algo, algo)
        out.append(Row(env_id, algo, label, len(group), interrupted, stats, gait_word(group), aid, kinds))
    return out


def write_csv(table: Sequence[Row], path: pathlib.Path) -> pathlib.Path:
    """:param table: the rows
    :param path: the CSV to write"""
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        columns = (*COLUMNS, *GAIT_COLUMNS)
        stems = [f"{c.key}_{s}" for c in columns for s in ("iqm", "low", "high", "interval")]
        writer.writerow(["env_id", "algo", "aid", "seeds", "interrupted", "eval_gait", *stems])
        for row in table:
            cells = []
            for c in columns:
                cells += ["n/a" if math.isnan(v) else f"{v:.6g}" for v in row.stats[c.key]]
                cells.append(row.kinds.get(c.key, ""))
            writer.writerow([row.env_id, row.algo, row.aid, row.seeds, row.interrupted, row.gait, *cells])
    return path


def _cell(row: Row, key: str, digits: int) -> str:
    return format_interval(*row.stats[key], row.kinds.get(key, interval_kind(row.seeds)), digits)


def markdown(table: Sequence[Row], header: str = "") -> str:
    """The table as markdown, one block per ground.

    :param table: the rows
    :param header: lines put above the tables (command, seeds, budget, machine)
    """
    lines = [header.rstrip(), ""] if header else []
    for env_id in dict.fromkeys(r.env_id for r in table):
        lines += [f"### {env_id}", ""]
        lines.append("| agent | aid | seeds | eval gait | " + " | ".join(c.heading for c in COLUMNS) + " |")
        lines.append("|---|---|---|---|" + "---|" * len(COLUMNS))
        for row in (r for r in table if r.env_id == env_id):
            seeds = f"{row.seeds}" + (f" ({row.interrupted} interrupted)" if row.interrupted else "")
            cells = [_cell(row, c.key, c.digits) for c in COLUMNS]
            lines.append(f"| {row.label} | {row.aid} | {seeds} | {row.gait} | " + " | ".join(cells) + " |")
        lines += ["", f"Gait in evaluation, {env_id}:", "", gait_heading(), "|---|---|" + "---|" * len(GAIT_COLUMNS)]
        lines.append(reference_row())
        for row in (r for r in table if r.env_id == env_id):
            cells = [_cell(row, c.key, c.digits) for c in GAIT_COLUMNS]
            lines.append(f"| {row.label} ({row.aid}) | {row.gait} | " + " | ".join(cells) + " |")
        lines += ["", legend(), ""]
    lines.append(f"{MEASURES_NOTE}\n")
    lines.append(f"Each cell: {INTERVAL_NOTE}.")
    return "\n".join(lines) + "\n"


def write_markdown(table: Sequence[Row], path: pathlib.Path, header: str = "") -> pathlib.Path:
    """:param table: the rows
    :param path: the markdown file to write
    :param header: lines above the tables"""
    path.write_text(markdown(table, header))
    return path
