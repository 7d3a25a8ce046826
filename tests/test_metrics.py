"""The walking metrics on a scripted trajectory whose answer is known, then the same keys in tensorboard
from the plain runner (a baseline) and from the SB3 callback (a learner) on the real env."""

from __future__ import annotations

import math

import gymnasium as gym
import pytest
from stable_baselines3 import DQN
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

import humanoid_walk_env  # noqa: F401  (registers the env ids)
from baselines import HandCodedGait
from humanoid_walk_env.metrics import (
    KEY_COST_OF_TRANSPORT,
    KEY_DISTANCE,
    KEY_EPISODE_LENGTH,
    KEY_FALLS_PER_MIN,
    KEY_FORWARD_VELOCITY,
    WalkingMetrics,
)
from humanoid_walk_env.wrappers import PostureActions
from humanoid_walk_sb3 import WalkingMetricsCallback, run_policy

DT, MASS, G = 0.1, 10.0, 9.81


def scripted_run(metrics: WalkingMetrics, give_reset_infos: bool = True) -> None:
    """Episode 1: 15 steps of +0.1 m at 20 W, then a fall at x = 1.5 and a reset to x = 0.
    Episode 2: 10 steps of +0.05 m at 20 W, truncated by the time limit at x = 0.5, reset to 0.
    Then 5 steps standing still at 0 W. 30 steps = three 1 s intervals."""
    reset = [{"x_position": 0.0}] if give_reset_infos else None
    metrics.start(reset)
    x = 0.0
    for k in range(15):
        x += 0.1
        info = {"x_position": x, "x_velocity": 0.1 / DT, "mechanical_power": 20.0}
        metrics.update([info], [k == 14], reset)
    x = 0.0
    for k in range(10):
        x += 0.05
        info = {"x_position": x, "x_velocity": 0.05 / DT, "mechanical_power": 20.0}
        if k == 9:
            info["TimeLimit.truncated"] = True
        metrics.update([info], [k == 9], reset)
    for _ in range(5):
        metrics.update([{"x_position": 0.0, "x_velocity": 0.0, "mechanical_power": 0.0}], [False], reset)


@pytest.mark.parametrize("give_reset_infos", [True, False])
def test_scripted_trajectory_gives_the_known_metrics(give_reset_infos):
    metrics = WalkingMetrics(DT, MASS, interval_seconds=1.0)
    scripted_run(metrics, give_reset_infos)
    first, second, third = metrics.intervals
    assert [iv.control_steps for iv in metrics.intervals] == [10, 20, 30]
    # 1: ten steps of 0.1 m in 1 s; 20 J over 1 m.
    assert first.forward_velocity == pytest.approx(1.0)
    assert first.falls_per_min == 0.0
    assert first.cost_of_transport == pytest.approx(20.0 / (MASS * G * 1.0))
    # 2: +0.5 m, the fall's jump back of -1.5 m, then +0.25 m; one fall in 1 s is 60 per minute.
    assert second.forward_velocity == pytest.approx(0.5 - 1.5 + 0.25)
    assert second.falls_per_min == pytest.approx(60.0)
    assert second.walked_distance == pytest.approx(0.75)
    assert second.cost_of_transport == pytest.approx(20.0 / (MASS * G * 0.75))
    # 3: +0.25 m; the time-limit reset is not a fall and its jump does not count.
    assert third.forward_velocity == pytest.approx(0.25)
    assert third.falls_per_min == 0.0
    assert third.energy == pytest.approx(10.0)
    ep1, ep2 = metrics.episodes
    assert (ep1.distance, ep1.length, ep1.fell) == (pytest.approx(1.5), 15, True)
    assert (ep2.distance, ep2.length, ep2.fell) == (pytest.approx(0.5), 10, False)
    assert ep1.cost_of_transport == pytest.approx(30.0 / (MASS * G * 1.5))
    summary = metrics.summary()
    assert summary.forward_velocity == pytest.approx(0.5 / 3.0)
    assert summary.falls == 1 and summary.falls_per_min == pytest.approx(20.0)
    assert summary.mean_distance == pytest.approx(1.0) and summary.mean_episode_length == 12.5
    assert summary.cost_of_transport == pytest.approx(50.0 / (MASS * G * 2.0))


def test_fall_resets_can_be_left_out_and_standing_still_has_no_cost_of_transport():
    metrics = WalkingMetrics(DT, MASS, interval_seconds=1.0, count_fall_resets=False)
    scripted_run(metrics)
    assert metrics.intervals[1].forward_velocity == pytest.approx(0.75)
    still = WalkingMetrics(DT, MASS, interval_seconds=1.0)
    still.start([{"x_position": 0.0}])
    for _ in range(10):
        still.update([{"x_position": 0.0, "x_velocity": 0.0, "mechanical_power": 5.0}], [False])
    assert math.isnan(still.intervals[0].cost_of_transport)


