"""Env versions: v0 stays frozen (its numbers pinned), v1's body is what its asset says, and every
control mode is deterministic even after another episode ran (real PyBullet)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import HandCodedGait
from humanoid_walk_env.walk_env import CONTROL_MODES


def test_v0_hand_coded_gait_distance_is_pinned():
    # Measured on main before v1 existed: 22.2334 m in 1,000 control steps at kp 1500, seed 0.
    # If this moves, v0 changed: make the change a new version instead.
    env = gym.make("HumanoidWalk-v0", balance_assist=True, assist_kp=1500.0, assist_kd=150.0)
    gait = HandCodedGait(env)
    obs, info = env.reset(seed=0)
    state = None
    for step in range(1000):
        action, state = gait.predict(obs, state, episode_start=np.array([step == 0]))
        obs, _, terminated, truncated, info = env.step(action)
        assert not terminated
    assert truncated
    assert info["x_position"] == pytest.approx(22.2334, abs=0.01)
    env.close()


def test_v1_body_has_hip_yaw_box_feet_adduction_and_its_mass_where_the_asset_puts_it():
    env = gym.make("HumanoidWalk-v1").unwrapped
    names = env.joint_names
    assert len(names) == 17
    assert "right_hip_z" in names and "left_hip_z" in names
    assert not any("shoulder2" in n for n in names)
    i = names.index("right_hip_x")
    assert math.degrees(env.joint_upper[i]) == pytest.approx(15.0)
    c, body = env._sim.client, env.body.body_id
    # The torso's centre of mass is the three geoms' (0.035 m above its origin), not uwaist's (-0.12).
    mass, _, inertia, local_pos = c.getDynamicsInfo(body, -1)[:4]
    assert local_pos[2] == pytest.approx(0.0347, abs=1e-3)
    assert inertia[2] == pytest.approx(0.0413, abs=1e-3)  # the <inertial>'s, not PyBullet's 0.13
    # A box foot 0.25 m long with the ankle over its rear third.
    low, high = c.getAABB(body, env.body.right_foot)
    assert high[0] - low[0] == pytest.approx(0.25, abs=0.01)
    assert high[1] - low[1] == pytest.approx(0.09, abs=0.01)
    ankle_x = c.getLinkState(body, env.body.right_foot)[4][0]
    assert (ankle_x - low[0]) / (high[0] - low[0]) == pytest.approx(1 / 3, abs=0.02)
    assert env.total_mass == pytest.approx(40.8, abs=0.1)
    env.close()


@pytest.mark.parametrize("env_id", ["HumanoidWalk-v0", "HumanoidWalk-v1"])
@pytest.mark.parametrize("control", CONTROL_MODES)
def test_same_seed_and_actions_are_bit_identical_after_another_episode(env_id, control):
    # One physics step per control step makes the episode long enough to reach foot contacts,
    # where stale contact manifolds used to leak from one episode into the next (torque mode).
    env = gym.make(env_id, control=control, frame_skip=1).unwrapped
    rng = np.random.default_rng(1)
    actions = rng.uniform(-0.05, 0.05, (300, env.action_space.shape[0])).astype(np.float32)

    def run(seed, acts):
        out = [env.reset(seed=seed)[0]]
        for a in acts:
            obs, _, terminated, _, _ = env.step(a)
            out.append(obs)
            if terminated:
                break
        return np.array(out)

    first = run(0, actions)
    for other in range(4):  # episodes of another seed and wild actions in between
        run(other + 3, rng.uniform(-1, 1, (300, env.action_space.shape[0])).astype(np.float32))
        again = run(0, actions)
        assert again.shape == first.shape
        np.testing.assert_array_equal(again, first)
    env.close()


def test_v1_position_motors_are_capped_at_the_torque_limits_with_or_without_the_aid():
    """The effective cap, by its effect: the same saturating actions move the joints alike on every stepping
    path, one call per control step (no aid, ``physics_rate_contacts=False``) or one per physics step (the
    default, or the aid, here of zero gains). The nominal force list was the same on all paths while the
    one-call path applied frame_skip times it."""
    zero_aid = dict(balance_assist=True, assist_kp=0.0, assist_kd=0.0, assist_kp_yaw=0.0, assist_kd_yaw=0.0)

    def joint_angles(**kwargs) -> np.ndarray:
        env = gym.make("HumanoidWalk-v1", **kwargs)
        env.reset(seed=3)
        rows = []
        for k in range(12):
            env.step(np.where((np.arange(17) + k // 3) % 2 == 0, 1.0, -1.0).astype(np.float32))  # saturating
            rows.append(env.unwrapped.joint_positions())
        env.close()
        return np.array(rows)

    physics_rate = joint_angles()
    np.testing.assert_array_equal(joint_angles(physics_rate_contacts=False), physics_rate)
    np.testing.assert_array_equal(joint_angles(physics_rate_contacts=False, **zero_aid), physics_rate)


def test_v1_passes_both_checkers_in_pd_control():
    from gymnasium.utils.env_checker import check_env as gym_check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make("HumanoidWalk-v1", control="pd")
    assert env.action_space.shape == (34,)
    assert env.unwrapped.action_names[17] == "abdomen_y_offset"
    gym_check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(gym.make("HumanoidWalk-v1", control="pd"), warn=False)
    env.close()


@pytest.mark.parametrize(
    "kwargs, argument",
    [
        ({"pd_kp": -1.0}, "pd_kp"),
        ({"pd_kd": float("nan")}, "pd_kd"),
        ({"pd_kp": [100.0] * 3}, "pd_kp"),
        ({"pd_kd": {"hip": 10.0}}, "pd_kd"),  # no key matches the knee
        ({"pd_kp": "stiff"}, "pd_kp"),
        ({"pd_kp": {"": True}}, "pd_kp"),
    ],
)
def test_bad_pd_gains_raise_naming_the_argument(kwargs, argument):
    with pytest.raises(ValueError, match=argument):
        gym.make("HumanoidWalk-v1", control="pd", **kwargs)


def test_stiff_pd_servos_hold_the_pose_without_chatter_and_offsets_add_torque():
    # Explicit PD at 240 Hz chatters from kd ~10 on the ankles (findings); these servos are bounded
    # by the explicit PD torque but solved implicitly, so even kp 3000 / kd 300 holds still.
    env = gym.make("HumanoidWalk-v1", control="pd", pd_kp=3000.0, pd_kd=300.0).unwrapped
    n = env.body.n_joints
    env.reset(seed=0)
    action = np.zeros(2 * n, dtype=np.float32)
    action[:n] = env.target_to_action(env.joint_positions())
    for _ in range(120):  # 2 s, no aid: box feet and stiff joints stand
        obs, _, terminated, _, info = env.step(action)
        assert not terminated
    assert np.abs(env._state.joint_velocities).max() < 1.0
    assert info["mechanical_power"] < 50.0
    abdomen = env.joint_names.index("abdomen_y")
    before = env.joint_positions()[abdomen]
    action[n + abdomen] = 0.5  # +75 N m beside the servo bends the waist forward
    for _ in range(30):
        env.step(action)
    assert env.joint_positions()[abdomen] - before > 0.02
    env.close()


def test_a_pd_servo_without_damping_is_a_spring_not_a_deadbeat_servo():
    """kd < kp * dt (here kd = 0): the joint must swing as the undamped spring kp asks. Bullet's motor aimed
    at the target within one physics step (gain 1) settled it at the target within a swing: a hidden damper."""
    import pybullet
    import pybullet_data
    from pybullet_utils.bullet_client import BulletClient

    from humanoid_walk_env.pd_servos import PDServos

    client = BulletClient(connection_mode=pybullet.DIRECT)
    client.setAdditionalSearchPath(pybullet_data.getDataPath())
    body = client.loadURDF("cartpole.urdf", useFixedBase=True)  # joint 1: the pole's hinge, I about 0.033
    client.setGravity(0, 0, 0)
    dt = 1 / 240
    client.setTimeStep(dt)
    for joint in range(client.getNumJoints(body)):
        client.setJointMotorControl2(body, joint, pybullet.VELOCITY_CONTROL, force=0)

    def swing(kd: float) -> np.ndarray:
        client.resetJointState(body, 1, 0.0, 0.0)
        servos = PDServos(client, body, [1], np.array([300.0]), np.array([kd]), np.array([1e4]), dt)
        servos.command(np.array([0.5]), np.array([0.0]))
        angles = []
        for _ in range(240):
            servos.apply()
            client.stepSimulation()
            angles.append(client.getJointState(body, 1)[0])
        return np.array(angles)

    spring = swing(0.0)
    # Undamped (but for Bullet's own link damping): it still swings about +-0.3 rad or more around the target
    # in the second half-second.
    assert spring[120:].max() > 0.8 and spring[120:].min() < 0.2
    damped = swing(30.0)  # kd >= kp * dt: the motor path, a damped servo that settles
    assert np.ptp(damped[120:]) < 0.05 and abs(damped[-1] - 0.5) < 0.05
    client.disconnect()


def test_v1_aided_torque_is_sent_once_per_physics_step():
    """An aid of zero gains must leave a v1 torque episode as it is unaided: v0's aided torque path sends
    the command twice on each control step's first physics step (Bullet adds them up), v1's must not."""

    def run(**aid) -> np.ndarray:
        env = gym.make("HumanoidWalk-v1", control="torque", **aid)
        env.reset(seed=3)
        rng = np.random.default_rng(0)
        for _ in range(20):
            obs, *_ = env.step(rng.uniform(-0.3, 0.3, env.action_space.shape))
        env.close()
        return obs

    zero_aid = dict(balance_assist=True, assist_kp=0.0, assist_kd=0.0, assist_kp_yaw=0.0, assist_kd_yaw=0.0)
    np.testing.assert_array_equal(run(**zero_aid), run())
