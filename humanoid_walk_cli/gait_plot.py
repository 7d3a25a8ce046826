"""``gait_cycle.png``: hip, knee and ankle angle of each leg over one normalised stride (0-100% from heel
strike), mean and one standard deviation over strides, toe-off marked: the figure of a gait paper."""

from __future__ import annotations

import pathlib
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt
import numpy as np

if TYPE_CHECKING:
    from humanoid_walk_env.metrics.gait_cycle import LegCycles

_COLOURS = {"left": "tab:blue", "right": "tab:red"}


def plot_gait_cycle(
    legs: tuple[LegCycles, LegCycles], path: pathlib.Path, title: str, reference: bool = True
) -> pathlib.Path:
    """Draw the figure; a leg with no complete stride is said so on the panel instead of drawn.

    :param legs: the (left, right) strides (``GaitCycleRecorder.cycles()``)
    :param path: the PNG to write
    :param title: the figure's title (agent, env, aid level, episodes)
    :param reference: draw the adult reference outline beside the curves (grey, dashed:
        ``humanoid_walk_env.metrics.joint_ranges.REFERENCE_CURVES``)
    """
    from humanoid_walk_env.metrics.gait_cycle import CYCLE_POINTS, JOINTS
    from humanoid_walk_env.metrics.joint_ranges import reference_curve

    x = np.linspace(0.0, 100.0, CYCLE_POINTS)
    fig, axes = plt.subplots(len(JOINTS), 1, figsize=(6.0, 7.5), sharex=True)
    for ax, (panel, _, _) in zip(axes, JOINTS):
        notes = []
        for side, leg in zip(("left", "right"), legs):
            angles = leg.angles.get(panel)
            if angles is None:
                notes.append(f"{side}: no {panel.split()[0]} joint")
                continue
            if len(angles) == 0:
                notes.append(f"{side}: no complete stride")
                continue
            mean, sd = angles.mean(axis=0), angles.std(axis=0)
            colour = _COLOURS[side]
            ax.plot(x, mean, color=colour, label=f"{side} (n = {len(angles)} strides)")
            ax.fill_between(x, mean - sd, mean + sd, color=colour, alpha=0.2, linewidth=0)
            if leg.toe_off:
                ax.axvline(float(np.mean(leg.toe_off)), color=colour, linestyle="--", linewidth=0.8)
        if reference:
            ax.plot(x, reference_curve(panel), color="0.45", linestyle=":", linewidth=1.5, label="adult (outline)")
        if notes:
            ax.text(0.02, 0.9, "; ".join(notes), transform=ax.transAxes, fontsize=8, va="top")
        ax.set_ylabel(f"{panel} (deg)")
        ax.axhline(0.0, color="0.7", linewidth=0.5)
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("% of stride from heel strike (dashed: mean toe-off)")
    axes[-1].set_xlim(0.0, 100.0)
    fig.suptitle(title, fontsize=10)
    note = "mean ± 1 SD over strides"
    if reference:
        note += "; dotted: adult reference outline (Winter 2009, Perry and Burnfield 2010)"
    fig.text(0.5, 0.005, note, ha="center", fontsize=8)
    fig.tight_layout(rect=(0, 0.02, 1, 0.97))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
