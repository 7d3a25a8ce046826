"""HumanoidWalkEnv on real PyBullet: API checks, physics behaviour, rendering, bad input, resources."""

from __future__ import annotations

import gc
import os

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import SubprocVecEnv

import humanoid_walk_env
from humanoid_walk_env import ENV_IDS, HumanoidWalkEnv


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_and_sb3_checkers_pass(env_id):
    env = gym.make(env_id)
    gym_check_env(env.unwrapped, skip_render_check=True)  # the human mode needs a display
    sb3_check_env(gym.make(env_id), warn=False)
    env.close()


def test_registered_ids_are_reachable_by_module_prefix():
    env = gym.make("humanoid_walk_env:HumanoidWalkSlippery-v0")
    assert env.spec.max_episode_steps == humanoid_walk_env.MAX_EPISODE_STEPS
    assert env.unwrapped.ground_friction == humanoid_walk_env.LOW_FRICTION
    assert gym.make("HumanoidWalk-v0").unwrapped.ground_friction == humanoid_walk_env.HIGH_FRICTION
    env.close()


def test_subprocess_workers_make_the_env_without_a_prior_import():
    vec = make_vec_env("humanoid_walk_env:HumanoidWalk-v0", n_envs=2, vec_env_cls=SubprocVecEnv, seed=3)
    obs = vec.reset()
    assert obs.shape == (2, 48)
    obs, rewards, dones, infos = vec.step(np.zeros((2, 17), dtype=np.float32))
    assert np.all(np.isfinite(obs)) and "x_position" in infos[0]
    vec.close()


def test_seventeen_hinges_with_ankles_and_named_indices():
    env = HumanoidWalkEnv()
    assert len(env.joint_names) == 17 and env.action_space.shape == (17,)
    for name in ("right_hip_y", "right_knee", "right_ankle_y", "left_hip_y", "left_knee", "left_ankle_y"):
        assert name in env.joint_names
    assert len(env.observation_names) == env.observation_space.shape[0] == 48
    assert len(set(env.observation_names)) == 48
    assert env.observation_names[0] == "torso_z"
    assert env.observation_names[-4:] == ("left_foot_contact", "right_foot_contact", "head_forward", "head_lateral")
    np.testing.assert_allclose(env.target_to_action(env.action_to_target(np.linspace(-1, 1, 17))),
                               np.linspace(-1, 1, 17))  # fmt: skip
    env.close()


@pytest.mark.parametrize(
    ("model", "n_joints", "has_ankle"), [("humanoid21", 21, True), ("humanoid17_noankle", 17, False)]
)
def test_other_models_load_from_pybullet_data(model, n_joints, has_ankle):
    env = HumanoidWalkEnv(model=model)
    obs, _ = env.reset(seed=0)
    assert env.action_space.shape == (n_joints,) and obs.shape == (10 + 2 * n_joints + 4,)
    assert ("right_ankle_y" in env.joint_names) == has_ankle
    # The floor of humanoid.xml is removed: the only ground is the env's own plane.
    assert env._sim.client.getNumBodies() == 2
    obs, *_ = env.step(np.zeros(n_joints, dtype=np.float32))
    assert np.all(np.isfinite(obs))
    env.close()


def _rollout(env, seed, n=60):
    rng = np.random.default_rng(123)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(n):
        obs, *_ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        out.append(obs)
    return np.stack(out)


def test_same_seed_and_actions_give_bit_identical_observations():
    env = HumanoidWalkEnv()
    first = _rollout(env, seed=7)
    _rollout(env, seed=99)  # a different episode in between must leave no trace
    again = _rollout(env, seed=7)
    other = HumanoidWalkEnv()
    fresh = _rollout(other, seed=7)
    assert np.array_equal(first, again) and np.array_equal(first, fresh)
    assert not np.array_equal(first, _rollout(env, seed=8))
    env.close()
    other.close()


def test_two_envs_in_one_process_are_independent():
    a, b = HumanoidWalkEnv(), HumanoidWalkEnv()
    alone = _rollout(HumanoidWalkEnv(), seed=1)
    a.reset(seed=1)
    b.reset(seed=2)
    rng = np.random.default_rng(123)
    trace = [a.reset(seed=1)[0]]
    for _ in range(60):
        trace.append(a.step(rng.uniform(-1, 1, 17).astype(np.float32))[0])
        b.step(np.ones(17, dtype=np.float32))  # b moves hard in between every step of a
    assert np.array_equal(np.stack(trace), alone)
    b.close()
    # Closing one env leaves the other working.
    assert np.all(np.isfinite(a.step(np.zeros(17, dtype=np.float32))[0]))
    a.close()


def _slide_distance(friction: float) -> float:
    """Push the aided, passive humanoid forward for 1 s and return how far its torso travels."""
    env = HumanoidWalkEnv(ground_friction=friction, balance_assist=True, reset_noise_scale=0.0)
    env.reset(seed=0)
    hold = np.zeros(17, dtype=np.float32)
    for _ in range(30):  # settle on the ground
        env.step(hold)
    x0 = env._state.position[0]
    c, body = env._sim.client, env.body.body_id
    for _ in range(60):
        c.applyExternalForce(body, -1, (300.0, 0.0, 0.0), (0.0, 0.0, 0.0), c.LINK_FRAME)
        env.step(hold)
    x1 = env._state.position[0]
    env.close()
    return x1 - x0


