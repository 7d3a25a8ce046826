"""The baselines on the real PyBullet env: the hand-coded gait walks, both baselines run under
``evaluate_policy``, and the gait drives ScaledControllerActions as a teacher."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

import humanoid_walk_env
from baselines import BalanceGains, HandCodedGait, RandomAgent, sb3
from humanoid_walk_env.wrappers import PostureActions, ScaledControllerActions


def walk(env: gym.Env, policy, n_steps: int = 1000, seed: int = 0) -> tuple[float, int]:
    obs, info = env.reset(seed=seed)
    state, start, steps = None, np.array([True]), 0
    while steps < n_steps:
        action, state = policy.predict(obs, state=state, episode_start=start)
        start = np.array([False])
        obs, _, terminated, truncated, info = env.step(action)
        steps += 1
        if terminated or truncated:
            break
    return info["x_position"], steps


def test_hand_coded_gait_walks_ten_metres_with_the_aid():
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    distance, steps = walk(env, HandCodedGait(env))
    env.close()
    assert steps == 1000
    assert distance >= 10.0


def test_gait_targets_follow_the_pattern_and_the_legs_are_half_a_cycle_apart():
    env = gym.make("HumanoidWalk-v0")
    gait = HandCodedGait(env)
    names = env.unwrapped.joint_names
    at = gait.targets_at(np.array([0.25, 0.75]))
    hip_r, knee_r, ankle_r = (names.index(f"right_{j}") for j in ("hip_y", "knee", "ankle_y"))
    # phi = pi/2: hip fully back, knee straight (stance), toe pushing.
    assert at[0, hip_r] == pytest.approx(-0.15 + 0.45)
    assert at[0, knee_r] == pytest.approx(-0.1)
    assert at[0, ankle_r] == pytest.approx(-0.1 - 0.3 + 0.2)
    left = [names.index(f"left_{j}") for j in ("hip_y", "knee", "ankle_y")]
    np.testing.assert_allclose(at[1, left], at[0, [hip_r, knee_r, ankle_r]])
    # The per-step proposals add up to nothing over a whole cycle: the pattern is periodic.
    total = sum(gait.propose(np.zeros(1), k / gait.cycle_steps) for k in range(gait.cycle_steps))
    np.testing.assert_allclose(total, 0.0, atol=1e-12)
    with pytest.raises(ValueError, match="cycle_steps"):
        HandCodedGait(env, cycle_steps=1)
    env.close()


def test_gait_keeps_one_cycle_counter_per_env_and_restarts_it_on_episode_start():
    env = gym.make("HumanoidWalk-v0")
    gait = HandCodedGait(env, cycle_steps=900)
    obs = np.zeros((3, env.observation_space.shape[0]), dtype=np.float32)
    actions, state = gait.predict(obs, episode_start=np.ones(3, dtype=bool))
    np.testing.assert_array_equal(state, [1, 1, 1])
    for _ in range(4):
        actions, state = gait.predict(obs, state=state, episode_start=np.zeros(3, dtype=bool))
    actions, state = gait.predict(obs, state=state, episode_start=np.array([False, True, False]))
    np.testing.assert_array_equal(state, [6, 1, 6])
    # Env 1 restarted: its action is the phase-0 command, the others are at phase 5/900.
    np.testing.assert_allclose(actions[1], env.unwrapped.target_to_action(gait.targets_at(0.0)), atol=1e-6)
    assert not np.allclose(actions[0], actions[1])
    single, single_state = gait.predict(obs[0])
    assert single.shape == env.action_space.shape and env.action_space.contains(single)
    env.close()


@pytest.mark.parametrize("feedback", [False, True])
def test_evaluate_policy_runs_the_gait_on_a_vec_env(feedback):
    venv = make_vec_env("HumanoidWalk-v0", n_envs=2, env_kwargs={"max_episode_steps": 120, "balance_assist": True})
    gait = HandCodedGait(venv, balance_feedback=feedback)
    mean, _ = evaluate_policy(gait, venv, n_eval_episodes=2)
    venv.close()
    assert mean > 0.0  # forward velocity summed over 120 steps


def test_evaluate_policy_runs_the_random_agent_on_box_and_discrete_actions():
    venv = make_vec_env("HumanoidWalk-v0", n_envs=2, env_kwargs={"max_episode_steps": 60})
    rewards, lengths = evaluate_policy(RandomAgent(venv, seed=0), venv, n_eval_episodes=2, return_episode_rewards=True)
    venv.close()
    assert len(rewards) == 2 and all(length <= 60 for length in lengths)
    env = PostureActions(gym.make("HumanoidWalk-v0", max_episode_steps=50))
    agent = RandomAgent(env, seed=1)
    actions = {int(agent.predict(np.zeros(env.observation_space.shape))[0]) for _ in range(50)}
    assert actions == set(range(5))
    mean, _ = evaluate_policy(agent, env, n_eval_episodes=1, warn=False)
    assert np.isfinite(mean)
    env.close()


def test_gait_as_teacher_drives_scaled_controller_actions_forward():
    env = gym.make("HumanoidWalk-v0", balance_assist=True)
    gait = HandCodedGait(env)
    wrapped = ScaledControllerActions(env, gait, initial_targets=gait.targets_at(0.0))
    wrapped.reset(seed=0)
    neutral = np.ones(6, dtype=np.int64)  # scale 1.0 everywhere: the gait itself
    for _ in range(300):
        _, _, terminated, truncated, info = wrapped.step(neutral)
        if terminated or truncated:
            break
    wrapped.close()
    assert not terminated
    assert info["x_position"] > 3.0


@pytest.mark.parametrize(
    ("algo", "overrides", "action_space"),
    [
        ("dqn", {"learning_starts": 60, "buffer_size": 500}, gym.spaces.Discrete(5)),
        ("ppo", {"n_steps": 64, "batch_size": 32, "n_epochs": 1}, gym.spaces.Box(-1.0, 1.0, (17,))),
    ],
)
def test_sb3_factory_builds_from_the_yaml_and_learns_a_few_steps(algo, overrides, action_space):
    entry = sb3.load_hyperparams(algo, "HumanoidWalkSlippery-v0")
    assert entry["env_kwargs"] == {"balance_assist": True}
    assert sb3.default_timesteps(algo) == int(entry["n_timesteps"])
    model = sb3.build_model(algo, "HumanoidWalkSlippery-v0", overrides=overrides, seed=0)
    assert model.env.action_space == action_space
    assert model.env.get_attr("ground_friction")[0] == pytest.approx(humanoid_walk_env.LOW_FRICTION)
    assert model.gamma == entry["gamma"]
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(70)
    assert model.num_timesteps >= 64
    assert any(not torch.equal(a, b) for a, b in zip(before, model.policy.parameters()))
    model.env.close()


def test_sb3_factory_refuses_unknown_names(tmp_path):
    with pytest.raises(ValueError, match="algo"):
        sb3.build_model("a2c")
    with pytest.raises(ValueError, match="env_id"):
        sb3.load_hyperparams("dqn", "CartPole-v1")
    bad = tmp_path / "bad.yml"
    bad.write_text("HumanoidWalk-v0:\n  normalize: true\n")
    with pytest.raises(ValueError, match="normalize"):
        sb3.load_hyperparams("dqn", "HumanoidWalk-v0", bad)
    with pytest.raises(ValueError, match="env_wrapper"):
        sb3.wrapper_class([{"humanoid_walk_env.wrappers.NoSuchWrapper": {}}])


def test_balance_feedback_moves_the_swing_hip_forward_and_the_stance_hip_against_the_lean():
    env = gym.make("HumanoidWalk-v0")
    names, obs_names = env.unwrapped.joint_names, env.unwrapped.observation_names
    gains = BalanceGains(c_d=0.5, c_v=0.2, k_torso=0.5, kd_torso=0.0)
    closed, open_loop = HandCodedGait(env, balance_feedback=True, gains=gains), HandCodedGait(env)
    obs = np.zeros(len(obs_names), dtype=np.float32)
    obs[obs_names.index("head_forward")] = 0.2  # the body is ahead of the feet
    obs[obs_names.index("torso_pitch")] = -0.1  # and leans back
    state = np.array([30])  # phase 0.5: the right leg swings (its knee bends), the left one stands
    to_rad = env.unwrapped.action_to_target
    change = to_rad(closed.predict(obs, state=state)[0]) - to_rad(open_loop.predict(obs, state=state)[0])
    assert change[names.index("right_hip_y")] == pytest.approx(-0.5 * 0.2, abs=1e-5)  # reach further forward
    assert change[names.index("left_hip_y")] == pytest.approx(0.5 * -0.1, abs=1e-5)  # flex to bring the torso up
    assert np.count_nonzero(np.abs(change) > 1e-6) == 2
    env.close()


@pytest.mark.parametrize("shape", [(47,), (2, 49), (2, 3, 48), ()])
def test_fixed_controllers_refuse_observations_of_another_shape(shape):
    env = gym.make("HumanoidWalk-v0")
    gait = HandCodedGait(env)
    with pytest.raises(ValueError, match=r"observation must have shape \(48,\) or \(n_envs, 48\)"):
        gait.predict(np.zeros(shape))
    env.close()
