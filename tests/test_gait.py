"""The gait lab on known cases: a synthetic event sequence, a scripted hop, the hand-coded gait against an
independent physics-rate count, and bad input (no contact, too short, no contact data)."""

from __future__ import annotations

import dataclasses
import itertools
import math
import pathlib

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401
from baselines import HandCodedGait
from humanoid_walk_env.foot_contacts import HEEL_STRIKE, TOE_OFF, FootContacts, FootEvent
from humanoid_walk_env.metrics import WalkingMetrics
from humanoid_walk_env.metrics.gait_events import window_tally
from humanoid_walk_env.metrics.gait_parameters import gait_parameters, symmetry_index
from humanoid_walk_env.metrics.records_writer import interval_scalars
from humanoid_walk_sb3 import run_policy

DT = 0.01  # seconds per physics step of the synthetic sequences
MIN_SWING = 5


def _walk_events(
    n: int,
    left_step: int = 50,
    right_step: int = 50,
    stance: int = 60,
    left_length: float = 0.8,
    right_length: float = 0.6,
    right_stance: int | None = None,
) -> list[FootEvent]:
    """Alternating heel strikes (left first at step 100), each stance ``stance`` steps (the right foot's
    ``right_stance`` if given); a left step (the left foot landing) lasts ``left_step`` physics steps and is
    ``left_length`` m, a right step ``right_step`` and ``right_length``."""
    strikes, t, x = [], 100, 0.0
    for k in range(n):
        foot = k % 2
        if k:
            t += left_step if foot == 0 else right_step
            x += left_length if foot == 0 else right_length
        strikes.append((t, foot, x, 0.1 if foot == 0 else -0.1))
    stances = (stance, stance if right_stance is None else right_stance)
    raw = [(t, foot, HEEL_STRIKE, x, y) for t, foot, x, y in strikes]
    raw += [(t + stances[foot] - 1, foot, TOE_OFF, 0.0, 0.0) for t, foot, _, _ in strikes]
    raw.sort(key=lambda e: (e[0], e[2] == HEEL_STRIKE))
    return [FootEvent(i, *e) for i, e in enumerate(raw)]


def _no_nan(params) -> None:
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        assert not (isinstance(value, float) and math.isnan(value)), f.name


def test_synthetic_walk_gives_its_known_figures():
    events = _walk_events(8)  # strikes at 100, 150, ..., 450; the last toe-off at 509
    tally = window_tally(events, 99, 509, MIN_SWING, DT)
    p = gait_parameters(tally)
    # Steps of 0.8 and 0.6 m: a step-length symmetry index of +29%, beyond the limp bound of 20%.
    assert p.gait == "limp" and p.walks
    assert p.reason.startswith("limp: step length symmetry index +29% (beyond +-20%); under 0.1 m")  # no torso data
    assert p.duration == pytest.approx(4.10)
    assert p.heel_strikes == 8 and p.strides == 6
    assert p.cadence == pytest.approx(8 / 4.10 * 60)
    assert p.duty_factor_left == pytest.approx(240 / 410) and p.duty_factor_right == pytest.approx(240 / 410)
    # Seven hand-overs of 10 physics steps each (stance 60, one strike every 50).
    assert p.double_support == pytest.approx(70 / 410)
    assert p.flight == 0.0 and p.joint_stance == 0.0
    assert p.step_time == pytest.approx(0.5)
    assert p.step_length == pytest.approx((4 * 0.6 + 3 * 0.8) / 7)
    assert p.stride_length == pytest.approx(1.4)
    assert p.step_width == pytest.approx(0.2)
    assert p.step_time_si == pytest.approx(0.0)
    assert p.step_length_si == pytest.approx(100 * (0.8 - 0.6) / 0.7)
    _no_nan(p)


def test_synthetic_limp_shows_in_the_step_time_symmetry():
    # Left steps of 0.4 s, right steps of 0.6 s: SI = 100 * (0.4 - 0.6) / 0.5 = -40%.
    events = _walk_events(9, left_step=40, right_step=60, stance=70, left_length=0.7, right_length=0.7)
    p = gait_parameters(window_tally(events, 99, 569, MIN_SWING, DT))
    assert p.step_time_si == pytest.approx(-40.0) and p.step_length_si == pytest.approx(0.0)
    assert p.gait == "limp" and p.reason.startswith("limp: step time symmetry index -40% (beyond +-20%)")
    assert symmetry_index(1.0, 1.0) == 0.0 and symmetry_index(None, 1.0) is None


