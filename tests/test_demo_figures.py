"""The demo's own figures agree with each other: the two velocities say what they measure, a shipped walker's
console line prints no NaN, and the progress bar ends at its total."""

from __future__ import annotations

import os
import pathlib
import re
import subprocess
import sys

import numpy as np

from humanoid_walk_env.metrics.walking_metrics import WalkingMetrics

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_a_fall_near_the_end_lowers_the_velocity_not_the_walking_speed() -> None:
    # One env at 60 Hz: 900 steps at 1.2 m/s, a fall (18 m walked), 100 more steps of a new episode at 1.2 m/s.
    dt = 1.0 / 60.0
    metrics = WalkingMetrics(dt=dt, total_mass=40.0, n_envs=1, interval_seconds=100.0)
    metrics.start([{"x_position": 0.0}])
    x = 0.0
    for step in range(1000):
        x += 1.2 * dt
        fell = step == 899
        metrics.update([{"x_position": x}], np.array([fell]), [{"x_position": 0.0}] if fell else None)
        if fell:
            x = 0.0
    summary = metrics.summary()
    seconds = 1000 * dt
    assert abs(summary.walking_velocity - 1.2) < 1e-9  # 20 m walked in 16.7 s
    assert abs(summary.forward_velocity - (20.0 - 18.0) / seconds) < 1e-9  # the fall's jump back of 18 m counted
    assert abs(summary.mean_distance - 18.0) < 1e-9 and summary.mean_episode_length == 900


def test_the_console_line_of_a_shipped_walker_prints_what_it_measured_and_no_nan() -> None:
    from humanoid_walk_cli.compare.run import run_line
    from humanoid_walk_cli.records import RunSummary

    evaluation = {"forward_velocity": 0.54, "walking_velocity": 1.08, "falls": 1.0, "mean_distance": 18.0,
                  "assist_kp": 0.0}  # fmt: skip
    shipped = RunSummary(
        algo="ppo-shipped", env_id="HumanoidWalk-v1", seed=0, control_steps=0, agent_steps=0, wall_time=float("nan"),
        interrupted=False, final_velocity=float("nan"), train={}, evaluation=evaluation, model_path=None,
    )  # fmt: skip
    line = run_line(shipped, "shipped ppo on HumanoidWalk-v1, seed 0")
    assert "nan" not in line
    assert line == (
        "  done: shipped ppo on HumanoidWalk-v1, seed 0 (no aid): played, not trained, eval 0.54 m/s falls counted "
        "(1.08 m/s walking, 1 fell), 18.0 m / episode"
    )


def test_compare_progress_ends_at_its_total_and_the_table_says_what_each_velocity_measures(tmp_path) -> None:
    # PPO learns in whole rollouts (1024 steps x 2 envs here): a 300-step budget runs 2048 steps.
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": f"{ROOT}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    command = [
        sys.executable, "-m", "humanoid_walk_cli", "compare", "--envs", "HumanoidWalk-v1", "--algos", "ppo",
        "--yaml-entry", "ppo:{env}-residual", "--seeds", "1", "-n", "300", "--eval-steps", "30",
        "--ladder-levels", "0", "-j", "1", "-o", str(tmp_path / "out"),
    ]  # fmt: skip
    done = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    states = re.split(r"[\r\n]", done.stderr)
    found = [re.search(r"(\d+)/(\d+) \[", s) for s in states]
    counts = [(int(m.group(1)), int(m.group(2))) for m in found if m]
    assert counts and counts[-1][0] == counts[-1][1] == 2048 + 2 * 30 + 2 * 1000, counts[-3:]
    assert not [s for s in states if re.search(r"compare: \d+step \[", s)]  # never past its total
    markdown = (tmp_path / "out" / "results.md").read_text()
    assert "eval velocity, falls counted (m/s)" in markdown and "eval walking speed (m/s)" in markdown
    assert "a fall's jump back to the start counted as negative progress" in markdown
