"""The balance aid's account on real PyBullet: its torque and work in ``info``, m g h of the loaded
body, the reliance in the walking metrics, and changing the aid between episodes."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pybullet
import pytest
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_env import HumanoidWalkEnv
from humanoid_walk_env.wrappers import PostureActions
from humanoid_walk_sb3 import run_policy


class _HoldStartPose:
    """Holds the start pose: every joint's target at 0 rad (clipped into its range)."""

    def __init__(self, env: gym.Env) -> None:
        base = env.unwrapped
        self.action = base.target_to_action(np.clip(np.zeros(17), base.joint_lower, base.joint_upper))

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return np.tile(self.action, (len(observation), 1)).astype(np.float32), None


def _independent_torque(env: HumanoidWalkEnv, kp: float, kd: float, kp_yaw: float, kd_yaw: float) -> np.ndarray:
    """The aid's law computed here from PyBullet's own rotation matrix, not through BalanceAssist."""
    body = env.body.body_id
    _, orn = env.body.client.getBasePositionAndOrientation(body)
    _, w = env.body.client.getBaseVelocity(body)
    up = np.asarray(pybullet.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 2]
    tilt = np.cross(up, [0.0, 0.0, 1.0])
    yaw = pybullet.getEulerFromQuaternion(orn)[2]
    return np.array([kp * tilt[0] - kd * w[0], kp * tilt[1] - kd * w[1], -kp_yaw * yaw - kd_yaw * w[2]])


def test_info_torque_is_the_torque_the_aid_law_gives():
    # One physics step per control step: the state after step k is the state the aid saw at step k+1.
    env = HumanoidWalkEnv(balance_assist=True, assist_kp=900.0, assist_kd=60.0, frame_skip=1)
    env.reset(seed=1)
    rng = np.random.default_rng(0)
    compared = 0
    for _ in range(120):
        expected = _independent_torque(env, 900.0, 60.0, 300.0, 30.0)
        _, _, terminated, _, info = env.step(rng.uniform(-0.3, 0.3, 17).astype(np.float32))
        np.testing.assert_allclose(info["assist_torque"], expected, rtol=1e-6, atol=1e-6)
        assert info["assist_kp"] == 900.0
        compared += abs(expected[1]) > 1.0
        if terminated:
            break
    env.close()
    assert compared > 10  # the aid actually pushed in this test, not only near zero


def test_info_torque_and_power_are_means_over_the_physics_steps():
    """A substep hook computes the aid's law before each of the 4 physics steps (the state it acts on):
    ``info`` holds the means of its torque, of tau . omega and of the positive part (the test used to check
    only the torque's length and that positive >= mean)."""
    from humanoid_walk_env.substeps import SubstepHook

    class Recorder(SubstepHook):
        def __init__(self) -> None:
            self.rows: list[tuple[np.ndarray, float]] = []

        def before_substep(self, env, k: int) -> None:
            tau = _independent_torque(env, 900.0, 60.0, 300.0, 30.0)
            _, w = env.body.client.getBaseVelocity(env.body.body_id)
            self.rows.append((tau, float(np.dot(tau, w))))

    recorder = Recorder()
    env = HumanoidWalkEnv(balance_assist=True, assist_kp=900.0, assist_kd=60.0, frame_skip=4, substep_hooks=[recorder])
    env.reset(seed=1)
    rng = np.random.default_rng(0)
    spread = 0.0
    for _ in range(60):
        recorder.rows.clear()
        _, _, terminated, _, info = env.step(rng.uniform(-0.3, 0.3, 17).astype(np.float32))
        assert len(recorder.rows) == 4
        torques = np.array([t for t, _ in recorder.rows])
        powers = np.array([p for _, p in recorder.rows])
        np.testing.assert_allclose(info["assist_torque"], torques.mean(axis=0), rtol=1e-6, atol=1e-6)
        assert info["assist_power"] == pytest.approx(powers.mean(), rel=1e-6, abs=1e-6)
        assert info["assist_positive_power"] == pytest.approx(np.maximum(powers, 0.0).mean(), rel=1e-6, abs=1e-6)
        spread = max(spread, float(np.ptp(torques[:, 1])))
        if terminated:
            break
    assert spread > 1.0  # the torque changed within a control step: a mean, not one sample
    env.close()


