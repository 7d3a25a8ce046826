"""Plot the humanoid learning curves written by ``tree_q_humanoid.py --out runs.jsonl``.

One panel per ground (balance aid on): the forward velocity of each 2,000-control-step window of
training, one line per run, coloured by setting, with the random actor's greedy-run velocity and
the paper's plateau for reference (the paper's Figures 3 and 4).

    python examples/plot_tree_q_humanoid.py runs.jsonl --out docs/tree_q_humanoid.png
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
from typing import Any

import matplotlib

matplotlib.use("Agg")  # a file, never a window
import matplotlib.pyplot as plt

PAPER_PLATEAU = {"HumanoidWalk-v0": 1.26, "HumanoidWalkSlippery-v0": 1.24}
WINDOW = 2000  # control steps per point (tree_q_humanoid.py's window)


def setting(run: dict[str, Any]) -> str:
    """A short label of a run's agent settings."""
    if run["agent"] == "random":
        return "random"
    hp = run["hyperparams"]
    if not hp["inherit_q"] and hp["n_step"] == 1:
        return "paper: inherit_q=False, n_step=1"
    if hp["inherit_q"] and hp["n_step"] > 1 and hp.get("criterion", "std") == "std":
        return f"fixed: inherit_q=True, n_step={hp['n_step']}"
    return f"inherit_q={hp['inherit_q']}, n_step={hp['n_step']}, {hp.get('criterion', 'std')}"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", help="the JSON lines of tree_q_humanoid.py --out")
    parser.add_argument("--out", default="results/tree_q_humanoid.png")
    args = parser.parse_args(argv)
    runs = [json.loads(line) for line in pathlib.Path(args.runs).read_text().splitlines() if line.strip()]
    envs = list(PAPER_PLATEAU)
    fig, axes = plt.subplots(1, len(envs), figsize=(12, 4.2), sharey=True)
    colors: dict[str, str] = {}
    handles: dict[str, Any] = {}
    for ax, env_id in zip(axes, envs):
        for run in runs:
            if run["env"] != env_id or not run["balance_assist"]:
                continue
            label = setting(run)
            color = colors.setdefault(label, f"C{len(colors)}")
            if run["agent"] == "random":
                line = ax.axhline(run["eval_forward_velocity"], color=color, linestyle="--", linewidth=1)
            else:
                curve = run["train_curve"]
                xs = [WINDOW * (i + 1) for i in range(len(curve))]
                (line,) = ax.plot(xs, curve, color=color, linewidth=1.1)
            handles.setdefault(label, line)
        seeds = sorted({r["seed"] for r in runs if r["env"] == env_id and r["agent"] != "random"})
        handles.setdefault("paper's plateau", ax.axhline(PAPER_PLATEAU[env_id], color="black", linestyle=":"))
        ax.axhline(PAPER_PLATEAU[env_id], color="black", linestyle=":", linewidth=1)
        ax.set_title(f"{env_id}, balance aid on (one line per run, seeds {seeds})", fontsize=10)
        ax.set_xlabel("control steps of training")
    axes[0].set_ylabel("forward velocity per 2,000-step window (m/s)")
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=3, fontsize=8)
    fig.tight_layout(rect=(0, 0.12, 1, 1))
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"saved {out}")


if __name__ == "__main__":
    main(sys.argv[1:])
