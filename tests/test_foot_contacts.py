"""Foot contacts at the physics rate: v0 keeps its numbers, and the counts add up."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401
from humanoid_walk_env.foot_contacts import HEEL_STRIKE, TOE_OFF, FootContacts


def _rollout(n_steps: int, **kwargs) -> tuple[np.ndarray, list[float], list[FootContacts]]:
    env = gym.make("HumanoidWalk-v0", **kwargs)
    obs, _ = env.reset(seed=3)
    rows, rewards, contacts = [obs], [], []
    n = env.action_space.shape[0]
    rng = np.random.default_rng(0)
    for k in range(n_steps):
        action = (0.6 * np.sin(0.15 * k + np.arange(n)) + 0.2 * rng.standard_normal(n)).astype(np.float32)
        obs, reward, terminated, _, info = env.step(action)
        rows.append(obs)
        rewards.append(float(reward))
        contacts.append(info["foot_contacts"])
        if terminated:
            obs, _ = env.reset(seed=k)
            rows.append(obs)
    env.close()
    return np.array(rows), rewards, contacts


@pytest.mark.parametrize("control", ["position", "torque"])
@pytest.mark.parametrize("frame_skip", [4, 3])
def test_physics_rate_stepping_is_bit_identical_to_v0s_one_call_stepping(control, frame_skip):
    # The default steps one physics step per stepSimulation call to count contacts; v0 stepped a control
    # step in one call (numSubSteps). Same actions, same seed: every observation and reward must be equal.
    kwargs = {"control": control, "frame_skip": frame_skip}
    fast_obs, fast_rewards, _ = _rollout(120, physics_rate_contacts=False, **kwargs)
    obs, rewards, _ = _rollout(120, **kwargs)
    assert obs.shape == fast_obs.shape
    assert np.array_equal(obs, fast_obs)
    assert rewards == fast_rewards


@pytest.mark.parametrize("frame_skip", [4, 3])
def test_v1_position_motors_have_the_same_cap_on_both_stepping_paths(frame_skip):
    # Regression (issue 21): on v1's one-call path (physics_rate_contacts=False) the motors got frame_skip
    # times their cap, as only v0's bodies were rescaled; the joint angles were 0.67 rad apart after 8 steps.
    def joint_angles(physics_rate_contacts: bool) -> np.ndarray:
        env = gym.make("HumanoidWalk-v1", frame_skip=frame_skip, physics_rate_contacts=physics_rate_contacts)
        env.reset(seed=3)
        rng = np.random.default_rng(0)
        rows = []
        for k in range(30):
            action = (0.6 * np.sin(0.15 * k + np.arange(17)) + 0.2 * rng.standard_normal(17)).astype(np.float32)
            env.step(action)
            rows.append(env.unwrapped.joint_positions())
        env.close()
        return np.array(rows)

    one_call, per_physics_step = joint_angles(False), joint_angles(True)
    if frame_skip == 4:  # a power of two: the rescaled cap is exact, so the paths agree bit for bit
        np.testing.assert_array_equal(one_call, per_physics_step)
    else:  # 1/3 rounds: the paths agree to rounding
        np.testing.assert_allclose(one_call, per_physics_step, rtol=0, atol=1e-9)


def test_counts_add_up_and_start_at_zero():
    env = gym.make("HumanoidWalk-v0")
    _, info = env.reset(seed=0)
    start = info["foot_contacts"]
    assert start.physics_steps == 0 and start.contact_steps == (0, 0) and start.events == ()
    # The reset pose floats 2 mm above the ground and no solver step has pushed on it yet.
    assert start.stance == (False, False)
    assert start.step_seconds == pytest.approx(1 / 240)
    _, _, contacts = _rollout(200)
    for c in contacts:
        left, right = c.contact_steps
        # Inclusion-exclusion over the physics steps: left + right - both + neither = all.
        assert left + right - c.double_steps + c.flight_steps == c.physics_steps
        # The latest events, consecutive and oldest first.
        indices = [e.index for e in c.events]
        assert indices == list(range(indices[0], indices[0] + len(indices))) if indices else c.events == ()
        assert {e.kind for e in c.events} <= {HEEL_STRIKE, TOE_OFF}
    assert contacts[10].physics_steps == 11 * 4
    env.close()


def test_standing_still_lands_on_both_feet_at_once():
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    env.reset(seed=0)
    hold = env.unwrapped.target_to_action(env.unwrapped.joint_positions()).astype(np.float32)
    for _ in range(60):
        _, _, terminated, _, info = env.step(hold)
        assert not terminated
    c = info["foot_contacts"]
    assert c.physics_steps == 240
    left, right = c.events[0], c.events[1]
    # The start pose drops onto both feet: two heel strikes at the same physics step, flight only before.
    assert (left.foot, right.foot, left.kind, right.kind) == (0, 1, HEEL_STRIKE, HEEL_STRIKE)
    assert left.step == right.step and 0 < left.step < 30
    assert c.flight_steps == left.step - 1
    assert left.y > 0 > right.y  # the left foot is on the +y side, facing +x
    assert c.double_steps > 0.8 * c.physics_steps
    env.close()


def test_control_rate_counting_reads_once_per_control_step():
    env = gym.make("HumanoidWalk-v0", physics_rate_contacts=False)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    c = info["foot_contacts"]
    assert c.physics_steps == 4 and c.sample_steps == 4 and c.step_seconds == pytest.approx(1 / 240)
    assert sum(c.contact_steps) % 4 == 0 and c.flight_steps % 4 == 0
    env.close()