def test_envs_are_pooled_and_multi_step_actions_count_their_control_steps():
    metrics = WalkingMetrics(DT, MASS, n_envs=2, interval_seconds=1.0)
    metrics.start([{"x_position": 0.0}, {"x_position": 0.0}])
    for k in range(1, 3):  # two decisions of 5 control steps each; env 0 walks 0.5 m a decision
        infos = [
            {"x_position": 0.5 * k, "x_velocity": 1.0, "mechanical_power": 10.0, "control_steps": 5},
            {"x_position": 0.0, "x_velocity": 0.0, "mechanical_power": 10.0, "control_steps": 5},
        ]
        metrics.update(infos, [False, False])
    (interval,) = metrics.intervals
    assert interval.control_steps == 20 and interval.sim_time == pytest.approx(1.0)
    assert interval.forward_velocity == pytest.approx(0.5)  # 1 m over 2 env-seconds
    assert interval.energy == pytest.approx(20.0)


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [({"dt": 0.0}, "dt"), ({"total_mass": -1.0}, "total_mass"), ({"interval_seconds": 0.0}, "interval_seconds")],
)
def test_bad_arguments_raise_value_error_naming_them(kwargs, argument):
    with pytest.raises(ValueError, match=argument):
        WalkingMetrics(**{"dt": DT, "total_mass": MASS, **kwargs})


def tensorboard_scalars(log_dir: str) -> dict[str, list]:
    accumulator = EventAccumulator(log_dir)
    accumulator.Reload()
    return {tag: accumulator.Scalars(tag) for tag in accumulator.Tags()["scalars"]}


def test_runner_logs_a_baseline_under_the_walk_keys(tmp_path):
    env = gym.make("HumanoidWalk-v0", balance_assist=True, max_episode_steps=150)
    metrics = run_policy(HandCodedGait(env), env, n_steps=300, log_dir=str(tmp_path), interval_seconds=1.0)
    env.close()
    scalars = tensorboard_scalars(str(tmp_path))
    for key in (KEY_FORWARD_VELOCITY, KEY_FALLS_PER_MIN, KEY_COST_OF_TRANSPORT, KEY_DISTANCE, KEY_EPISODE_LENGTH):
        assert key in scalars
    assert [e.step for e in scalars[KEY_FORWARD_VELOCITY]] == [60, 120, 180, 240, 300]
    assert len(metrics.episodes) == 2 and all(e.length == 150 for e in metrics.episodes)
    # The gait walks about 1.3 m/s with the aid: the velocity of the first second's interval is above 0.5.
    assert scalars[KEY_FORWARD_VELOCITY][1].value > 0.5
    assert scalars[KEY_DISTANCE][0].value == pytest.approx(metrics.episodes[0].distance, rel=1e-5)


def test_callback_logs_an_sb3_learner_under_the_same_keys(tmp_path):
    env = PostureActions(gym.make("HumanoidWalk-v0", balance_assist=True, max_episode_steps=50), decision_interval=5)
    callback = WalkingMetricsCallback(interval_seconds=0.5)
    # No gradient step is needed to test the logging: learning starts after the run.
    model = DQN("MlpPolicy", env, buffer_size=100, learning_starts=1000, tensorboard_log=str(tmp_path), device="cpu")
    model.learn(24, callback=callback, tb_log_name="dqn")
    env.close()
    assert callback.metrics is not None
    assert callback.metrics.control_steps == 120  # 24 decisions of 5 control steps
    assert len(callback.metrics.intervals) == 4 and len(callback.metrics.episodes) == 2
    scalars = tensorboard_scalars(str(tmp_path / "dqn_1"))
    assert [e.step for e in scalars[KEY_FORWARD_VELOCITY]] == [30, 60, 90, 120]
    assert [e.step for e in scalars[KEY_EPISODE_LENGTH]] == [50, 100]
    assert KEY_DISTANCE in scalars and KEY_FALLS_PER_MIN in scalars


def test_distance_before_the_fall_leaves_out_the_last_second():
    """dx/dt pays for a final lunge: beside the raw distance, the distance 1 s before a fall's end. Scripted:
    20 steps of +0.1 m (dt 0.1 s), then a 10-step lunge of +0.5 m each: raw 7.0 m, 1 s before the end 2.0 m."""
    metrics = WalkingMetrics(dt=DT, total_mass=MASS, fall_seconds=1.0)
    reset = [{"x_position": 0.0}]
    metrics.start(reset)
    x = 0.0
    for k in range(30):
        x += 0.1 if k < 20 else 0.5
        metrics.update([{"x_position": x, "x_velocity": 1.0, "mechanical_power": 1.0}], [k == 29], reset)
    # A time-limited episode keeps its whole distance; one that falls within its first second has none.
    for k in range(5):
        metrics.update([{"x_position": 0.2 * (k + 1), "TimeLimit.truncated": k == 4}], [k == 4], reset)
    for k in range(5):
        metrics.update([{"x_position": 0.3 * (k + 1)}], [k == 4], reset)
    fell, timed_out, short = metrics.episodes
    assert fell.fell and fell.distance == pytest.approx(7.0) and fell.distance_before_fall == pytest.approx(2.0)
    assert not timed_out.fell and timed_out.distance_before_fall == timed_out.distance == pytest.approx(1.0)
    assert short.fell and short.distance_before_fall == 0.0
    assert metrics.summary().mean_distance_before_fall == pytest.approx(1.0)


def test_falling_forward_shows_as_distance_the_gait_did_not_walk():
    """BalancedGait commanded at 1.6 m/s (a known fall, no aid) walks about 2 s and falls forward: about
    1.25 m per episode, of which the last second's lunge is about 1 m."""
    from baselines import BalancedGait

    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    gait = BalancedGait(env)
    gait.set_command({"target_speed": 1.6})
    metrics = run_policy(gait, env, 400, seed=0)
    falls = [e for e in metrics.episodes if e.fell]
    assert len(falls) >= 2
    for e in falls:
        assert e.distance > 1.0 and 0.0 < e.distance_before_fall < 0.4 * e.distance
    env.close()
