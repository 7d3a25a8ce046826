"""BalancedGait under one command held for whole episodes, or a command set switched at random every decision
(docs/learners_unaided.md, "The floor"): distance, control steps and fall per reset, no aid.

    python examples/command_range.py --command target_speed=1.2 step_offset=-0.03 --seeds 0 1 2
    python examples/command_range.py --env HumanoidWalkSlippery-v1 --switch sustainable --seeds 0 1 2
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from baselines.gait_commands import balanced_commands


def episode(env_id: str, seed: int, command: dict[str, float], switch: str | None, interval: int) -> str:
    """One episode of BalancedGait (its gains for the ground), commanded from the first step.

    :param env_id: a v1 id
    :param seed: the reset seed (also the seed of the random switching)
    :param command: held all episode (ignored with ``switch``)
    :param switch: a named command set to switch among at random every ``interval`` control steps, or None
    :param interval: control steps per decision
    """
    env = gym.make(env_id, **BalancedGait.env_kwargs())
    gait = BalancedGait(env)
    commands = balanced_commands(gait, switch) if switch else None
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    gait.set_command(command)
    state, start, n = None, np.ones(1, dtype=bool), 0
    while True:
        if commands is not None and n % interval == 0:
            gait.set_command(commands[rng.integers(len(commands))])
        action, state = gait.predict(obs[None], state, start)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, info = env.step(action[0])
        n += 1
        if terminated or truncated:
            break
    env.close()
    return f"{info['x_position']:.2f} m, {n} steps" + (", fell" if terminated else "")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="HumanoidWalk-v1")
    parser.add_argument("--command", nargs="*", default=[], help="name=value pairs of BalancedGait.set_command")
    parser.add_argument("--switch", default=None, help="a named command set (baselines.gait_commands)")
    parser.add_argument("--interval", type=int, default=10, help="control steps per decision when switching")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    args = parser.parse_args()
    command = {}
    for pair in args.command:
        name, _, value = pair.partition("=")
        command[name] = float(value)
    for seed in args.seeds:
        print(f"{args.env} {command or args.switch or 'default'} reset {seed}: "
              f"{episode(args.env, seed, command, args.switch, args.interval)}", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
