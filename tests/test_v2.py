"""HumanoidWalk-v2: v1's body with pd servos, the tuned gains and the walking task; the checkers pass."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import humanoid_walk_env
from humanoid_walk_env.pd_servos import TUNED_KP, joint_gains
from humanoid_walk_env.tasks import WalkingTask


@pytest.mark.parametrize("env_id", ["HumanoidWalk-v2", "HumanoidWalkSlippery-v2"])
def test_v2_passes_both_checkers_and_has_its_defaults(env_id):
    env = gym.make(env_id)
    gym_check_env(env.unwrapped, skip_render_check=True)  # the human mode needs a display
    sb3_check_env(gym.make(env_id), warn=False)
    u = env.unwrapped
    assert (u.model, u.control, u.balance_assist, u.physics_rate_power) == ("humanoid17_v1", "pd", False, True)
    np.testing.assert_array_equal(u.pd_kp, joint_gains("pd_kp", TUNED_KP, u.joint_names))
    assert isinstance(u.task, WalkingTask) and u.task.fall_penalty == 100.0
    assert u.ground_friction == (0.1 if "Slippery" in env_id else 1.0)
    _, info = env.reset(seed=0)
    assert set(WalkingTask.term_names) <= set(info) and env.action_space.shape == (34,)
    env.close()


def test_latest_id_is_v2():
    assert humanoid_walk_env.LATEST_ENV_ID == "HumanoidWalk-v2" in humanoid_walk_env.ENV_IDS


def test_standing_pays_the_healthy_term_and_a_fall_ends_it_once():
    env = gym.make("HumanoidWalk-v2")
    u = env.unwrapped
    hold = np.zeros(34)
    hold[:17] = u.target_to_action(np.clip(np.zeros(17), u.joint_lower, u.joint_upper))
    env.reset(seed=0)
    for _ in range(100):  # the start pose held by the servos: it stands, earns ~1 a step and spends ~nothing
        _, reward, terminated, _, info = env.step(hold)
        assert not terminated and info["reward_fall"] == 0.0 and info["reward_healthy"] == 1.0
        assert reward == pytest.approx(1.0 + info["reward_tracking"] - info["reward_energy"])
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    charges = []
    while True:  # random actions: it falls, the falling step is charged 100 and the episode ends there
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 34))
        charges.append(info["reward_fall"])
        if terminated or truncated:
            break
    assert terminated and charges[-1] == 100.0 and set(charges[:-1]) == {0.0}
    assert info["reward_healthy"] == 0.0 and reward < -90.0
    env.close()


def test_v2_takes_grouped_arguments_over_its_registered_ones():
    env = gym.make("HumanoidWalk-v2", task={"target_speed": 1.4, "fall_penalty": 50.0}, servos={"kp": 500.0})
    u = env.unwrapped
    assert u.task.target_speed == 1.4 and u.task.fall_penalty == 50.0 and u.task.healthy_reward == 1.0
    assert set(u.pd_kp.tolist()) == {500.0}
    env.close()