def test_a_symmetric_walk_is_a_walk_and_a_step_length_beyond_the_bound_a_limp():
    # Equal steps: a walk. Steps of 0.765 and 0.635 m: SI 19%, within the bound: a walk; 0.78 and 0.62: 23%, a limp.
    for left, right, word in ((0.7, 0.7, "walk"), (0.765, 0.635, "walk"), (0.78, 0.62, "limp")):
        events = _walk_events(8, left_length=left, right_length=right)
        p = gait_parameters(window_tally(events, 99, 509, MIN_SWING, DT))
        assert p.gait == word, (left, right, p.step_length_si)


def test_duty_factors_apart_by_more_than_a_tenth_are_a_limp():
    # Left stance 72 physics steps, right 55, a strike every 50: duty factors 0.71 and 0.54 over the window
    # (apart by 0.17); steps symmetric in time and length, no flight.
    events = _walk_events(8, stance=72, left_length=0.7, right_length=0.7, right_stance=55)
    p = gait_parameters(window_tally(events, 99, 504, MIN_SWING, DT))
    assert p.duty_factor_left - p.duty_factor_right > 0.1 and p.flight == 0.0
    assert p.gait == "limp" and p.reason.startswith("limp: duty factors 0.71 / 0.54 (differ by more than 0.1)")
    # Right stance 66: 0.69 and 0.63, apart by 0.06: a walk.
    events = _walk_events(8, stance=72, left_length=0.7, right_length=0.7, right_stance=66)
    assert gait_parameters(window_tally(events, 99, 515, MIN_SWING, DT)).gait == "walk"


def test_synthetic_run_has_flight_and_is_not_a_walk():
    # Stance of 30 steps, a strike every 50: 20 steps of flight after each stance.
    p = gait_parameters(window_tally(_walk_events(8, stance=30), 99, 479, MIN_SWING, DT))
    assert p.gait == "run" and not p.walks
    assert p.double_support == 0.0
    assert p.flight == pytest.approx(7 * 20 / 380)


def _contacts(step: int, events: list[FootEvent], left: int, right: int, double: int, flight: int) -> FootContacts:
    return FootContacts(step, (left, right), double, flight, (False, False), tuple(events[-8:]), DT, MIN_SWING, 1)


def test_metrics_collect_events_from_infos_like_the_direct_tally():
    events = _walk_events(24)  # strikes every 0.5 s from 1 s on; the last toe-off at step 1309
    metrics = WalkingMetrics(dt=4 * DT, total_mass=50.0, interval_seconds=4.0)
    metrics.start([{"x_position": 0.0, "y_position": 0.0, "foot_contacts": _contacts(0, [], 0, 0, 0, 0)}])
    for step in range(4, 1316, 4):
        seen = [e for e in events if e.step <= step]
        info = {"x_position": step * 0.01, "y_position": 0.0, "foot_contacts": _contacts(step, seen, 0, 0, 0, 0)}
        metrics.update([{**info, "TimeLimit.truncated": True}], [step == 1312])
    p = metrics.episodes[0].gait
    direct = gait_parameters(window_tally(events, 0, 1312, MIN_SWING, DT))
    assert p.heel_strikes == direct.heel_strikes == 24 and p.gait == direct.gait  # flight before the first strike
    assert p.duty_factor_left == pytest.approx(direct.duty_factor_left)
    assert p.double_support == pytest.approx(direct.double_support)
    assert p.heading_drift == 0.0 and p.missed_events == 0
    # The intervals split the same physics steps.
    assert sum(iv.gait.duration + iv.gait.unsteady_time for iv in metrics.intervals) <= p.duration
    assert "gait/cadence" in interval_scalars(metrics.intervals[0])


