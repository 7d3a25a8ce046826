"""The aid ladder on real PyBullet: the lowest walking level of scripted policies with a known answer,
the command's outputs, and its one-line errors for bad levels."""

from __future__ import annotations

import json
import math
import os
import pathlib
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv

import humanoid_walk_env  # noqa: F401
from baselines import HandCodedGait
from humanoid_walk_cli.ladder import Ladder, Rung, check_levels, run_ladder
from humanoid_walk_cli.parsing import UsageError

CLI = str(pathlib.Path(sys.executable).parent / "humanoid-walk")


class _HoldStartPose:
    """Stands: every joint's target at 0 rad (clipped into range). With a strong aid it never falls,
    but it never walks either."""

    def __init__(self, env) -> None:
        base = env.unwrapped
        self.action = base.target_to_action(np.clip(np.zeros(17), base.joint_lower, base.joint_upper))

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return np.tile(self.action, (len(observation), 1)).astype(np.float32), None


def _aided_venv() -> DummyVecEnv:
    return DummyVecEnv([lambda: gym.make("HumanoidWalk-v0", balance_assist=True)])


def test_the_gait_walks_with_a_strong_aid_and_falls_without_one():
    # Known answer (findings.md): the gait walks ~22 m at kp 1500 and falls within ~1 s with no aid.
    venv = _aided_venv()
    ladder = run_ladder(HandCodedGait(venv), venv, [0, 1500], episodes=1, algo="hand-coded")
    venv.close()
    top, bottom = ladder.rungs
    assert [top.level, bottom.level] == [1500.0, 0.0]  # highest first
    assert top.walks and top.lengths == [1000] and top.distances[0] > 15.0
    assert not bottom.walks and bottom.falls == [True] and bottom.lengths[0] < 200
    assert ladder.lowest_walking_level == 1500.0
    assert top.reliance[0] > 0.0 and bottom.reliance[0] == 0.0
    assert ladder.toppling_stiffness == pytest.approx(357.7, abs=1.0)


def test_standing_still_never_walks():
    venv = _aided_venv()
    env = gym.make("HumanoidWalk-v0")
    ladder = run_ladder(_HoldStartPose(env), venv, [1500], episodes=1)
    venv.close()
    (rung,) = ladder.rungs
    assert rung.lengths == [1000] and rung.falls == [False]  # it stood the whole episode ...
    assert not rung.walks and ladder.lowest_walking_level is None  # ... without walking


def test_the_lowest_walking_level_is_the_bottom_of_the_unbroken_run_from_the_top():
    def rung(level, walks):
        length, speed = (1000, 1.2) if walks else (80, 0.7)
        return Rung(level, [speed * length / 60], [length], [not walks], [speed], [0.1])

    ladder = Ladder("x", "HumanoidWalk-v0", 1 / 60, 358.0, [rung(1500, True), rung(600, True), rung(400, False),
                                                           rung(200, True), rung(0, False)])  # fmt: skip
    assert ladder.lowest_walking_level == 600.0  # the walk at 200 after a fall at 400 is luck, not a level
    fast_but_falls = Rung(1500, [30.0], [900], [True], [2.0], [0.1])
    slow_and_standing = Rung(1500, [3.0], [1000], [False], [0.18], [0.1])
    assert not fast_but_falls.walks and not slow_and_standing.walks


@pytest.mark.parametrize("levels", [[-1], [math.nan], [100, "x"], [math.inf], []])
def test_bad_levels_are_refused(levels):
    with pytest.raises(UsageError, match="--levels"):
        check_levels(levels)


def test_levels_are_sorted_highest_first_once_each():
    assert check_levels([0, 400, 1500, 400]) == [1500.0, 400.0, 0.0]


@pytest.mark.parametrize("level", ["-5", "nan"])
def test_the_command_gives_a_one_line_error_for_a_bad_level(tmp_path, level):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run([CLI, "ladder", "--algo", "hand-coded", "--levels", "1500", level], cwd=tmp_path,
                            env=env, capture_output=True, text=True, timeout=120)  # fmt: skip
    assert result.returncode == 2
    errors = [line for line in result.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and "--levels" in errors[0] and "Traceback" not in result.stderr


def test_the_command_writes_its_table_figure_and_data(tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [CLI, "ladder", "--algo", "hand-coded", "--levels", "1500", "0", "--episodes", "1", "-o", "out"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "lowest walking aid 1500 N m (4.19 m g h)" in result.stdout
    data = json.loads((tmp_path / "out" / "ladder.json").read_text())
    assert data[0]["lowest_walking_level"] == 1500.0 and len(data[0]["rungs"]) == 2
    assert (tmp_path / "out" / "ladder.png").stat().st_size > 1000
    assert "| 1500 | 4.19 |" in (tmp_path / "out" / "ladder.md").read_text()
