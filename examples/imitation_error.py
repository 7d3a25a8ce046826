"""The paper's Figure 2: a knee net's error against time while it learns to mimic the hand-coded gait
on the low-friction ground.

Runs NNDelayedQ's phase 1 alone (the gait walks, respawning after falls; every chunk of examples is
scored by the nets before they train on it, so the curve is a held-out error) for each phase encoding
and plots the knee's mean squared error against the simulated time of the gait's rollouts, beside the
error of always predicting the mean step (the "knows nothing" line).

    .venv/bin/python examples/imitation_error.py --steps 12000 --out imitation_error.png
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")  # headless: write the PNG, never open a window
import matplotlib.pyplot as plt
import numpy as np

from tree_agents.nn_delayed_q import NNDelayedQ


def imitation_curve(env_id: str, steps: int, joint: str, phase_encoding: str, seed: int) -> tuple:
    """(seconds, knee MSE, mean-predictor MSE) after every chunk of phase 1."""
    model = NNDelayedQ(
        "NNDelayedQPolicy",
        env_id,
        seed=seed,
        phase_encoding=phase_encoding,
        imitation_threshold=1e-9,  # never "converged": run the whole budget, as the paper's plot does
        walking_metrics=False,
    )
    if joint not in model.joint_names:
        raise ValueError(f"joint must be one of {list(model.joint_names)}, got {joint!r}")
    model.learn(steps, imitation_fraction=1.0)
    dt = float(model.get_env().get_attr("dt")[0])
    index = model.joint_names.index(joint)
    seconds = np.array([t for t, _, _ in model.imitation_history]) * dt
    mse = np.array([m[index] for _, m, _ in model.imitation_history])
    baseline = np.array([m[index] / max(r[index], 1e-12) for _, m, r in model.imitation_history])
    return seconds, mse, baseline


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="HumanoidWalkSlippery-v0", help="the paper's figure: low friction")
    parser.add_argument("--steps", type=int, default=12_000, help="control steps of the gait's rollouts")
    parser.add_argument("--joint", default="right_knee")
    parser.add_argument("--encodings", nargs="+", default=["linear", "sincos"], choices=["linear", "sincos"])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="imitation_error.png")
    args = parser.parse_args()

    fig, ax = plt.subplots(figsize=(7, 4))
    for encoding in args.encodings:
        seconds, mse, baseline = imitation_curve(args.env, args.steps, args.joint, encoding, args.seed)
        label = "phase as t / cycle (paper)" if encoding == "linear" else "phase as (sin, cos)"
        ax.plot(seconds, mse, marker=".", label=f"net, {label}")
        print(
            f"{encoding}: {args.joint} MSE {mse[0]:.2e} -> {mse[-1]:.2e} rad^2 "
            f"(predicting the mean: {baseline[-1]:.2e}) after {seconds[-1]:.0f} s"
        )
    ax.plot(seconds, baseline, color="grey", linestyle="--", label="predicting the mean step")
    ax.set_yscale("log")
    ax.set_xlabel("simulated time of the gait's rollouts (s)")
    ax.set_ylabel(f"{args.joint} step error (rad$^2$, held out)")
    ax.set_title(f"Imitating the hand-coded gait on {args.env}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