def test_events_a_long_decision_interval_hides_are_reported():
    events = _walk_events(30)
    metrics = WalkingMetrics(dt=DT, total_mass=50.0)
    metrics.start(None)
    for step in (500, 1000, 1700):  # far more than 8 events between infos
        seen = [e for e in events if e.step <= step]
        metrics.update([{"x_position": 0.0, "foot_contacts": _contacts(step, seen, 0, 0, 0, 0)}], [step == 1700])
    p = metrics.episodes[0].gait
    assert p.missed_events > 0 and "hidden by the decision interval" in p.reason


def test_no_contact_at_all_is_na_with_a_reason():
    metrics = WalkingMetrics(dt=4 * DT, total_mass=50.0)
    metrics.start(None)
    for step in range(4, 400, 4):
        metrics.update([{"x_position": 0.0, "foot_contacts": _contacts(step, [], 0, 0, 0, step)}], [False])
    p = metrics.summary().gait
    assert p.gait == "n/a" and p.reason == "no foot touched the ground"
    assert p.cadence is None and p.duty_factor is None and p.flight is None
    assert "n/a" in p.describe()
    _no_nan(p)


def test_an_env_without_foot_contacts_gives_na_not_a_crash():
    metrics = WalkingMetrics(dt=0.01, total_mass=50.0)
    metrics.start(None)
    metrics.update([{"x_position": 0.1}], [True])
    assert metrics.episodes[0].gait.gait == "n/a"
    assert metrics.summary().gait.reason == "no simulated time"


def test_an_episode_shorter_than_a_stride_is_na_on_the_real_env():
    env = gym.make("HumanoidWalk-v0", max_episode_steps=8)
    metrics = run_policy(HandCodedGait(env), env, 8, seed=0)
    p = metrics.episodes[0].gait
    assert p.gait == "n/a" and p.reason.startswith("no steady gait")
    assert metrics.summary().gait.gait == "n/a"
    _no_nan(p)
    env.close()


