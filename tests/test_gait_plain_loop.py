"""HandCodedGait.predict(obs) in a plain loop, without state: it used to keep the cycle at phase 0
and stand still, silently. Now it advances its own counter (and says so once); SB3's stateful
convention (state handed back, episode_start) is unchanged."""

import warnings

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import HandCodedGait
from humanoid_walk_sb3 import run_policy


def plain_loop_distance(gait, env, steps):
    obs, info = env.reset(seed=0)
    x0 = info["x_position"]
    for _ in range(steps):
        action, _ = gait.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        assert not (terminated or truncated)
    return info["x_position"] - x0


def test_a_plain_loop_walks_like_the_stateful_one_and_warns_once():
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    gait = HandCodedGait(env)
    with pytest.warns(UserWarning, match="got no state") as record:
        distance = plain_loop_distance(gait, env, 300)
    assert len([w for w in record if "got no state" in str(w.message)]) == 1
    stateful = run_policy(HandCodedGait(env), env, n_steps=300, seed=0).summary()
    assert distance > 4.0  # 1.33 m/s for 5 s; standing at phase 0 moved it about 0 m
    assert distance == pytest.approx(stateful.walked_distance, rel=0.05)
    env.close()


def test_reset_restarts_the_own_counter_and_state_still_rules():
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    gait = HandCodedGait(env)
    obs, _ = env.reset(seed=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        first, _ = gait.predict(obs)
        second, _ = gait.predict(obs)
        gait.reset()
        again, _ = gait.predict(obs)
    assert not np.allclose(first, second)  # the phase moved on between calls
    np.testing.assert_array_equal(first, again)
    # SB3's convention: the state passed in decides, the own counter does not interfere
    action_at_7, next_state = gait.predict(obs, state=np.array([7]), episode_start=np.array([False]))
    assert next_state.tolist() == [8]
    fresh = HandCodedGait(env)
    np.testing.assert_array_equal(action_at_7, fresh.predict(obs, state=np.array([7]))[0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # evaluate_policy's first call (state None, episode_start set): no warning
        start, _ = fresh.predict(obs, state=None, episode_start=np.array([True]))
    np.testing.assert_array_equal(start, first)
    env.close()
