"""BalancedGait's default behaviour is pinned: learners are trained over it, so a refactor (or a new option left
at its default) must not move a single action. Measured on main at 020897a.

Bit for bit only on the platform the figures were pinned on (the same numpy, PyBullet, Python and machine): another
build of either may round a float differently with no bug, and a walk amplifies that. Elsewhere the figures must
agree within a tolerance that a behaviour change (a gain, a law firing) exceeds by far."""

from __future__ import annotations

import hashlib
import importlib.metadata
import platform
import sys

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait

# HumanoidWalk-v1, friction 1.0, no aid, default gains and target speed, reset seed 0, 300 control steps (5 s).
PINNED_SHA256 = "a30d529a31700f43f81d0fc5e1c50ef05a28749867110eae8f5edc8287ad168c"
PINNED_SUM, PINNED_ABS_SUM = 1225.883759829961, 1687.885713149135
PINNED_X, PINNED_Y = 4.228407795489012, -0.011854299458256142
#: Where they were pinned.
PINNED_ON = {"numpy": "2.4.6", "pybullet": "3.2.7", "python": "3.11", "machine": "x86_64", "system": "Linux"}


def this_platform() -> dict[str, str]:
    return {
        "numpy": np.__version__,
        "pybullet": importlib.metadata.version("pybullet"),
        "python": f"{sys.version_info.major}.{sys.version_info.minor}",
        "machine": platform.machine(),
        "system": platform.system(),
    }


def _default_walk(**gait_kwargs) -> tuple[np.ndarray, dict]:
    """300 control steps of the defaults on seed 0: the actions (float32) and the last info."""
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    gait = BalancedGait(env, **gait_kwargs)
    obs, info = env.reset(seed=0)
    state, start, actions = None, np.array([True]), []
    for _ in range(300):
        action, state = gait.predict(obs, state, episode_start=start)
        start = np.array([False])
        actions.append(action)
        obs, _, terminated, _, info = env.step(action)
        assert not terminated
    env.close()
    return np.array(actions), info


def test_default_actions_over_300_control_steps_agree_within_a_tolerance():
    """On any platform: the walk ends within 1 cm of the pinned place and the actions' sums agree to 0.1%.
    Measured: the slippery gains instead of the defaults end 1.8 m short; the placement gains c_d or c_v, or the
    torso gain k_torso, 5% higher end 6-15 cm short (and 1.6-4.4 cm aside), k_torso's sum 1.4% off."""
    a, info = _default_walk()
    assert float(a.astype(np.float64).sum()) == pytest.approx(PINNED_SUM, rel=1e-3)
    assert float(np.abs(a.astype(np.float64)).sum()) == pytest.approx(PINNED_ABS_SUM, rel=1e-3)
    assert info["x_position"] == pytest.approx(PINNED_X, abs=0.01)
    assert info["y_position"] == pytest.approx(PINNED_Y, abs=0.01)


@pytest.mark.skipif(this_platform() != PINNED_ON, reason=f"bit for bit only on {PINNED_ON}")
def test_default_actions_over_300_control_steps_are_pinned_bit_for_bit():
    a, info = _default_walk()
    # The figures first (they say how far it drifted), then the bits.
    assert float(a.astype(np.float64).sum()) == pytest.approx(PINNED_SUM, abs=1e-9)
    assert float(np.abs(a.astype(np.float64)).sum()) == pytest.approx(PINNED_ABS_SUM, abs=1e-9)
    assert info["x_position"] == pytest.approx(PINNED_X, abs=1e-9)
    assert info["y_position"] == pytest.approx(PINNED_Y, abs=1e-9)
    assert hashlib.sha256(a.tobytes()).hexdigest() == PINNED_SHA256


def test_its_forward_kinematics_come_from_the_body_and_match_pybullet():
    from baselines.kinematics import rotation

    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs()).unwrapped
    gait = BalancedGait(env)
    # The chain the controller was tuned with, now read from the asset.
    assert gait.chain.hip[0].tolist() == [0.0, -0.1, -0.27] and gait.chain.knee[1].tolist() == [0.0, -0.01, -0.383]
    assert gait.chain.ankle.tolist() == [0.0, 0.0, -0.33] and gait.chain.torso_com.tolist() == [-0.0025, 0.0, 0.0347]
    obs, _ = env.reset(seed=3)
    for _ in range(90):  # mid-walk: bent joints, a tilted torso
        obs, *_ = env.step(gait.predict(obs)[0])
    gait.reset()
    c, b = env._sim.client, env.body.body_id
    com, orn = c.getBasePositionAndOrientation(b)
    roll, pitch, yaw = c.getEulerFromQuaternion(orn)
    q = dict(zip(env.joint_names, env.body.read().joint_positions))
    for side, name in enumerate(("right", "left")):
        ankle = np.asarray(com) + gait.chain.ankle_from_com(rotation(roll, pitch, yaw), q, side)
        joint = env.body.joint_ids[env.joint_names.index(f"{name}_ankle_y")]
        truth = np.asarray(c.getLinkState(b, joint, computeForwardKinematics=True)[4])
        # Within 1 cm: the chain leaves out the asset's waist and pelvis rotations (0.004 rad each, 7 mm here).
        assert np.linalg.norm(ankle - truth) < 1e-2
    env.close()
