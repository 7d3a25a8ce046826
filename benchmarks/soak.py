"""Soak test: many control steps of random actions, with resets, in one process, on both env ids.

Production check for leaks and rare failures: memory (RSS) at the start and the end, steps/s over
time, and every NaN in an observation or reward, every ``info["physics_error"]`` and every exception.
Each id runs with and without the balance aid (the aided env steps physics one 240 Hz step per call,
the unaided one uses Bullet's sub-steps: two code paths), round-robin one episode at a time, each env
built once and reset at every episode's end, as a training loop does.

    python benchmarks/soak.py --steps 1000000 [--window 50000] [--seed 0] [--json soak.json]

Goal: RSS growth under 30 MiB over 1M control steps, no exception, no NaN out.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import sys
import time
import traceback
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np

import humanoid_walk_env

# The soak runs the frozen v0 ids on purpose: Gymnasium's notice that a v1 exists is not news here.
warnings.filterwarnings("ignore", message=r".*The environment HumanoidWalk\w*-v0 is out of date")

MIB = 1024 * 1024


def rss_bytes() -> int:
    """Resident set size now (Linux /proc); elsewhere the peak RSS, which bounds it from above."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak if sys.platform == "darwin" else peak * 1024


def soak(steps: int, window: int, seed: int, env_ids: tuple[str, ...] = humanoid_walk_env.ENV_IDS) -> dict:
    configs = [(env_id, aided) for env_id in env_ids for aided in (False, True)]
    envs = [gym.make(env_id, balance_assist=aided) for env_id, aided in configs]
    rng = np.random.default_rng(seed)
    for k, env in enumerate(envs):
        env.action_space.seed(seed + k)
        env.reset(seed=seed + k)
    rss_start = rss_bytes()
    windows: list[dict] = []
    problems: list[str] = []
    counts = {"episodes": 0, "nan": 0, "physics_error": 0, "exception": 0}
    done_steps, current, t_window, steps_window = 0, 0, time.perf_counter(), 0
    t_start = t_window
    while done_steps < steps:
        env = envs[current]
        try:
            action = rng.uniform(-1.0, 1.0, size=env.action_space.shape).astype(np.float32)
            obs, reward, terminated, truncated, info = env.step(action)
        except Exception:  # a soak records every failure and goes on
            counts["exception"] += 1
            problems.append(f"step {done_steps} {configs[current]}: {traceback.format_exc(limit=3)}")
            terminated, truncated, obs, reward, info = True, False, None, 0.0, {}
        done_steps += 1
        steps_window += 1
        if obs is not None and not (np.all(np.isfinite(obs)) and math.isfinite(float(reward))):
            counts["nan"] += 1
            problems.append(f"step {done_steps} {configs[current]}: non-finite observation or reward")
        if info.get("physics_error"):
            counts["physics_error"] += 1
            problems.append(f"step {done_steps} {configs[current]}: physics_error {info['physics_error']!r}")
        if terminated or truncated:
            counts["episodes"] += 1
            env.reset(seed=int(rng.integers(2**31)))
            current = (current + 1) % len(envs)
        if steps_window == window or done_steps == steps:
            now = time.perf_counter()
            windows.append(
                {
                    "steps": done_steps,
                    "steps_per_s": round(steps_window / (now - t_window), 1),
                    "rss_mib": round(rss_bytes() / MIB, 1),
                }
            )
            print(f"{done_steps:>9} steps  {windows[-1]['steps_per_s']:7.1f} steps/s  "
                  f"RSS {windows[-1]['rss_mib']:7.1f} MiB  {counts}", flush=True)
            t_window, steps_window = now, 0
    wall = time.perf_counter() - t_start
    rss_end = rss_bytes()  # before close: the envs' memory is what a long run holds
    for env in envs:
        env.close()
    rss_closed = rss_bytes()
    return {
        "steps": steps,
        "configs": [f"{env_id} balance_assist={aided}" for env_id, aided in configs],
        "seed": seed,
        "wall_s": round(wall, 1),
        "steps_per_s": round(steps / wall, 1),
        "rss_start_mib": round(rss_start / MIB, 1),
        "rss_end_mib": round(rss_end / MIB, 1),
        "rss_growth_mib": round((rss_end - rss_start) / MIB, 1),
        "rss_after_close_mib": round(rss_closed / MIB, 1),
        **counts,
        "problems": problems[:50],
        "windows": windows,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=1_000_000, help="control steps in all (default 1M)")
    parser.add_argument("--window", type=int, default=50_000, help="control steps per progress line")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, default=None, help="write the result as JSON here")
    args = parser.parse_args(argv)
    if args.steps < 1:
        parser.error(f"--steps must be >= 1, got {args.steps}")
    if args.window < 1:
        parser.error(f"--window must be >= 1, got {args.window}")
    result = soak(args.steps, args.window, args.seed)
    summary = {k: v for k, v in result.items() if k not in ("windows", "problems")}
    print(json.dumps(summary, indent=1))
    for problem in result["problems"]:
        print(problem)
    if args.json is not None:
        args.json.write_text(json.dumps(result, indent=1))
    return 0 if result["exception"] == 0 and result["nan"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