def test_aid_work_is_never_positive_for_a_body_standing_still():
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    metrics = run_policy(_HoldStartPose(env), env, 600, seed=0)
    summary = metrics.summary()
    assert summary.falls == 0 and abs(summary.walked_distance) < 0.2  # it stood
    assert summary.assist_negative_work < 0.0  # the damping braked the start's sway
    assert summary.assist_positive_work + summary.assist_negative_work <= 0.0
    assert summary.assist_reliance > 0.0
    env.close()


def test_reliance_is_zero_without_the_aid():
    env = gym.make("HumanoidWalk-v0")
    metrics = run_policy(_HoldStartPose(env), env, 200, seed=0)
    summary = metrics.summary()
    assert summary.assist_torque == 0.0 and summary.assist_reliance == 0.0
    assert summary.assist_positive_work == summary.assist_negative_work == 0.0
    assert summary.assist_kp == 0.0
    assert summary.cost_of_transport_with_assist == summary.cost_of_transport or math.isnan(summary.cost_of_transport)
    for episode in metrics.episodes:
        assert episode.assist_reliance == 0.0
    env.close()


def test_toppling_stiffness_comes_from_the_loaded_body():
    env = HumanoidWalkEnv()
    c, b = env.body.client, env.body.body_id
    # Independently: the link frames' centres of mass from computeForwardKinematics, weighted by mass.
    masses = [c.getDynamicsInfo(b, j)[0] for j in range(-1, c.getNumJoints(b))]
    heights = [c.getBasePositionAndOrientation(b)[0][2]] + [
        c.getLinkState(b, j, computeForwardKinematics=True)[0][2] for j in range(c.getNumJoints(b))
    ]
    h = float(np.dot(masses, heights) / np.sum(masses))
    assert env.com_height == pytest.approx(h)
    assert env.toppling_stiffness == pytest.approx(np.sum(masses) * 9.81 * h)
    assert 300.0 < env.toppling_stiffness < 420.0  # findings.md: 40.8 kg at 0.89 m, 358 N m
    light = HumanoidWalkEnv(model="humanoid17_noankle")
    assert light.toppling_stiffness != env.toppling_stiffness
    env.close()
    light.close()


def test_posture_wrapper_passes_the_mean_aid_over_its_repeat():
    env = PostureActions(gym.make("HumanoidWalk-v0", balance_assist=True), decision_interval=5)
    env.reset(seed=0)
    _, _, _, _, info = env.step(1)
    assert info["control_steps"] == 5
    assert info["assist_tilt_torque"] >= math.hypot(*info["assist_torque"][:2]) - 1e-9
    env.close()


def test_set_assist_changes_the_aid_through_wrappers_and_vec_envs():
    env = PostureActions(gym.make("HumanoidWalk-v0", balance_assist=True), decision_interval=5)
    env.get_wrapper_attr("set_assist")(600.0)
    assert env.unwrapped.assist_kp == 600.0 and env.unwrapped.assist_kd == 60.0
    env.reset(seed=0)
    _, _, _, _, info = env.step(0)
    assert info["assist_kp"] == 600.0
    env.close()
    venv = SubprocVecEnv([lambda: gym.make("humanoid_walk_env:HumanoidWalk-v0", balance_assist=True)] * 2)
    venv.env_method("set_assist", 400.0, 20.0)
    assert venv.get_attr("assist_kp") == [400.0, 400.0] and venv.get_attr("assist_kd") == [20.0, 20.0]
    venv.close()


