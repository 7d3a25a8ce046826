"""The env's own cost per control step, the physics step itself left out: a figure a shared machine barely moves.

``env_speed.py``'s ratios are the honest end figure, but on a machine whose cores other jobs share they move
by 0.05-0.1 from run to run, more than one change to the env's Python buys. Here ``stepSimulation`` is
replaced by a no-op after a few real steps (the body stays in a pose with its feet on the ground), and
``env.step`` is timed over many short runs of ``--steps`` control steps, the fastest kept: what is left is
every Python line of the step and every other pybullet call it makes (the joint, contact and base reads, the
motor commands), which the bare loop of the same work also makes. Compare two versions of the env by running
this under each, one after the other.

    python benchmarks/env_overhead.py [--rows v2 pd torque position] [--runs 40] [--steps 100]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the env ids)

#: Row name -> (env id, make keyword arguments).
ROWS: dict[str, tuple[str, dict]] = {
    "position": ("HumanoidWalk-v1", {"control": "position"}),
    "torque": ("HumanoidWalk-v1", {"control": "torque"}),
    "pd": ("HumanoidWalk-v1", {"control": "pd"}),
    "v2": ("HumanoidWalk-v2", {}),
}


def step_overhead_us(env_id: str, kwargs: dict, runs: int = 40, steps: int = 100, warmup: int = 20) -> float:
    """Microseconds per ``env.step`` (zero action) with ``stepSimulation`` a no-op, fastest of ``runs``.

    :param env_id: a registered id
    :param kwargs: its make arguments
    :param runs: timed runs, >= 1
    :param steps: control steps per run, >= 1
    :param warmup: real control steps first, so the feet touch the ground (the contact reads have points)
    :raises ValueError: ``runs`` or ``steps`` < 1
    """
    if runs < 1 or steps < 1:
        raise ValueError(f"runs and steps must be >= 1, got {runs!r}, {steps!r}")
    env = gym.make(env_id, **kwargs).unwrapped
    try:
        env.reset(seed=0)
        action = np.zeros(env.action_space.shape, dtype=np.float32)
        for _ in range(warmup):
            env.step(action)
        env._substeps._call = lambda: None  # the physics step left out: the state stays where it is
        best = float("inf")
        for _ in range(runs):
            t0 = time.perf_counter()
            for _ in range(steps):
                env.step(action)
            best = min(best, (time.perf_counter() - t0) / steps)
        return best * 1e6
    finally:
        env.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rows", nargs="+", choices=list(ROWS), default=list(ROWS))
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--steps", type=int, default=100)
    args = parser.parse_args()
    for row in args.rows:
        env_id, kwargs = ROWS[row]
        us = step_overhead_us(env_id, kwargs, args.runs, args.steps)
        print(f"{row:9s} {env_id} {kwargs}: {us:6.1f} us per control step without the physics step")


if __name__ == "__main__":
    main()
