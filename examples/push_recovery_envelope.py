"""Does BalancedGait's push recovery stay out of the unperturbed walk? Runs whole unperturbed episodes (16.7 s, no
aid) with ``recovery`` on, counts the control steps at which it acts, and checks the actions against the plain
controller's, bit for bit.

    python examples/push_recovery_envelope.py [--seeds 0-29 1000-1004 2001-2005] [--slippery-seeds 0-4]

Also prints each episode's extremes of the quantities the recovery watches (forward speed minus the target,
the lateral speed, from 0.5 s on, when the walk begins), so the margins to its thresholds are visible.
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from baselines.push_recovery import PushRecovery


class _Counting:
    """A PushRecovery that counts the control steps at which it acts (everything else passes through)."""

    def __init__(self, recovery: PushRecovery) -> None:
        self.inner = recovery
        self.acted = 0
        self.worst_forward = -np.inf
        self.worst_lateral = 0.0

    def __getattr__(self, name: str):
        return getattr(self.inner, name)

    def assess(self, speed_error: float, v_lat: float, d_lat: float, stance_left: bool):
        out = self.inner.assess(speed_error, v_lat, d_lat, stance_left)
        self.acted += out is not None
        return out


def episode(env_id: str, seed: int, recovery: PushRecovery) -> tuple[int, bool, bool, float, float]:
    """:return: control steps it acted at, actions equal bit for bit, fell, max forward error, max abs lateral speed"""
    runs = []
    for on in (False, True):
        env = gym.make(env_id, **BalancedGait.env_kwargs())
        gait = BalancedGait(env)
        counter = _Counting(recovery)
        if on:
            gait.recovery = counter
        ix = {n: i for i, n in enumerate(env.unwrapped.observation_names)}
        obs, _ = env.reset(seed=seed)
        state, start, actions, fell, t = None, np.array([True]), [], False, 0.0
        fwd, lat = -np.inf, 0.0
        while True:
            action, state = gait.predict(obs, state, episode_start=start)
            start = np.array([False])
            actions.append(action)
            t += gait.dt
            if t >= 0.5:
                fwd = max(fwd, float(obs[ix["torso_vx"]]) - gait.target_speed)
                lat = max(lat, abs(float(obs[ix["torso_vy"]])))
            obs, _, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                fell = bool(terminated)
                break
        env.close()
        runs.append((np.array(actions), counter.acted, fell, fwd, lat))
    (a0, _, fell, fwd, lat), (a1, acted, _, _, _) = runs
    return acted, a0.shape == a1.shape and a0.tobytes() == a1.tobytes(), fell, fwd, lat


def _seeds(text: list[str]) -> list[int]:
    out: list[int] = []
    for part in text:
        lo, _, hi = part.partition("-")
        out += list(range(int(lo), int(hi or lo) + 1))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", nargs="+", default=["0-29", "1000-1004", "2001-2005"])
    parser.add_argument("--slippery-seeds", nargs="+", default=["0-4"])
    args = parser.parse_args()
    recovery = PushRecovery()
    print("| env | seed | acted (control steps) | actions bit for bit | fell | max v - target | max abs v_lat |")
    print("|---|---|---|---|---|---|---|")
    total = 0
    for env_id, seeds in (("HumanoidWalk-v1", args.seeds), ("HumanoidWalkSlippery-v1", args.slippery_seeds)):
        for seed in _seeds(seeds):
            acted, same, fell, fwd, lat = episode(env_id, seed, recovery)
            total += acted
            print(f"| {env_id} | {seed} | {acted} | {same} | {fell} | {fwd:.3f} | {lat:.3f} |", flush=True)
    print(f"\nacted at {total} control steps in all (thresholds: forward {recovery.forward_above} m/s, "
          f"lateral {recovery.lateral_above} m/s)")  # fmt: skip


if __name__ == "__main__":
    main()
