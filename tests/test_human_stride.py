"""BalancedGait's human stride (issue 20), chosen by name: longer, slower steps on HumanoidWalk-v1 with no aid;
its options are checked and stay off in the defaults."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait, BalancedGaitGains
from humanoid_walk_sb3.runner import run_policy


def test_the_human_stride_walks_ten_metres_at_1_4_m_s_with_long_steps():
    # Issue 20's test: >= 10 m at 1.4 m/s with cadence <= 135, test-sized (11 s, the start-up included), on reset
    # seed 0 (not one of the search's 100-104), no aid.
    gains = BalancedGaitGains.human_stride()
    assert gains.default_speed == 1.4
    env = gym.make("HumanoidWalk-v1", max_episode_steps=660, **BalancedGait.env_kwargs(gains))
    assert not env.unwrapped.balance_assist
    metrics = run_policy(BalancedGait(env, gains=gains), env, n_steps=660, seed=0)
    env.close()
    episode = metrics.episodes[0]
    assert not episode.fell and episode.length == 660
    assert episode.distance >= 10.0
    gait = episode.gait
    assert gait.gait == "walk" and gait.cadence <= 135.0 and gait.step_length >= 0.5  # the defaults: 290, 0.21 m


def test_the_defaults_keep_every_stride_option_off():
    d = BalancedGaitGains()
    assert (d.swing_hip_per_speed, d.swing_seconds_per_speed, d.stance_push, d.step_width, d.k_speed_integral) == (
        0.0, 0.0, 0.0, 0.0, 0.0,
    )  # fmt: skip
    assert BalancedGaitGains.for_friction(1.0) == d  # the human stride only by name


@pytest.mark.parametrize("field, value", [("step_width", -0.1), ("speed_integral_limit", -1.0),
                                          ("stance_push_after", -0.2), ("k_speed_integral", float("inf")),
                                          ("speed_integral_behind", 1.5), ("speed_integral_behind", -0.1)])  # fmt: skip
def test_bad_stride_options_raise_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        dataclasses.replace(BalancedGaitGains.human_stride(), **{field: value})


@pytest.mark.parametrize("behind", [0.0, 1.0])
def test_the_speed_integral_brakes_only_when_told_not_to_push(behind):
    # speed_integral_behind=0: the integral (predict's fifth state row) never goes below 0, so it only brakes a walk
    # that runs ahead; 1: it is bounded by speed_integral_limit either way (a fast command runs behind).
    gains = dataclasses.replace(BalancedGaitGains.human_stride(), k_speed_integral=0.3, speed_integral_behind=behind)
    env = gym.make("HumanoidWalk-v1", max_episode_steps=240, **BalancedGait.env_kwargs(gains))
    gait = BalancedGait(env, gains=gains, target_speed=1.4)
    obs, _ = env.reset(seed=0)
    state, lowest = None, 0.0
    for t in range(240):
        action, state = gait.predict(obs, state=state, episode_start=np.array([t == 0]))
        lowest = min(lowest, float(state[0, 4]))
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    env.close()
    assert lowest >= -gains.speed_integral_limit
    assert lowest == 0.0 if behind == 0.0 else lowest < -0.1  # the start-up from rest runs behind 1.4 m/s
