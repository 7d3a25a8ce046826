"""The protocol's outputs: ``robustness.md`` (survival tables, the largest impulse survived per direction, the
grounds, the goals met or missed), ``robustness.csv`` (one row per episode) and ``robustness.png``."""

from __future__ import annotations

import csv
import math
import pathlib
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from humanoid_walk_cli.robustness.protocol import Protocol
from humanoid_walk_cli.robustness.runner import TrialResult, by_test

#: The robustness goals (no aid, v1): these impulses survived, these grounds walked.
GOAL_IMPULSE = 40.0
GOAL_SLOPES = (-5.0, 5.0)
GOAL_SLOPE_DISTANCE = 10.0
GOAL_FRICTION = 0.1
GOAL_FRICTION_DISTANCE = 5.0
#: "Still walking" after the ice: forward at this speed or more over the episode's last 3 s (m/s).
STILL_WALKING_SPEED = 0.3


def _groups(results: Sequence[TrialResult]) -> dict[tuple[str, str], list[TrialResult]]:
    out: dict[tuple[str, str], list[TrialResult]] = {}
    for r in results:
        out.setdefault((r.algo, r.env_id), []).append(r)
    return out


def _span(values: Sequence[float]) -> str:
    return f"{min(values):.1f}-{max(values):.1f}" if values else "-"


def _mean(values: Sequence[float]) -> str:
    finite = [v for v in values if not math.isnan(v)]
    return f"{np.mean(finite):.2f}" if finite else "-"


def largest_survived(pushes: Sequence[TrialResult], direction: str, every: bool) -> float | None:
    """The largest impulse (N*s) of a direction survived in every episode (``every``) or in at least one."""
    best = None
    for impulse in sorted({r.trial.impulse for r in pushes if r.trial.direction == direction}):
        runs = [r for r in pushes if r.trial.direction == direction and r.trial.impulse == impulse]
        ok = all(r.survived for r in runs) if every else any(r.survived for r in runs)
        if ok:
            best = impulse
        elif every:
            break  # the unbroken run from the smallest impulse
    return best


def goals(results: Sequence[TrialResult], protocol: Protocol) -> list[tuple[str, str, str]]:
    """The robustness goals for one agent: (goal, measured, "met"/"missed"/"not in this protocol")."""
    pushes = [r for r in by_test(results, "push") if r.trial.impulse == GOAL_IMPULSE]
    ice = by_test(results, "ice")
    slopes = [r for r in by_test(results, "slope") if r.trial.slope in GOAL_SLOPES]
    ground = [r for r in by_test(results, "friction") if r.trial.friction == GOAL_FRICTION]
    return [
        _goal(
            f"{GOAL_IMPULSE:g} N s pushes, {len(protocol.directions)} directions x phases x seeds",
            pushes, [r for r in pushes if r.survived], lambda ok: f"{len(ok)}/{len(pushes)} survived",
        ),
        _goal(
            "onto ice and off it again: no fall, still walking",
            ice, [r for r in ice if r.survived and r.final_speed >= STILL_WALKING_SPEED],
            lambda ok: f"{len(ok)}/{len(ice)} up and >= {STILL_WALKING_SPEED} m/s at the end",
        ),
        _goal(
            f"+-5 degree slopes: >= {GOAL_SLOPE_DISTANCE:g} m, no fall",
            slopes, [r for r in slopes if r.survived and r.distance >= GOAL_SLOPE_DISTANCE],
            lambda ok: f"{len(ok)}/{len(slopes)} ({_span([r.distance for r in slopes])} m)",
        ),
        _goal(
            # No fall too: a body that lunges and falls past 5 m did not walk there.
            f"friction {GOAL_FRICTION:g} from the start, not told: >= {GOAL_FRICTION_DISTANCE:g} m, no fall",
            ground, [r for r in ground if r.survived and r.distance >= GOAL_FRICTION_DISTANCE],
            lambda ok: f"{len(ok)}/{len(ground)} ({_span([r.distance for r in ground])} m, "
            f"{sum(r.fell for r in ground)} falls)",
        ),
    ]  # fmt: skip


def _goal(name: str, trials: list, passed: list, measured) -> tuple[str, str, str]:
    """One goal's row: met when every trial of it passed; "not in this protocol" when it had none."""
    if not trials:
        return name, "-", "not in this protocol"
    return name, measured(passed), "met" if len(passed) == len(trials) else "missed"


