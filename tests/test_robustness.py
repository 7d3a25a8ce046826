"""``humanoid-walk robustness`` on a tiny protocol (real PyBullet, real agents), the protocol's push timing,
and its one-line errors."""

from __future__ import annotations

import csv
import os
import pathlib
import subprocess
import sys

import pytest

from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_cli.robustness.protocol import FULL, TINY, Protocol, ground_trials, push_times, push_trials

CLI = str(pathlib.Path(sys.executable).parent / "humanoid-walk")


def test_pushes_are_aimed_at_phases_of_the_first_stride_after_the_start_time():
    p = Protocol(push_after_s=5.0, phases=(0.0, 0.25, 0.5, 0.75))
    times, by_time = push_times(p, [4.0, 4.6, 5.1, 5.6, 6.1])
    assert times == pytest.approx([5.1, 5.225, 5.35, 5.475]) and not by_time
    assert push_times(p, [5.2]) == ([5.0, 5.25, 5.5, 5.75], True)  # no whole stride: by time
    trials = push_trials(FULL, 3, [5.0, 5.5, 6.0])
    assert len(trials) == 4 * 4 * 4
    forty_left = [t for t in trials if t.direction == "left" and t.impulse == 40.0]
    assert [t.env_kwargs["pushes"][0] for t in forty_left][1] == [5.125, 0.0, 200.0, 0.0, 0.2]  # 200 N x 0.2 s
    assert all(t.seconds == pytest.approx(t.push_time + 0.2 + 5.0) for t in trials)


def test_the_grounds_are_unannounced_and_the_ice_gives_the_ground_back():
    friction, slope, ice = ground_trials(TINY, 0, nominal_friction=1.0)
    assert friction.env_kwargs == {"friction_schedule": [[0.0, 0.1]]}  # not ground_friction: nothing is told
    assert slope.env_kwargs == {"ground_slope": 5.0}
    assert ice.env_kwargs == {"friction_schedule": [[0.5, 0.1], [1.0, 1.0]]}


@pytest.mark.parametrize("kwargs", [{"phases": (1.0,)}, {"seeds": ()}, {"directions": ("up",)}, {"impulses": (0,)}])
def test_a_bad_protocol_is_refused(kwargs):
    with pytest.raises(UsageError):
        Protocol(**kwargs)


