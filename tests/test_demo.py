"""``compare --demo``: its DAgger part and its clip at a tiny budget (real PyBullet, SB3 and torch), the bare-loop
speed it prints beside its wall time, and the time scaled to the slow machine it is sized for."""

from __future__ import annotations

import math
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_the_demo_trains_a_student_films_it_beside_its_teacher_and_prints_the_bare_loop_speed(tmp_path, capsys):
    from PIL import Image

    from humanoid_walk_cli.compare.demo import GIF_NAME, run_demo
    from humanoid_walk_cli.compare.run import CompareConfig
    from humanoid_walk_cli.compare.side_by_side import EVERY, PANEL_WIDTH

    out = tmp_path / "demo"
    config = CompareConfig(
        envs=("HumanoidWalk-v1",), algos=("balanced-gait", "dagger"), seeds=1, fixed_seeds=1, control_steps=100,
        pretrained=("dagger",), pretrained_folder=str(ROOT / "pretrained"),
        per_algo={"dagger": {"control_steps": 200, "hyperparams": {
            "steps_per_round": 100, "n_epochs": 2, "eval_seeds": [500], "eval_max_steps": 20}}},
        eval_steps=30, eval_freq=0, save_freq=0, jobs=2, out=str(out), ladder_levels=(), interval_seconds=1.0,
    )  # fmt: skip
    assert run_demo(config, clip_seconds=1.0, speed_steps=200) == 0
    printed = capsys.readouterr().out
    # The student was trained here: 2 rounds of 100 labels, saved where the clip found it.
    assert (out / "logs" / "dagger" / "HumanoidWalk-v1_1" / "HumanoidWalk-v1.zip").exists()
    table = (out / "results.md").read_text()
    assert "DAgger student" in table and "shipped" in table and "balanced gait" in table
    # The clip: the teacher, the student trained here and the shipped student side by side, a frame every EVERY
    # control steps of its 1 s (60 control steps) unless all three fell earlier.
    gif = out / GIF_NAME
    with Image.open(gif) as image:
        assert image.size[0] == 3 * PANEL_WIDTH and image.size[1] > 100
        assert 1 < image.n_frames <= 60 // EVERY + 1
    assert gif.stat().st_size < 3_000_000
    assert f"demo: {gif}" in printed and "teacher: BalancedGait:" in printed and "trained here" in printed
    # The machine's bare-loop speed, the wall time and the time scaled to a bare loop of 650 steps/s, one line each.
    speeds = [float(part.split(" control steps/s")[0]) for part in printed.split("bare PyBullet loop runs ")[1:]]
    assert len(speeds) == 2 and min(speeds) > 0  # at the start and at the end
    assert "scaled to a bare loop of 650 steps/s" in printed and "by the CPU clock the bare loop ran" in printed
    written = (out / "results.md").read_text()
    assert "## Time" in written and "## The DAgger student's rounds" in written
    # The student's rounds: 2 of 100 labels each, measured alone, and the one it kept.
    assert "demo: DAgger round 0: teacher acts 1.00 of the time, 100 labels" in printed
    assert "demo: DAgger round 1: teacher acts 0.50 of the time, 200 labels" in printed
    assert "demo: DAgger kept round" in printed


def test_the_scaled_time_is_the_wall_time_in_proportion_to_the_bare_loop() -> None:
    from humanoid_walk_cli.compare.demo import GOAL_SECONDS, SLOW_MACHINE, DemoTiming

    # A machine twice as fast as the slow one (the mean of its two measurements): the slow one takes twice as long.
    speeds = (2.5 * SLOW_MACHINE, 1.5 * SLOW_MACHINE)
    timing = DemoTiming(speeds, wall_seconds=100.0, cpu_seconds=150.0, load=(1.0, 2.0))
    assert timing.speed == 2 * SLOW_MACHINE and timing.scaled_seconds == 200.0
    text = timing.describe()
    assert "goal <= 300 s: met" in text and "1625 control steps/s at the start and 975 at the end" in text
    assert "75% of 2 cores' time" in text
    # The work, load aside: 150 s of CPU over 2 cores at a core speed of 1300 steps/s is 150 s on the slow machine.
    timed = DemoTiming(speeds, wall_seconds=100.0, cpu_seconds=150.0, load=(1.0, 2.0), bare_loop_cpu=2 * SLOW_MACHINE)
    assert timed.work_seconds == 150.0 and "= 150 s (a lower bound" in timed.describe()
    slow = DemoTiming((SLOW_MACHINE,) * 2, wall_seconds=GOAL_SECONDS + 1, cpu_seconds=1.0, load=(math.nan,) * 2)
    assert "missed" in slow.describe()


def test_film_refuses_bad_arguments_by_name(tmp_path) -> None:
    from humanoid_walk_cli.compare.side_by_side import Panel, film

    panel = Panel("shipped", str(ROOT / "pretrained"), "dagger")
    with pytest.raises(ValueError, match="panels"):
        film([], "HumanoidWalk-v1", tmp_path / "a.gif")
    for kwargs, name in (({"seconds": 0.0}, "seconds"), ({"every": 0}, "every"), ({"width": 8}, "width")):
        with pytest.raises(ValueError, match=name):
            film([panel], "HumanoidWalk-v1", tmp_path / "a.gif", **kwargs)


def test_the_bare_loop_refuses_an_unknown_control_and_runs_in_both() -> None:
    from humanoid_walk_env.bare_loop import bare_loop_rate, machine_speed

    with pytest.raises(ValueError, match="control"):
        bare_loop_rate("pd", 10)
    with pytest.raises(ValueError, match="steps"):
        bare_loop_rate("position", 0)
    with pytest.raises(ValueError, match="repeats"):
        machine_speed(10, repeats=0)
    assert bare_loop_rate("torque", 50, physics_rate_contacts=True) > 0 and machine_speed(50, repeats=1) > 0