def test_kp_zero_switches_the_whole_aid_off_and_keeps_physics_rate_stepping():
    env = HumanoidWalkEnv(balance_assist=True)
    env.set_assist(0.0, 0.0)
    assert env._sim.manual_substeps  # the hook still runs each physics step, so kp can rise again
    env.reset(seed=0)
    terminated, steps = False, 0
    while not terminated and steps < 300:
        _, _, terminated, _, info = env.step(np.zeros(17, dtype=np.float32))
        assert info["assist_torque"] == (0.0, 0.0, 0.0) and info["assist_power"] == 0.0
        steps += 1
    assert terminated  # with no aid at all the body falls, as the unaided env's does within ~1 s
    env.reset(seed=0)
    env.set_assist(1500.0)
    _, _, _, _, info = env.step(np.zeros(17, dtype=np.float32))
    assert info["assist_kp"] == 1500.0 and info["assist_torque"] != (0.0, 0.0, 0.0)
    env.close()


@pytest.mark.parametrize(
    ("args", "name"),
    [((-1.0,), "assist_kp"), ((math.nan,), "assist_kp"), ((100.0, -1.0), "assist_kd"), (("x",), "assist_kp"),
     ((100.0, math.inf), "assist_kd")],
)  # fmt: skip
def test_set_assist_rejects_bad_gains_naming_them(args, name):
    env = HumanoidWalkEnv(balance_assist=True)
    with pytest.raises(ValueError, match=name):
        env.set_assist(*args)
    assert env.assist_kp == 1500.0  # nothing changed
    env.close()


def test_set_assist_on_an_env_built_without_the_aid():
    env = HumanoidWalkEnv()
    env.set_assist(0.0)  # no aid to begin with: allowed, changes nothing
    with pytest.raises(ValueError, match="balance_assist"):
        env.set_assist(100.0)
    env.close()
    venv = DummyVecEnv([lambda: gym.make("HumanoidWalk-v0")])
    assert venv.get_attr("assist_kp") == [0.0]
    venv.close()


def test_a_pickled_env_keeps_the_aid_it_was_set_to():
    import pickle

    env = HumanoidWalkEnv(balance_assist=True)
    env.set_assist(500.0, 40.0)
    env.reset(seed=2)
    for _ in range(5):
        env.step(np.zeros(17, dtype=np.float32))
    copy = pickle.loads(pickle.dumps(env))
    assert copy.assist_kp == 500.0 and copy.assist_kd == 40.0
    _, _, _, _, a = env.step(np.zeros(17, dtype=np.float32))
    _, _, _, _, b = copy.step(np.zeros(17, dtype=np.float32))
    assert a["assist_torque"] == b["assist_torque"] and a["x_position"] == b["x_position"]
    copy.set_assist(0.0)
    _, _, _, _, b = copy.step(np.zeros(17, dtype=np.float32))
    assert b["assist_torque"] == (0.0, 0.0, 0.0)  # the copy's own hook follows its set_assist
    env.close()
    copy.close()


def test_the_constructor_builds_the_aid_set_assist_sets():
    # A weaned agent's level, replayed from its config (enjoy): the same aid as set_assist gave in training.
    built = HumanoidWalkEnv(balance_assist=True, assist_kp=400.0, assist_kd=40.0, assist_kp_yaw=80.0, assist_kd_yaw=8.0)
    set_ = HumanoidWalkEnv(balance_assist=True)
    set_.set_assist(400.0, 40.0)
    for env in (built, set_):
        env.reset(seed=3)
    for _ in range(20):
        a = built.step(np.zeros(17, dtype=np.float32))[4]
        b = set_.step(np.zeros(17, dtype=np.float32))[4]
        assert a["assist_torque"] == b["assist_torque"]
    with pytest.raises(ValueError, match="kp_yaw"):
        HumanoidWalkEnv(balance_assist=True, assist_kp_yaw=-1.0)
    built.close()
    set_.close()
