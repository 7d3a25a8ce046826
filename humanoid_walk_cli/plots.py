"""``forward_velocity.png``: forward velocity against simulated time, one curve per agent (the IQM over
seeds, its band, the seeds' range below 5 seeds and the 95% bootstrap interval from 5, and every seed's
curve drawn thin under it), one panel per ground: the
paper's Figures 3 and 4 side by side. The paper's plateaus are in its own "units/s", not m/s, so they
are not drawn on this m/s axis (the results page compares them in words)."""

from __future__ import annotations

import pathlib
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")  # headless: compare runs on servers and in CI
import matplotlib.pyplot as plt
import numpy as np

from humanoid_walk_cli.stats import MIN_BOOTSTRAP_RUNS, seed_interval

PAPER_FIGURE = {"HumanoidWalk-v0": "Figure 3, high friction", "HumanoidWalkSlippery-v0": "Figure 4, low friction"}

#: One curve: per seed, the interval times (s) and velocities (m/s).
SeedCurves = Sequence[tuple[Sequence[float], Sequence[float]]]


def seed_band(curves: SeedCurves) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Time, IQM, the band's lower and upper edge (``stats.seed_interval``), and the seeds' curves (seeds x
    intervals), cut to the shortest seed's curve.

    All seeds of an agent share the interval length, so the k-th intervals line up; their times can
    differ by an action repeat's overshoot, hence the mean time.

    :param curves: per seed, (times, velocities)
    """
    length = min(len(v) for _, v in curves)
    times = np.array([np.asarray(t[:length], dtype=np.float64) for t, _ in curves])
    velocities = np.array([np.asarray(v[:length], dtype=np.float64) for _, v in curves])
    point, low, high = seed_interval(velocities)
    return times.mean(axis=0), point, low, high, velocities


def plot_forward_velocity(
    curves: Mapping[str, Mapping[str, SeedCurves]],
    path: pathlib.Path,
    subtitle: str = "",
) -> pathlib.Path:
    """Draw the figure.

    :param curves: env id -> agent label -> its seeds' curves
    :param path: the PNG to write
    :param subtitle: a line under the title (seeds, budget)
    :return: ``path``
    """
    envs = list(curves)
    fig, axes = plt.subplots(1, len(envs), figsize=(max(8.5, 6.5 * len(envs)), 4.6), sharey=True, squeeze=False)
    means: list[float] = [0.0]
    for ax, env_id in zip(axes[0], envs):
        for label, seeds in curves[env_id].items():
            if not seeds or min(len(v) for _, v in seeds) == 0:
                continue
            t, point, low, high, per_seed = seed_band(seeds)
            means += [float(np.nanmin(per_seed)), float(np.nanmax(per_seed))]
            (line,) = ax.plot(t, point, label=f"{label} ({len(seeds)} seeds)", linewidth=1.8)
            if len(seeds) > 1:
                for curve in per_seed:
                    ax.plot(t, curve, color=line.get_color(), linewidth=0.6, alpha=0.45)
                ax.fill_between(t, low, high, color=line.get_color(), alpha=0.12, linewidth=0)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.set_title(f"{env_id} ({PAPER_FIGURE.get(env_id, 'this project')})")
        ax.set_xlabel("simulated time per env (s)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("forward velocity per interval (m/s)")
    # The bootstrap band lies within the seeds' curves: a frame around every seed holds it all.
    finite = [m for m in means if np.isfinite(m)]
    axes[0][0].set_ylim(min(finite) - 0.4, max(finite) + 0.4)
    fig.suptitle(
        "Forward velocity while learning: IQM over seeds (thick), each seed (thin), band: the seeds' range "
        f"(below {MIN_BOOTSTRAP_RUNS} seeds), else the 95% bootstrap interval" + (f"\n{subtitle}" if subtitle else ""),
        fontsize=10,
    )
    # One legend under the panels (every panel has the same agents), so that no curve is hidden.
    handles: dict[str, Any] = {}
    for ax in axes[0]:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    ncol = 4 if len(envs) > 1 else 2  # one panel is too narrow for four labels in a row
    rows = -(-len(handles) // ncol)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=ncol, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0.0, 0.045 + 0.045 * rows, 1.0, 1.0))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_eval_curves(
    curves: Mapping[str, Mapping[str, Sequence[tuple[Sequence[float], Sequence[float], Sequence[float]]]]],
    levels: Mapping[str, Mapping[str, float]],
    path: pathlib.Path,
    subtitle: str = "",
) -> pathlib.Path:
    """The learners' greedy evaluations while they train (``evaluations.csv``), one line per seed, against the
    agents that do not train here (fixed policies, shipped walkers) as dashed levels.

    :param curves: env id -> agent label -> per seed, (training control steps, distance per episode, falls)
    :param levels: env id -> agent label -> its evaluation's distance per episode (IQM over seeds)
    :param path: the PNG to write
    :param subtitle: a line under the title
    :return: ``path``
    """
    envs = list(curves)
    fig, axes = plt.subplots(1, len(envs), figsize=(max(8.5, 6.5 * len(envs)), 4.6), sharey=True, squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, env_id in zip(axes[0], envs):
        k = 0
        for label, seeds in curves[env_id].items():
            color = colors[k % len(colors)]
            k += 1
            for n, (steps, distances, falls) in enumerate(seeds):
                ax.plot(steps, distances, "-", color=color, lw=1.5, label=label if n == 0 else None)
                fell = [i for i, f in enumerate(falls) if f > 0]
                # A hollow marker: that evaluation fell (its distance is not a walk's).
                ax.plot([steps[i] for i in fell], [distances[i] for i in fell], "o", mfc="none", color=color)
                ax.plot([s for i, s in enumerate(steps) if i not in fell],
                        [d for i, d in enumerate(distances) if i not in fell], "o", color=color, ms=4)  # fmt: skip
        for label, level in levels.get(env_id, {}).items():
            color = colors[k % len(colors)]
            k += 1
            ax.axhline(level, ls="--", color=color, lw=1.2, label=f"{label}: {level:.1f} m")
        ax.set_title(env_id)
        ax.set_xlabel("training control steps")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    axes[0][0].set_ylabel("greedy distance per episode (m)")
    title = "Greedy evaluations while training (hollow: the evaluation fell)"
    fig.suptitle(title + (f"\n{subtitle}" if subtitle else ""), fontsize=9)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
