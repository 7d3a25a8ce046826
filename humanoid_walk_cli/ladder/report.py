"""The aid ladder's outputs: ``ladder.md``/``ladder.csv`` (per agent and level: distance, episode
length, falls/min, velocity, reliance, with intervals over seeds (a range below 5); the lowest walking level in N*m and
in m*g*h) and ``ladder.png`` (distance against aid level, one line per agent)."""

from __future__ import annotations

import csv
import math
import pathlib
from collections.abc import Sequence

from humanoid_walk_cli.ladder.run import WALKING_STEPS, WALKING_VELOCITY, Ladder, describe_level
from humanoid_walk_cli.stats import format_interval

_COLUMNS = ("distance", "episode_length", "velocity", "reliance")


def write_ladder_csv(ladders: Sequence[Ladder], path: pathlib.Path) -> pathlib.Path:
    """:param ladders: the agents' ladders
    :param path: the CSV to write"""
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        header = ["env_id", "algo", "level", "level_mgh", "episodes"]
        header += [f"{c}_{s}" for c in _COLUMNS for s in ("iqm", "low", "high", "interval")]
        header += ["falls_per_min", "walks"]
        writer.writerow(header)
        for ladder in ladders:
            for row in ladder.rows():
                writer.writerow([row[k] if isinstance(row[k], (str, bool)) else f"{row[k]:.6g}" for k in header])
    return path


def _cell(row: dict, key: str, digits: int) -> str:
    point, low, high = row[f"{key}_iqm"], row[f"{key}_low"], row[f"{key}_high"]
    return format_interval(point, low, high, row[f"{key}_interval"], digits)


def ladder_markdown(ladders: Sequence[Ladder], labels: dict[str, str] | None = None) -> str:
    """The ladders as markdown: one table per agent, and a summary of the lowest walking levels.

    :param ladders: the agents' ladders
    :param labels: algo name -> display name
    """
    labels = labels or {}
    lines = [
        "| agent | env | lowest walking aid |",
        "|---|---|---|",
    ]
    for ladder in ladders:
        level = describe_level(ladder.lowest_walking_level, ladder.toppling_stiffness)
        lines.append(f"| {labels.get(ladder.algo, ladder.algo)} | {ladder.env_id} | {level} |")
    lines += [
        "",
        f"Walking: every episode lasts {WALKING_STEPS} control steps without a fall and the mean velocity is"
        f" >= {WALKING_VELOCITY} m/s; the lowest walking aid is the lowest level of the unbroken walking run"
        " from the top. kd = kp / 10; the yaw aid scales with kp (0: no aid at all).",
        "",
    ]
    for ladder in ladders:
        lines += [
            f"#### {labels.get(ladder.algo, ladder.algo)} on {ladder.env_id} "
            f"(m g h = {ladder.toppling_stiffness:.0f} N m)",
            "",
            "| kp (N m) | kp / m g h | episodes | distance (m) | episode length (steps) | falls / min "
            "| velocity (m/s) | aid reliance | walks |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for row in ladder.rows():
            cells = [
                f"{row['level']:.0f}",
                f"{row['level_mgh']:.2f}",
                str(row["episodes"]),
                _cell(row, "distance", 1),
                _cell(row, "episode_length", 0),
                f"{row['falls_per_min']:.1f}",
                _cell(row, "velocity", 2),
                _cell(row, "reliance", 2),
                "yes" if row["walks"] else "no",
            ]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines.append(
        "Each cell: IQM over the level's episodes (one per seed); beside it [its 95% percentile bootstrap "
        "interval] from 5 episodes on, (range min to max) of the episodes below 5, which is no confidence "
        "interval; one episode: no interval."
    )
    return "\n".join(lines) + "\n"


def plot_ladders(
    ladders: Sequence[Ladder], path: pathlib.Path, labels: dict[str, str] | None = None, subtitle: str = ""
) -> pathlib.Path:
    """Distance per episode against the aid level, one line per agent (band: the episodes' range
    below 5 episodes, the 95% bootstrap interval from 5), one panel per env.

    :param ladders: the agents' ladders
    :param path: the PNG to write
    :param labels: algo name -> display name
    :param subtitle: a line under the title
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    labels = labels or {}
    envs = list(dict.fromkeys(lad.env_id for lad in ladders))
    fig, axes = plt.subplots(1, len(envs), figsize=(6.5 * len(envs), 4.4), squeeze=False, sharey=True)
    for ax, env_id in zip(axes[0], envs):
        mgh = math.nan
        for ladder in (lad for lad in ladders if lad.env_id == env_id):
            mgh = ladder.toppling_stiffness
            rows = ladder.rows()
            x = np.array([r["level"] for r in rows])
            point = np.array([r["distance_iqm"] for r in rows])
            low = np.array([r["distance_low"] for r in rows])
            high = np.array([r["distance_high"] for r in rows])
            line = ax.plot(x, point, marker="o", label=labels.get(ladder.algo, ladder.algo))[0]
            ax.fill_between(x, np.where(np.isnan(low), point, low), np.where(np.isnan(high), point, high),
                            color=line.get_color(), alpha=0.15)  # fmt: skip
        if math.isfinite(mgh):
            ax.axvline(mgh, color="grey", linestyle=":", linewidth=1)
            ax.text(mgh, ax.get_ylim()[1], " m g h", color="grey", va="top", fontsize=8)
        ax.set_xscale("symlog", linthresh=50.0)
        ax.invert_xaxis()  # the aid drops from left to right, as a curriculum lowers it
        ax.set_xlabel("balance aid kp (N m), kd = kp / 10")
        ax.set_title(env_id)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(f"distance per episode (m), {WALKING_STEPS} control steps at most")
    axes[0][-1].legend(fontsize=8)
    fig.suptitle("How much help does each agent need?" + (f"\n{subtitle}" if subtitle else ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
