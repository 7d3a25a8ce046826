"""Rollouts of the frozen ids (v0, v1, v2) whose every number must stay bit for bit: the recorder and its cases.

Each case makes an id with some arguments, steps it with seeded actions for ``STEPS`` control steps (resetting
with the next seed when an episode ends) and keeps, per step, the observation, the reward, ``terminated`` and
every number in ``info`` (``foot_contacts`` too). A case's record is reduced to a SHA-256 per stream plus a few
plain sums (to see *what* moved when a hash does), and stored in ``tests/data/frozen_rollouts.json``.

Regenerate only when a change is *meant* to move a frozen id (then it needs a new version id instead):

    PYTHONPATH=. python tests/frozen_rollouts.py --write
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from typing import Any

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)

DATA = os.path.join(os.path.dirname(__file__), "data", "frozen_rollouts.json")
STEPS = 400

#: name -> (env id, make kwargs, seed, action kind). Action kinds: "random" (uniform in [-1, 1]), "smooth"
#: (a slow random walk around 0, so aided bodies stand and walk a little instead of falling at once).
CASES: dict[str, tuple[str, dict[str, Any], int, str]] = {
    "v0_position": ("HumanoidWalk-v0", {}, 0, "random"),
    "v0_position_aid": ("HumanoidWalk-v0", {"balance_assist": True}, 1, "smooth"),
    "v0_torque_aid": ("HumanoidWalk-v0", {"control": "torque", "balance_assist": True}, 2, "smooth"),
    "v0_one_call": ("HumanoidWalk-v0", {"physics_rate_contacts": False}, 3, "smooth"),
    "v0_slippery_pd_rewards": (
        "HumanoidWalkSlippery-v0",
        {"control": "pd", "healthy_reward": 1.0, "fall_penalty": 60.0, "ctrl_cost_weight": 0.01,
         "forward_reward_weight": 1.25, "physics_rate_power": True},
        4, "smooth",
    ),
    "v1_position": ("HumanoidWalk-v1", {}, 0, "smooth"),
    "v1_torque": ("HumanoidWalk-v1", {"control": "torque"}, 5, "random"),
    "v1_pd_pushes_ice": (
        "HumanoidWalk-v1",
        {"control": "pd", "pushes": [[0.1, 0.0, 150.0, 0.0, 0.2], [0.4, 200.0, 0.0, 0.0, 0.1]],
         "friction_schedule": [[0.2, 0.1], [0.45, 1.0]]},
        6, "smooth",
    ),
    "v1_pd_slope_aid": (
        "HumanoidWalk-v1",
        {"control": "pd", "ground_slope": 4.0, "balance_assist": True, "assist_kp": 600.0, "assist_kd": 60.0,
         "pd_kp": {"hip": 700.0, "knee": 800.0, "ankle": 200.0, "abdomen": 500.0, "shoulder": 100.0,
                   "elbow": 50.0}},
        7, "smooth",
    ),
    "v1_slippery_pd_power": (
        "HumanoidWalkSlippery-v1",
        {"control": "pd", "physics_rate_power": True, "healthy_reward": 2.0, "terminate_when_unhealthy": False,
         "fall_penalty": 10.0},
        8, "smooth",
    ),
    "v1_position_downhill_one_call": (
        "HumanoidWalk-v1", {"ground_slope": -3.0, "physics_rate_contacts": False, "frame_skip": 3}, 9, "random",
    ),
    # v2 is frozen too from its release on (its defaults: pd, the walking task, physics-rate power).
    "v2": ("HumanoidWalk-v2", {}, 10, "smooth"),
    "v2_slippery_random": ("HumanoidWalkSlippery-v2", {}, 11, "random"),
    "v2_perturbed": ("HumanoidWalkPerturbed-v2", {"arena": {"kind": "random", "push_times_s": (0.1, 1.0)}}, 12,
                     "smooth"),
}
#: Cases stepped through ``WalkingReward`` (name -> its keyword arguments), the reward a residual learner uses.
WALKING_REWARD: dict[str, dict[str, Any]] = {
    "v1_slippery_pd_power": {"target_speed": 0.8, "alive_bonus": 1.0, "fall_penalty": 5.0, "energy_weight": 0.5},
    "v1_pd_pushes_ice": {},
}


def _actions(kind: str, rng: np.random.Generator, shape: tuple[int, ...], steps: int) -> np.ndarray:
    if kind == "random":
        return rng.uniform(-1.0, 1.0, (steps, *shape))
    walk = np.cumsum(rng.normal(0.0, 0.02, (steps, *shape)), axis=0)
    return np.clip(walk, -1.0, 1.0)


def _info_numbers(info: dict[str, Any]) -> list[float]:
    """Every number in ``info``, in key order (``foot_contacts`` flattened)."""
    out: list[float] = []
    for key in sorted(info):
        value = info[key]
        if key == "foot_contacts":
            c = value
            out += [c.physics_steps, *c.contact_steps, c.double_steps, c.flight_steps, *c.stance]
            for e in c.events:
                out += [e.index, e.step, e.foot, 1.0 if e.kind == "heel_strike" else 0.0, e.x, e.y]
        elif isinstance(value, (tuple, list)):
            out += [float(v) for v in value]
        else:
            out.append(float(value))
    return out


def record(name: str) -> dict[str, Any]:
    """One case's hashes and sums."""
    env_id, kwargs, seed, kind = CASES[name]
    env = gym.make(env_id, **kwargs)
    if name in WALKING_REWARD:
        from humanoid_walk_env.wrappers import WalkingReward

        env = WalkingReward(env, **WALKING_REWARD[name])
    actions = _actions(kind, np.random.default_rng(seed), env.action_space.shape, STEPS)
    obs_rows, rewards, terms, info_rows, info_keys = [], [], [], [], set()
    obs, info = env.reset(seed=seed)
    obs_rows.append(obs)
    info_rows.append(_info_numbers(info))
    info_keys |= set(info)
    episodes, next_seed = 1, seed + 100
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        obs_rows.append(obs)
        rewards.append(reward)
        terms.append((terminated, truncated))
        info_rows.append(_info_numbers(info))
        info_keys |= set(info)
        if terminated or truncated:
            obs, info = env.reset(seed=next_seed)
            next_seed += 1
            episodes += 1
            obs_rows.append(obs)
            info_rows.append(_info_numbers(info))
    env.close()
    obs_a = np.asarray(obs_rows, dtype=np.float32)
    rew_a = np.asarray(rewards, dtype=np.float64)
    info_a = np.concatenate([np.asarray(r, dtype=np.float64) for r in info_rows])
    term_a = np.asarray(terms, dtype=np.bool_)

    def sha(a: np.ndarray) -> str:
        return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()

    return {
        "episodes": episodes,
        "info_keys": sorted(info_keys),
        "obs_sha256": sha(obs_a),
        "reward_sha256": sha(rew_a),
        "terminated_sha256": sha(term_a),
        "info_sha256": sha(info_a),
        "obs_sum": float(obs_a.astype(np.float64).sum()),
        "reward_sum": float(rew_a.sum()),
        "info_sum": float(info_a.sum()),
    }


def main(argv: list[str]) -> None:
    if argv != ["--write"]:
        raise SystemExit(__doc__)
    out = {name: record(name) for name in CASES}
    os.makedirs(os.path.dirname(DATA), exist_ok=True)
    with open(DATA, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True)
        f.write("\n")
    print(f"wrote {len(out)} cases to {DATA}")


if __name__ == "__main__":
    main(sys.argv[1:])