def test_the_command_on_a_tiny_protocol_writes_its_tables_and_plot(tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [CLI, "robustness", "--algo", "balanced-gait", "random", "--preset", "tiny", "-o", "out"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    out = tmp_path / "out"
    rows = list(csv.DictReader((out / "robustness.csv").open()))
    for algo in ("balanced-gait", "random"):
        tests = sorted(r["test"] for r in rows if r["algo"] == algo)
        assert tests == ["friction", "ice", "nominal", "push", "slope"]
    by = {(r["algo"], r["test"]): r for r in rows}
    nominal = by[("balanced-gait", "nominal")]
    assert nominal["fell"] == "False" and float(nominal["distance"]) > 0.3
    assert by[("random", "nominal")]["fell"] == "True"  # random joint targets fall within 2 s
    push = by[("balanced-gait", "push")]
    assert push["direction"] == "left" and float(push["impulse"]) == 20.0 and float(push["push_time"]) >= 1.0
    md = (out / "robustness.md").read_text()
    assert "| push direction | 20 N s | largest survived every time | largest survived once |" in md
    assert "| left | 1/1 | 20 N s | 20 N s |" in md  # BalancedGait survives 20 N s to the left here
    assert "friction 0.1 from the start (not told)" in md and "| goal | measured | |" in md
    assert (out / "robustness.png").stat().st_size > 10_000
    assert "robustness: balanced-gait: onto ice" in result.stdout


def test_the_command_gives_a_one_line_error_for_an_agent_that_cannot_act_there(tmp_path):
    result = subprocess.run([CLI, "robustness", "--algo", "balanced-gait", "--env", "HumanoidWalk-v0"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)  # fmt: skip
    assert result.returncode == 2
    errors = [line for line in result.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and "balanced-gait acts only in" in errors[0]


def test_compare_runs_the_protocol_after_training(tmp_path):
    env = {**os.environ, "MPLBACKEND": "Agg"}
    result = subprocess.run(
        [CLI, "compare", "--envs", "HumanoidWalk-v1", "--algos", "balanced-gait", "--seeds", "1", "-n", "300",
         "--eval-steps", "100", "--ladder-levels", "none", "--robustness", "tiny", "-j", "1", "-o", "cmp",
         "--env-kwargs", "balance_assist:false"],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    rows = list(csv.DictReader((tmp_path / "cmp" / "robustness.csv").open()))
    assert sorted(r["test"] for r in rows) == ["friction", "ice", "nominal", "push", "slope"]
    assert "(no aid)" in (tmp_path / "cmp" / "robustness.md").read_text()


def test_a_learner_acts_in_every_perturbed_episode_not_only_the_nominal_one():
    """A learner acts in every fresh, perturbed env (NNDelayedQ with its nets, carried in predict's state, not in
    the env): every trial equals the shipped walker built on that very env, and differs from BalancedGait, its
    teacher, alone there."""
    from humanoid_walk_cli.envs import make_env
    from humanoid_walk_cli.ladder.command import agent_source
    from humanoid_walk_cli.robustness.runner import AgentSpec, run_episode, seed_results

    root = pathlib.Path(__file__).resolve().parents[1]
    protocol = Protocol(
        seeds=(3,), directions=("left",), impulses=(10.0,), phases=(0.0,), push_after_s=1.0, recovery_s=1.0,
        frictions=(0.3,), slopes=(), ice_friction=None, episode_s=4.0,
    )  # fmt: skip
    spec = AgentSpec("nn-delayed-q", "HumanoidWalk-v1", str(root / "pretrained"), 1)
    results = seed_results(spec, protocol, 3)
    assert [r.trial.test for r in results] == ["nominal", "push", "friction"]

    def alone(algo: str, folder: str, exp_id: int, trial) -> tuple[bool, float, float]:
        source = agent_source(algo, "HumanoidWalk-v1", folder, exp_id, {"balance_assist": False}, 0, None, None)
        kwargs = {**source.env_kwargs, **trial.env_kwargs}
        env = source.play_env(make_env("HumanoidWalk-v1", kwargs, source.env_wrapper))
        try:
            agent = source.build(env)  # built on this env: its controller is the learner's
            fell, t, d, _, _ = run_episode(agent, env, trial.seed, trial.seconds)
        finally:
            env.close()
        return fell, round(t, 6), round(d, 6)

    for r in results[1:]:
        nets = alone("nn-delayed-q", str(root / "pretrained"), 1, r.trial)
        assert (r.fell, round(r.seconds, 6), round(r.distance, 6)) == nets, r.trial.test
        teacher = alone("balanced-gait", "logs", 0, r.trial)
        assert abs(r.distance - teacher[2]) > 1e-3, f"{r.trial.test}: the teacher's episode, not the learner's"


def test_the_friction_goal_needs_no_fall_a_lunge_past_5_m_is_not_walking():
    from humanoid_walk_cli.robustness.protocol import ground_trials
    from humanoid_walk_cli.robustness.report import goals
    from humanoid_walk_cli.robustness.runner import TrialResult

    protocol = Protocol(seeds=(1, 2), frictions=(0.1,), slopes=(), ice_friction=None)

    def result(seed: int, fell: bool, distance: float) -> TrialResult:
        (trial,) = ground_trials(protocol, seed, 1.0)
        return TrialResult("balanced-gait", "HumanoidWalk-v1", trial, fell, 9.0 if fell else 16.7, distance, 0.3)

    def friction_goal(results):
        (row,) = [g for g in goals(results, protocol) if g[0].startswith("friction 0.1")]
        return row

    walked = [result(1, False, 5.2), result(2, False, 5.6)]
    name = "friction 0.1 from the start, not told: >= 5 m, no fall"
    assert friction_goal(walked) == (name, "2/2 (5.2-5.6 m, 0 falls)", "met")
    lunged = [result(1, False, 5.2), result(2, True, 6.3)]  # past 5 m, then down
    assert friction_goal(lunged)[1:] == ("1/2 (5.2-6.3 m, 1 falls)", "missed")
