"""The env as parts: a task (reward and termination), an arena (ground and perturbations), grouped arguments
that mean the same as the flat keywords of v0/v1."""

import gymnasium as gym
import numpy as np
import pytest

from humanoid_walk_env import HumanoidWalkEnv
from humanoid_walk_env.arenas import Arena
from humanoid_walk_env.tasks import ForwardTask, WalkingTask
from humanoid_walk_env.wrappers import WalkingReward


def _rollout(env, steps=60, seed=0):
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    rows = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-0.3, 0.3, env.action_space.shape))
        rows.append(np.append(obs, [reward, terminated, info["push_force"][1]]))
        if terminated:
            obs, _ = env.reset(seed=seed + 1)
    env.close()
    return np.concatenate(rows)


def test_grouped_arguments_mean_what_the_flat_keywords_mean():
    flat = dict(
        control="pd", ground_friction=0.5, pushes=[[0.1, 0.0, 100.0, 0.0, 0.1]], frame_skip=3,
        physics_rate_power=True, pd_kp=700.0, balance_assist=True, assist_kp=600.0, healthy_reward=1.0,
        fall_penalty=30.0,
    )  # fmt: skip
    grouped = dict(
        control="pd", arena=Arena(ground_friction=0.5, pushes=[[0.1, 0.0, 100.0, 0.0, 0.1]]),
        physics={"frame_skip": 3, "physics_rate_power": True}, servos={"kp": 700.0}, assist={"kp": 600.0},
        task=ForwardTask(healthy_reward=1.0, fall_penalty=30.0),
    )  # fmt: skip
    a = _rollout(gym.make("HumanoidWalk-v1", **flat))
    b = _rollout(gym.make("HumanoidWalk-v1", **{**grouped, "arena": {"pushes": [[0.1, 0.0, 100.0, 0.0, 0.1]]}},
                          ground_friction=0.5))
    c = _rollout(HumanoidWalkEnv(model="humanoid17_v1", **grouped))
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a, c)
    # A group wins over the flat keywords of the same settings, the id's registered ones included.
    assert gym.make("HumanoidWalkSlippery-v1", arena=Arena(ground_slope=2.0)).unwrapped.ground_friction == 1.0
    assert gym.make("HumanoidWalkSlippery-v1", arena={"ground_slope": 2.0}).unwrapped.ground_friction == 0.1
    env = gym.make("HumanoidWalk-v1", physics={"frame_skip": 2}, frame_skip=3).unwrapped
    assert env.dt == 2 / 240


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"ground_fricton": 0.5}, "unknown argument 'ground_fricton'"),
        ({"arena": {"ground_friction": -0.5}}, "ground_friction"),
        ({"arena": {"gravity": 1.0}}, "arena: unknown option"),
        ({"physics": {"frameskip": 2}}, "physics: unknown key"),
        ({"task": "running"}, "task must be one of"),
        ({"task": {"target_sped": 1.0}}, "unknown argument"),
        ({"task": "walking", "forward_reward_weight": 2.0}, "forward_reward_weight"),
        ({"task": {"target_speed": 0.0}}, "target_speed"),
        ({"arena": {"ground_slope": 45.0}}, "ground_slope"),
        ({"assist": {"kq": 1.0}}, "assist: unknown key"),
    ],
)
def test_bad_grouped_arguments_are_named(kwargs, match):
    with pytest.raises(ValueError, match=match):
        HumanoidWalkEnv(**kwargs)


def test_the_walking_task_terms_sum_to_the_reward_and_a_fall_is_charged_once():
    env = HumanoidWalkEnv(model="humanoid17_v1", control="pd", task="walking", physics_rate_power=True,
                          terminate_when_unhealthy=False)  # fmt: skip
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    falls, steps = [], 0
    for _ in range(150):
        _, reward, terminated, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        terms = [info[k] for k in WalkingTask.term_names]
        assert reward == pytest.approx(terms[0] + terms[1] - terms[2] - terms[3], abs=1e-12)
        assert info["reward_energy"] > 0.0 and not terminated
        falls.append(info["reward_fall"])
        steps += 1
    env.close()
    # Random actions fell the body within the 150 steps; lying on the ground afterwards costs nothing more.
    assert falls.count(100.0) == 1 and falls.count(0.0) == steps - 1


def test_the_walking_reward_wrapper_is_the_walking_task_on_info():
    base = gym.make("HumanoidWalk-v1", control="pd", physics_rate_power=True)
    env = WalkingReward(base, target_speed=1.2, alive_bonus=0.5, fall_penalty=7.0, energy_weight=0.3)
    task = WalkingTask(target_speed=1.2, healthy_reward=0.5, fall_penalty=7.0, energy_weight=0.3)
    task.bind(base.unwrapped)
    env.reset(seed=3)
    rng = np.random.default_rng(3)
    while True:
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, env.action_space.shape))
        expected, _ = task.reward_terms(info["x_velocity"], not terminated, terminated, info["mechanical_power"])
        assert reward == expected
        if terminated or truncated:
            break
    assert terminated and info["reward_fall"] == 7.0
    env.close()