def test_low_friction_ground_lets_a_pushed_body_slide_further():
    high, low = _slide_distance(humanoid_walk_env.HIGH_FRICTION), _slide_distance(humanoid_walk_env.LOW_FRICTION)
    assert low > 2.0 * high and low > 0.3


def test_zero_action_falls_and_terminates_without_the_aid():
    env = gym.make("HumanoidWalk-v0")
    env.reset(seed=0)
    for step in range(1000):  # noqa: B007  (the step count is asserted on)
        obs, reward, terminated, truncated, info = env.step(np.zeros(17, dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and not truncated and step < 400
    assert info["torso_z"] < 0.8 and not info["physics_error"]
    env.close()


def test_balance_aid_keeps_the_passive_body_standing_for_an_episode():
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    env.reset(seed=0)
    hold = env.unwrapped.target_to_action(np.clip(np.zeros(17), env.unwrapped.joint_lower, env.unwrapped.joint_upper))
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(hold.astype(np.float32))
        if terminated or truncated:
            break
    assert truncated and not terminated and info["torso_z"] > 1.0
    env.close()


@pytest.mark.parametrize("env_id", ["HumanoidWalk-v0", "HumanoidWalk-v1"])
def test_a_fall_penalty_is_paid_once_on_the_fall_and_its_default_changes_nothing(env_id):
    """Random actions, no aid: the body falls within a second. With fall_penalty=100 the falling step's
    reward is 100 lower and nothing else moves; the default (0) gives the rewards as before, bit for bit."""

    def episode(**kwargs):
        env = gym.make(env_id, **kwargs)
        env.reset(seed=0)
        rng = np.random.default_rng(0)
        rows = []
        while True:
            obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
            rows.append((obs, reward, info["fall_penalty"]))
            if terminated or truncated:
                break
        env.close()
        return rows, terminated

    plain, fell = episode()
    penalised, _ = episode(fall_penalty=100.0)
    assert fell and len(plain) == len(penalised)
    for (o1, r1, p1), (o2, r2, p2) in zip(plain[:-1], penalised[:-1]):
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2 and p1 == p2 == 0.0
    assert penalised[-1][2] == 100.0 and plain[-1][2] == 0.0
    assert penalised[-1][1] == pytest.approx(plain[-1][1] - 100.0)
    with pytest.raises(ValueError, match="fall_penalty"):
        gym.make(env_id, fall_penalty=-1.0)


def test_info_carries_every_reward_term_and_reward_is_their_sum():
    env = HumanoidWalkEnv(ctrl_cost_weight=0.1, healthy_reward=2.0)
    _, info = env.reset(seed=0)
    keys = {"x_position", "y_position", "x_velocity", "torso_z", "forward_reward", "ctrl_cost", "healthy_reward",
            "left_foot_contact", "right_foot_contact", "mechanical_power", "physics_error"}  # fmt: skip
    assert keys <= set(info)
    action = np.full(17, 0.5, dtype=np.float32)
    _, reward, _, _, info = env.step(action)
    assert keys <= set(info)
    assert info["ctrl_cost"] == pytest.approx(0.1 * 17 * 0.25)
    assert info["healthy_reward"] == 2.0
    assert reward == pytest.approx(info["forward_reward"] - info["ctrl_cost"] + info["healthy_reward"])
    assert info["forward_reward"] == pytest.approx(info["x_velocity"])
    assert info["mechanical_power"] > 0.0
    env.close()


def test_torque_control_moves_the_joints():
    env = HumanoidWalkEnv(control="torque", balance_assist=True)
    env.reset(seed=0)
    knee = env.joint_names.index("right_knee")
    action = np.zeros(17, dtype=np.float32)
    action[knee] = -1.0  # full flexion torque
    q0 = env.joint_positions()[knee]
    for _ in range(10):
        env.step(action)
    assert env.joint_positions()[knee] < q0 - 0.3
    env.close()


def test_position_control_tracks_a_target():
    env = HumanoidWalkEnv(balance_assist=True)
    env.reset(seed=0)
    knee = env.joint_names.index("left_knee")
    target = env.action_to_target(np.zeros(17))
    target[knee] = -1.0
    action = env.target_to_action(target).astype(np.float32)
    for _ in range(60):
        env.step(action)
    assert env.joint_positions()[knee] == pytest.approx(-1.0, abs=0.15)
    env.close()


def test_rgb_array_frames_and_render_fps():
    env = gym.make("HumanoidWalk-v0", render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8 and frame.std() > 0
    assert env.metadata["render_fps"] == 60
    assert gym.make("HumanoidWalk-v0", frame_skip=8).metadata["render_fps"] == 30
    env.close()


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"ground_friction": -0.1}, "ground_friction"),
        ({"ground_friction": float("nan")}, "ground_friction"),
        ({"foot_friction": -1}, "foot_friction"),
        ({"model": "robot"}, "model"),
        ({"control": "velocity"}, "control"),
        ({"frame_skip": 0}, "frame_skip"),
        ({"frame_skip": 2.5}, "frame_skip"),
        ({"physics_hz": 0}, "physics_hz"),
        ({"healthy_z_range": (1.0, 1.0)}, "healthy_z_range"),
        ({"healthy_z_range": (2.0, 0.5)}, "healthy_z_range"),
        ({"healthy_z_range": 3}, "healthy_z_range"),
        ({"reset_noise_scale": -1}, "reset_noise_scale"),
        ({"ctrl_cost_weight": -1}, "ctrl_cost_weight"),
        ({"render_mode": "ascii"}, "render_mode"),
        ({"width": 0}, "width"),
        ({"assist_kp": -5.0, "balance_assist": True}, "kp"),
    ],
)
def test_bad_constructor_arguments_name_themselves(kwargs, argument):
    with pytest.raises(ValueError, match=argument):
        HumanoidWalkEnv(**kwargs)


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")  # the 1e308 case, on purpose
def test_bad_actions_raise_and_out_of_range_actions_are_clipped():
    env = HumanoidWalkEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(5, dtype=np.float32))
    bad = np.zeros(17, dtype=np.float32)
    bad[3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)
    bad[3] = np.inf
    with pytest.raises(ValueError, match="finite"):
        env.step(bad)
    assert np.array_equal(_rollout_with(env, np.full(17, 1e308)), _rollout_with(env, np.ones(17)))
    first = _rollout_with(env, np.full(17, 5.0, dtype=np.float32))
    second = _rollout_with(env, np.ones(17, dtype=np.float32))
    assert np.array_equal(first, second)
    env.close()