def robustness_markdown(
    results: Sequence[TrialResult], protocol: Protocol, labels: Mapping[str, str], aid: str = "no aid"
) -> str:
    """Every agent's tables.

    :param results: the episodes of every agent
    :param protocol: the protocol they ran
    :param labels: algo name -> display name
    :param aid: the aid level, in words
    """
    p = protocol
    lines = [
        f"Protocol: reset seeds {', '.join(map(str, p.seeds))}; pushes of {p.push_seconds:g} s at the centre of mass "
        f"in the first stride after {p.push_after_s:g} s, phases {', '.join(f'{v:g}' for v in p.phases)}, survived "
        f"= no fall {p.recovery_s:g} s after the push; grounds over {p.episode_s:.1f} s episodes. Deterministic "
        "actions.",
        "",
    ]
    for (algo, env_id), runs in _groups(results).items():
        label = labels.get(algo, algo)
        nominal = by_test(runs, "nominal")
        lines += [f"## {label} on {env_id} ({aid})", ""]
        falls = sum(r.fell for r in nominal)
        lines.append(
            f"Unperturbed: {len(nominal) - falls}/{len(nominal)} without a fall, "
            f"{_span([r.distance for r in nominal])} m in {_span([r.seconds for r in nominal])} s, "
            f"{_mean([r.velocity for r in nominal])} m/s."
        )
        lines.append("")
        pushes = by_test(runs, "push")
        if pushes:
            impulses = sorted({r.trial.impulse for r in pushes})
            lines.append(
                "| push direction | " + " | ".join(f"{j:g} N s" for j in impulses)
                + " | largest survived every time | largest survived once |"
            )
            lines.append("|---|" + "---|" * (len(impulses) + 2))
            for direction in p.directions:
                cells = []
                for j in impulses:
                    group = [r for r in pushes if r.trial.direction == direction and r.trial.impulse == j]
                    cells.append(f"{sum(r.survived for r in group)}/{len(group)}")
                every = largest_survived(pushes, direction, every=True)
                once = largest_survived(pushes, direction, every=False)
                lines.append(
                    f"| {direction} | " + " | ".join(cells)
                    + f" | {'-' if every is None else f'{every:g} N s'} | {'-' if once is None else f'{once:g} N s'} |"
                )
            by_time = any(r.trial.phase_by_time for r in pushes)
            if by_time:
                lines.append("")
                lines.append(f"(No strides found in some nominal runs: pushed at {p.push_after_s:g} s + phase.)")
            lines.append("")
        grounds = by_test(runs, "friction") + by_test(runs, "slope") + by_test(runs, "ice") + by_test(runs, "sensors")
        if grounds:
            lines.append("| ground | no fall | distance (m) | speed over the last 3 s (m/s, mean) |")
            lines.append("|---|---|---|---|")
            for key, group in _ground_groups(grounds, p).items():
                ok = sum(r.survived for r in group)
                lines.append(
                    f"| {key} | {ok}/{len(group)} | {_span([r.distance for r in group])} "
                    f"| {_mean([r.final_speed for r in group])} |"
                )
            lines.append("")
        lines.append("| goal | measured | |")
        lines.append("|---|---|---|")
        lines += [f"| {g} | {m} | {v} |" for g, m, v in goals(runs, p)]
        lines.append("")
    return "\n".join(lines)


def _ground_groups(grounds: Sequence[TrialResult], p: Protocol) -> dict[str, list[TrialResult]]:
    out: dict[str, list[TrialResult]] = {}
    for r in grounds:
        t = r.trial
        if t.test == "friction":
            key = f"friction {t.friction:g} from the start (not told)"
        elif t.test == "slope":
            key = f"slope {t.slope:+g} deg ({'uphill' if t.slope > 0 else 'downhill'})"
        elif t.test == "sensors":
            key = f"sensors {t.sensors} ({_sensor_words(t.env_kwargs)}), level nominal ground"
        else:
            key = f"ice: friction {t.friction:g} from {p.ice_on_s:g} s to {p.ice_off_s:g} s (not told)"
        out.setdefault(key, []).append(r)
    return out


def _sensor_words(kwargs: Mapping[str, Any]) -> str:
    words = []
    for name, value in kwargs.items():
        if name == "control_delay":
            words.append(f"delay {value} step{'s' if value != 1 else ''}")
        elif isinstance(value, Mapping):
            kind = "noise" if name == "sensor_noise" else "bias"
            words += [f"{channel} {kind} {v:g}" for channel, v in value.items()]
        else:
            words.append(f"{value} noise")
    return ", ".join(words)


def write_robustness_csv(results: Sequence[TrialResult], path: pathlib.Path) -> pathlib.Path:
    """One row per episode."""
    rows = [r.row() for r in results]
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["algo"])
        writer.writeheader()
        writer.writerows(rows)
    return path


def plot_robustness(
    results: Sequence[TrialResult], path: pathlib.Path, labels: Mapping[str, str], subtitle: str = ""
) -> pathlib.Path:
    """Push survival against impulse per direction, and distance against friction and slope, per agent."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    styles = ["-", "--", ":", "-."]
    colours = {"forward": "tab:blue", "backward": "tab:orange", "left": "tab:green", "right": "tab:red"}
    for k, ((algo, _env), runs) in enumerate(_groups(results).items()):
        style, label = styles[k % len(styles)], labels.get(algo, algo)
        pushes = by_test(runs, "push")
        for direction in sorted({r.trial.direction for r in pushes}, key=list(colours).index):
            impulses = sorted({r.trial.impulse for r in pushes if r.trial.direction == direction})
            rates = [
                np.mean([r.survived for r in pushes if r.trial.direction == direction and r.trial.impulse == j])
                for j in impulses
            ]
            axes[0].plot(impulses, rates, style, marker="o", color=colours[direction], label=f"{label}: {direction}")
        for ax, test, attribute in ((axes[1], "friction", "friction"), (axes[2], "slope", "slope")):
            group = by_test(runs, test)
            if test == "slope":
                group = group + by_test(runs, "nominal")  # the level ground is slope 0
            xs = sorted({getattr(r.trial, attribute) for r in group})
            means, lows, highs = [], [], []
            for x in xs:
                d = [r.distance for r in group if getattr(r.trial, attribute) == x]
                means.append(np.mean(d))
                lows.append(np.mean(d) - min(d))
                highs.append(max(d) - np.mean(d))
            if xs:
                ax.errorbar(xs, means, yerr=[lows, highs], fmt=style, marker="o", capsize=3, label=label)
    axes[0].set(xlabel="push impulse (N s, over 0.2 s)", ylabel="survived (share of episodes)", ylim=(-0.05, 1.05))
    axes[0].axvline(GOAL_IMPULSE, color="grey", lw=0.8)
    axes[1].set(xlabel="ground friction from the start (not told)", ylabel="distance in the episode (m)")
    axes[1].set_xscale("log")
    axes[2].set(xlabel="ground slope (deg, + uphill)", ylabel="distance in the episode (m)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("robustness: pushes, friction, slopes (no aid)" + (f"\n{subtitle}" if subtitle else ""), fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
