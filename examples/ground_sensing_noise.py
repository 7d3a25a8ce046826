"""How BalancedGait's ground-sensing law does when its observation comes from imperfect sensors.

The law reads the stance foot's velocity over the ground from the torso's velocity, its rates and the leg's joint
velocities (``baselines/ground_sensing.py``). The env's ``sensor_noise`` and ``sensor_bias`` options
(``humanoid_walk_env/sensors/``) put a robot's errors on those readings. Per condition this runs BalancedGait with
the law (no ``gains``), no aid, ``HumanoidWalk-v1`` for one episode (1000 control steps, 16.7 s) per reset seed
on friction 1.0, where any fire of the law is a false slip, and on friction 0.1, where a fire is a detection.
Prints one JSON line per episode and a table per condition::

    python examples/ground_sensing_noise.py --seeds 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19
    python examples/ground_sensing_noise.py --held-out 20 --conditions clean imu

Searches and tuning use ordinary seeds; ``--held-out N`` takes the first N held-out seeds
(``humanoid_walk_env.seeds``) for the headline figures and tunes nothing.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import ground_sensing
from baselines.balanced_gait import BalancedGait
from baselines.gait_state import GAIT_ROWS
from humanoid_walk_env.seeds import held_out_seeds

#: Conditions by name: the env's sensor options (physical units: m/s, rad/s, rad).
CONDITIONS: dict[str, dict] = {
    "clean": {},
    "bias_vy_0.01": {"sensor_bias": {"torso_vy": 0.01}},
    "bias_vy_0.02": {"sensor_bias": {"torso_vy": 0.02}},
    "bias_vy_0.05": {"sensor_bias": {"torso_vy": 0.05}},
    "bias_vy_0.1": {"sensor_bias": {"torso_vy": 0.1}},
    "bias_vx_0.05": {"sensor_bias": {"torso_vx": 0.05}},
    "bias_vx_0.1": {"sensor_bias": {"torso_vx": 0.1}},
    "bias_vx_0.2": {"sensor_bias": {"torso_vx": 0.2}},
    "noise_v_0.01": {"sensor_noise": {"torso_velocity": 0.01}},
    "noise_v_0.02": {"sensor_noise": {"torso_velocity": 0.02}},
    "noise_v_0.05": {"sensor_noise": {"torso_velocity": 0.05}},
    "noise_v_0.1": {"sensor_noise": {"torso_velocity": 0.1}},
    "imu": {"sensor_noise": "imu"},
    "imu_delay1": {"sensor_noise": "imu", "control_delay": 1},
    "delay1": {"control_delay": 1},
    "delay2": {"control_delay": 2},
}


def episode(sensors: dict, friction: float, seed: int) -> dict:
    """One episode of BalancedGait with the law; what the law did and how far the body walked."""
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs(), ground_friction=friction, **sensors)
    gait = BalancedGait(env)
    obs, info = env.reset(seed=seed)
    x0, state, start = info["x_position"], None, True
    first_fire, fire_mode, steps, fell = None, None, 0, False
    while True:
        action, state = gait.predict(obs, state=state, episode_start=np.array([start]))
        start = False
        obs, _, terminated, truncated, info = env.step(action)
        steps += 1
        rows = state[0, GAIT_ROWS:]
        if first_fire is None and rows[ground_sensing.FIRES] > 0:
            first_fire, fire_mode = steps * gait.dt, int(rows[ground_sensing.MODE])
        if terminated or truncated:
            fell = bool(terminated)
            break
    env.close()
    return {
        "friction": friction, "seed": seed, "fires": int(state[0, GAIT_ROWS + ground_sensing.FIRES]),
        "first_fire_s": first_fire, "fire_mode": fire_mode, "fell": fell, "steps": steps,
        "distance_m": round(info["x_position"] - x0, 3),
    }  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(20)))
    parser.add_argument("--held-out", type=int, default=0, help="use the first N held-out seeds instead")
    parser.add_argument("--conditions", nargs="+", default=list(CONDITIONS), choices=list(CONDITIONS))
    parser.add_argument("--frictions", type=float, nargs="+", default=[1.0, 0.1])
    args = parser.parse_args()
    seeds = held_out_seeds(args.held_out) if args.held_out else args.seeds
    table = []
    for name in args.conditions:
        for friction in args.frictions:
            runs = []
            for seed in seeds:
                run = {"condition": name, **episode(CONDITIONS[name], friction, seed)}
                print(json.dumps(run), flush=True)
                runs.append(run)
            fired = sum(r["fires"] > 0 for r in runs)
            fell = sum(r["fell"] for r in runs)
            dist = np.median([r["distance_m"] for r in runs])
            table.append(f"{name:14s} friction {friction:g}: law fired {fired}/{len(runs)}, fell {fell}/{len(runs)}, "
                         f"median distance {dist:.1f} m")  # fmt: skip
    print("\n".join(table))


if __name__ == "__main__":
    main()