def _rollout_with(env, action, n=10):
    env.reset(seed=4)
    return np.stack([env.step(action)[0] for _ in range(n)])


def _blow_up_by_speed(env):
    env._sim.client.resetBaseVelocity(env.body.body_id, (1e6, 0.0, 0.0), (0.0, 0.0, 0.0))


def _blow_up_by_nan(env):
    env._sim.client.resetBasePositionAndOrientation(env.body.body_id, (float("nan"), 0.0, 1.0), (0, 0, 0, 1))


@pytest.mark.parametrize("blow_up", [_blow_up_by_speed, _blow_up_by_nan])
def test_a_physics_blow_up_ends_the_episode_without_nans(blow_up):
    env = HumanoidWalkEnv()
    obs0, _ = env.reset(seed=0)
    blow_up(env)
    obs, reward, terminated, truncated, info = env.step(np.zeros(17, dtype=np.float32))
    assert terminated and info["physics_error"]
    assert np.all(np.isfinite(obs)) and np.isfinite(reward)
    # The episode starts over cleanly.
    obs, info = env.reset(seed=0)
    assert np.array_equal(obs, obs0) and not info["physics_error"]
    env.close()


def test_close_twice_and_many_make_close_cycles_do_not_grow_memory():
    def cycle(n):
        for _ in range(n):
            env = gym.make("HumanoidWalk-v0")
            env.reset(seed=0)
            env.step(env.action_space.sample())
            env.close()
            env.close()

    def rss_kib() -> int:
        # The resident set now (Linux), not ru_maxrss: a high-water mark set earlier in the process (another
        # test's envs) would hide any growth here.
        with open("/proc/self/status") as status:
            return next(int(line.split()[1]) for line in status if line.startswith("VmRSS:"))

    if not os.path.exists("/proc/self/status"):
        pytest.skip("needs /proc/self/status (Linux) for the resident set")
    cycle(20)  # warm up allocator caches
    gc.collect()
    before = rss_kib()
    cycle(200)
    gc.collect()
    # Measured: 0.3 MiB over 200 closed cycles; one env left open costs about 30 MiB (its client and body).
    assert rss_kib() - before < 20_000


def test_vec_env_step_rate_path_runs_with_monitor():
    vec = make_vec_env("HumanoidWalk-v0", n_envs=2, seed=0)
    vec.reset()
    for _ in range(5):
        vec.step(np.zeros((2, 17), dtype=np.float32))
    vec.close()


def test_first_observation_after_reset_does_not_remember_the_last_episode():
    """Contact points are cached from the last physics step: a reset must not report the previous
    episode's foot contacts (seen once in training: right_foot_contact 1.0 where a fresh env had 0.0)."""
    fresh = HumanoidWalkEnv(balance_assist=True).reset(seed=3)[0]
    env = HumanoidWalkEnv(balance_assist=True)
    rng = np.random.default_rng(0)
    for _ in range(15):
        obs, _ = env.reset(seed=3)
        assert np.array_equal(obs, fresh)
        for _ in range(int(rng.integers(5, 200))):
            *_, terminated, _, _ = env.step(rng.uniform(-1, 1, 17).astype(np.float32))
            if terminated:
                break
    env.close()
