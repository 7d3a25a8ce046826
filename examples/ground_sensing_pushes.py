"""False alarms of BalancedGait's ground-sensing law under the robustness protocol's pushes (issue 19).

Each push episode is run twice on friction 1.0, no aid: BalancedGait with the law (no ``gains``) and told the
defaults (``sensing=False``: the controller as it was before the law). Until the law fires the two are the same
episode bit for bit, so a fire is the only way they can differ. Prints each episode and, per direction and
impulse, the pushes survived by each and how often the law fired::

    python examples/ground_sensing_pushes.py --seeds 1000 1001 1002 1003 1004 --impulses 40 --phases 0 0.5
"""

from __future__ import annotations

import argparse

import gymnasium as gym

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import ground_sensing
from baselines.balanced_gait import BalancedGait
from baselines.gait_state import GAIT_ROWS
from humanoid_walk_cli.robustness.protocol import FULL, push_trials, with_overrides
from humanoid_walk_cli.robustness.runner import run_episode


class _Watch:
    """The controller, noting whether the law fired during the episode."""

    def __init__(self, gait: BalancedGait) -> None:
        self.gait, self.fired = gait, False

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        action, state = self.gait.predict(obs, state, episode_start=episode_start)
        self.fired = self.fired or bool(state[0, GAIT_ROWS + ground_sensing.FIRES] > 0)
        return action, state


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(FULL.seeds))
    parser.add_argument("--impulses", type=float, nargs="+", default=list(FULL.impulses))
    parser.add_argument("--phases", type=float, nargs="+", default=list(FULL.phases))
    args = parser.parse_args()
    protocol = with_overrides(FULL, seeds=args.seeds, impulses=args.impulses, phases=args.phases)
    table: dict[tuple[str, float], list[int]] = {}
    for seed in protocol.seeds:
        env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
        told, sensing = BalancedGait(env, sensing=False), BalancedGait(env)
        *_, strikes = run_episode(told, env, seed, protocol.episode_s)
        for trial in push_trials(protocol, seed, strikes):
            outcome = {}
            for name, gait in (("told", told), ("sensing", sensing)):
                pushed = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs(), **trial.env_kwargs)
                watch = _Watch(gait)
                fell, _, distance, _, _ = run_episode(watch, pushed, seed, trial.seconds)
                pushed.close()
                outcome[name] = (not fell, watch.fired, round(distance, 3))
            row = table.setdefault((trial.direction, trial.impulse), [0, 0, 0, 0])
            row[0] += outcome["told"][0]
            row[1] += outcome["sensing"][0]
            row[2] += outcome["sensing"][1]
            row[3] += 1
            print(seed, trial.direction, trial.impulse, trial.phase, outcome, flush=True)
    print("direction, impulse (N s): survived told / with the law, the law fired, pushes")
    for (direction, impulse), (told_up, sensing_up, fired, n) in sorted(table.items()):
        print(f"{direction} {impulse:g}: {told_up} / {sensing_up}, fired {fired}, of {n}")


if __name__ == "__main__":
    main()