def _hop_policy(env: gym.Env, period: int = 15):
    base = env.unwrapped
    names = base.joint_names

    def pose(knee: float, hip: float, ankle: float) -> np.ndarray:
        q = np.zeros(len(names))
        for side in ("left", "right"):
            q[names.index(f"{side}_knee")], q[names.index(f"{side}_hip_y")] = knee, hip
            q[names.index(f"{side}_ankle_y")] = ankle
        return np.clip(base.target_to_action(np.clip(q, base.joint_lower, base.joint_upper)), -1, 1)

    crouch, extend = pose(-1.0, -0.5, -0.5), pose(-0.05, 0.0, 0.4)

    class Hop:
        """Crouch, then extend both legs at once, every ``period`` control steps."""

        def predict(self, obs, state=None, episode_start=None, deterministic=True):
            k = np.zeros(len(obs), dtype=np.int64) if state is None else np.where(episode_start, 0, state)
            return np.where(((k // period) % 2 == 0)[:, None], crouch, extend).astype(np.float32), k + 1

    return Hop()


def test_a_scripted_hop_has_flight_and_no_double_support():
    env = gym.make("HumanoidWalk-v0", balance_assist=True, terminate_when_unhealthy=False)
    metrics = run_policy(_hop_policy(env), env, 300, interval_seconds=1.0, seed=0)
    # The first second holds the landing from the start pose; every later second is hops only.
    hops = [iv.gait for iv in metrics.intervals[1:]]
    assert len(hops) == 4
    for p in hops:
        assert p.gait == "hop", p
        assert p.flight > 0.3
        assert p.double_support == 0.0 and p.joint_stance > 0.0
    env.close()


def _debounced(contact: np.ndarray, min_swing: int) -> np.ndarray:
    """The test's own debounce: fill contact gaps shorter than ``min_swing`` steps between two contacts."""
    stance = contact.copy()
    on = np.flatnonzero(contact)
    for a, b in itertools.pairwise(on):
        if 1 < b - a <= min_swing:
            stance[a:b] = True
    return stance


def test_the_hand_coded_gait_agrees_with_an_independent_physics_rate_count():
    # A frame_skip=1 twin stepped 4 times per action runs the same trajectory bit for bit (asserted);
    # its public per-step contacts are a physics-rate count made without the env's counter.
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    twin = gym.make("HumanoidWalk-v0", balance_assist=True, frame_skip=1, max_episode_steps=4000)
    gait = HandCodedGait(env)
    obs, info = env.reset(seed=11)
    twin.reset(seed=11)
    metrics = WalkingMetrics(env.unwrapped.dt, env.unwrapped.total_mass)
    metrics.start([info])
    raw, state = [], None
    for k in range(300):
        action, state = gait.predict(obs, state=state, episode_start=np.array([k == 0]))
        obs, _, _, _, info = env.step(action)
        for _ in range(4):
            twin_obs, _, _, _, twin_info = twin.step(action)
            raw.append((twin_info["left_foot_contact"], twin_info["right_foot_contact"]))
        assert np.array_equal(obs, twin_obs)
        metrics.update([{**info, "TimeLimit.truncated": k == 299}], [k == 299])
    p = metrics.episodes[0].gait
    raw = np.array(raw)
    min_swing = info["foot_contacts"].min_swing_steps
    left, right = (_debounced(raw[:, f], min_swing) for f in (0, 1))
    touchdowns = [int(np.count_nonzero(s[1:] & ~s[:-1]) + s[0]) for s in (left, right)]
    assert [int(n) for n in info["foot_contacts"].contact_steps] == raw.sum(axis=0).tolist()
    assert p.heel_strikes == sum(touchdowns) and p.strides == sum(touchdowns) - 2
    n = len(raw)
    # A stance still open at the end runs to the end in the metrics: at most a debounce's difference.
    tolerance = (min_swing + 1) / n
    assert p.duty_factor_left == pytest.approx(left.mean(), abs=tolerance)
    assert p.duty_factor_right == pytest.approx(right.mean(), abs=tolerance)
    assert p.double_support + p.joint_stance == pytest.approx((left & right).mean(), abs=tolerance)
    assert p.flight == pytest.approx((~left & ~right).mean(), abs=tolerance)
    assert p.contact_flight == pytest.approx((~raw[:, 0] & ~raw[:, 1]).mean())
    # What it is: a hopping run held up by the aid (no double support, a fifth of the time in flight).
    assert p.gait == "run" and p.double_support == 0.0 and 0.1 < p.flight < 0.3
    env.close()
    twin.close()


def test_control_rate_contacts_are_labelled_as_such():
    env = gym.make("HumanoidWalk-v0", physics_rate_contacts=False, max_episode_steps=40)
    p = run_policy(HandCodedGait(env), env, 40, seed=0).summary().gait
    assert p.contact_rate == "control"
    env.close()


def test_the_gait_cycle_of_the_hand_coded_gait_has_its_strides_and_toe_off(tmp_path: pathlib.Path):
    from humanoid_walk_cli.gait_plot import plot_gait_cycle
    from humanoid_walk_env.metrics.gait_cycle import CYCLE_POINTS, GaitCycleRecorder

    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    gait = HandCodedGait(env)
    recorder = GaitCycleRecorder(env.unwrapped.joint_names)
    obs, _ = env.reset(seed=11)
    state = None
    for k in range(240):
        action, state = gait.predict(obs, state=state, episode_start=np.array([k == 0]))
        obs, _, _, _, info = env.step(action)
        recorder.record(env.unwrapped.joint_positions(), info)
    left, right = recorder.cycles()
    for leg in (left, right):
        # 4 s of a 1 s cycle: 3 complete strides per leg at least.
        assert leg.strides >= 3
        knee = leg.angles["knee flexion"]
        assert knee.shape == (leg.strides, CYCLE_POINTS)
        assert knee.min() > 0.0  # the knee never hyperextends (its range stops at -2 degrees)
        assert knee.max() - knee.min() > 30.0  # it flexes in swing
        assert 20.0 < np.mean(leg.toe_off) < 60.0
    path = plot_gait_cycle((left, right), tmp_path / "cycle.png", "hand-coded")
    assert path.stat().st_size > 10_000
    env.close()


def test_the_gait_cycle_of_a_body_without_ankles_leaves_that_panel_empty():
    from humanoid_walk_env.metrics.gait_cycle import GaitCycleRecorder

    env = gym.make("HumanoidWalk-v0", model="humanoid17_noankle")
    left, _ = GaitCycleRecorder(env.unwrapped.joint_names).cycles()
    assert left.angles["ankle dorsiflexion"] is None and left.strides == 0
    env.close()


def test_kicks_while_falling_are_no_gait():
    # Without the aid the hand-coded gait falls within a second, kicking on the way down: no steady gait.
    env = gym.make("HumanoidWalk-v0")
    metrics = run_policy(HandCodedGait(env), env, 300, seed=0)
    assert metrics.summary().falls >= 3
    p = metrics.summary().gait
    assert p.gait == "n/a" and p.reason.startswith("no steady gait") and p.unsteady_time > 4.0
    assert all(e.gait.gait == "n/a" for e in metrics.episodes)
    _no_nan(p)
    env.close()


def _events(raw: list[tuple[int, int, str]]) -> list[FootEvent]:
    """FootEvents from (physics step, foot, kind), numbered in the list's order (the order they came in)."""
    return [FootEvent(i, step, foot, kind, 0.5 * step / 100, 0.0) for i, (step, foot, kind) in enumerate(raw)]


def test_a_no_flight_gait_whose_strikes_do_not_alternate_is_a_shuffle_not_a_walk():
    """The left foot lands once every 250 steps and stands; the right steps four times in between: no
    flight, duty factors 0.98 and 0.76, but 3 of 5 successive strikes are by the same foot (it was "walk")."""
    raw = []
    for group in range(3):
        s = 100 + 250 * group
        raw += [(s, 0, HEEL_STRIKE), (s + 244, 0, TOE_OFF)]
        for k, stance in zip((50, 100, 150, 200), (45, 45, 45, 55)):
            raw += [(s + k, 1, HEEL_STRIKE), (s + k + stance - 1, 1, TOE_OFF)]
    raw.sort()
    tally = window_tally(_events(raw), 99, 849, MIN_SWING, DT)
    assert tally.repeats == 9 and tally.alternations == 5
    p = gait_parameters(tally)
    assert p.flight == 0.0 and p.duty_factor >= 0.5
    assert p.gait == "shuffle" and not p.walks


def test_a_late_toe_off_is_taken_in_step_order():
    """The env declares a toe-off ``min_swing_steps`` after its step, so it can come after the other foot's
    next strike; a window that ends between the two still ends the stance at the toe-off's step (it used to
    stop reading at the later strike and leave the stance open to the window's end)."""
    raw = [(10, 0, HEEL_STRIKE), (50, 1, HEEL_STRIKE), (40, 0, TOE_OFF)]  # the order the env appends them
    late = window_tally(_events(raw), 0, 45, MIN_SWING, DT)
    ordered = window_tally(_events(sorted(raw)), 0, 45, MIN_SWING, DT)
    assert late.stance_steps == ordered.stance_steps == [31, 0]
    assert late.flight_steps == ordered.flight_steps == 45 - 31


def test_a_falls_cut_off_second_takes_its_own_raw_contact_counts():
    """Each part of a fallen episode (the gait, the cut-off fall) holds the raw contact counts of its own
    physics steps: left + right - both + neither = its steps (the kept part held the whole episode's)."""
    from humanoid_walk_env.metrics.gait_events import GaitEvents

    env = gym.make("HumanoidWalk-v0")
    gait = HandCodedGait(env)
    obs, info = env.reset(seed=0)
    events = GaitEvents(1, fall_seconds=0.25)
    events.start([info])
    state = None
    for _ in range(300):
        action, state = gait.predict(obs, state)
        obs, _, terminated, _, info = env.step(action)
        events.update(0, info)
        if terminated:
            break
    assert terminated
    env_state = events._envs[0]
    parts = env_state.tallies(env_state.first, 0, cut_steps=60)  # 0.25 s of 240 Hz physics
    assert len(parts) == 2 and all(t.physics_steps > 0 for t in parts)
    for t in parts:
        left, right = t.contact_steps
        assert left + right - t.contact_double_steps + t.contact_flight_steps == t.physics_steps
    assert sum(t.physics_steps for t in parts) == info["foot_contacts"].physics_steps
    assert sum(t.contact_flight_steps for t in parts) == info["foot_contacts"].flight_steps
    env.close()
