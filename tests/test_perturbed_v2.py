"""HumanoidWalkPerturbed-v2: a new ground and new pushes every episode, drawn from reset(seed), so it replays."""

import pickle

import gymnasium as gym
import numpy as np
import pytest

from humanoid_walk_env import HumanoidWalkEnv
from humanoid_walk_env.arenas import RandomArena


def _steps(env, n, rng):
    out = []
    for _ in range(n):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-0.2, 0.2, env.action_space.shape))
        out.append(np.append(obs, [reward, terminated, *info["push_force"], info["torso_z"]]))
        if terminated or truncated:
            break
    return np.array(out)


def test_each_episode_draws_its_ground_from_the_seed_and_replays():
    env = gym.make("HumanoidWalkPerturbed-v2")
    world = env.unwrapped._world
    draws = []
    for seed in (0, 1, 0):
        env.reset(seed=seed)
        draws.append(dict(world.episode))
    assert draws[0] == draws[2] != draws[1]
    for d in draws:
        assert 0.1 <= d["ground_friction"] <= 1.0 and abs(d["ground_slope"]) <= 5.0
        assert len(d["pushes"]) == 2
        for p in d["pushes"]:
            assert np.hypot(*p.force[:2]) * p.duration_s <= 60.0 + 1e-9 and p.force[2] == 0.0
    # Over many episodes: ice sometimes, slopes both ways, pushes in every direction.
    many = [RandomArena().draw(np.random.default_rng(s)) for s in range(200)]
    assert 20 < sum(bool(d["friction_schedule"]) for d in many) < 90
    assert min(d["ground_slope"] for d in many) < -4 and max(d["ground_slope"] for d in many) > 4
    angles = [np.arctan2(p.force[1], p.force[0]) for d in many for p in d["pushes"]]
    assert np.histogram(angles, bins=4, range=(-np.pi, np.pi))[0].min() > 50
    env.close()


def test_a_push_and_the_slope_act_and_the_episode_replays_after_pickle():
    arena = {"kind": "random", "push_times_s": (0.1, 0.3), "max_push_impulse": 60.0, "ice_probability": 1.0,
             "ice_start_s": (0.2, 0.3)}  # fmt: skip
    env = HumanoidWalkEnv(model="humanoid17_v1", control="pd", task="walking", arena=arena)
    env.reset(seed=7)
    rng = np.random.default_rng(0)
    first = _steps(env, 20, rng)
    assert np.abs(first[:, -4:-2]).max() > 0.0  # a push acted (info["push_force"])
    assert env._world.friction.friction == 0.1  # on the ice
    copy = pickle.loads(pickle.dumps(env))
    assert copy._world.episode == env._world.episode
    a = _steps(env, 40, np.random.default_rng(1))
    b = _steps(copy, 40, np.random.default_rng(1))
    np.testing.assert_array_equal(a, b)
    # The same seed in a fresh env draws the same ground and gives the same steps.
    fresh = HumanoidWalkEnv(model="humanoid17_v1", control="pd", task="walking", arena=arena)
    fresh.reset(seed=7)
    np.testing.assert_array_equal(_steps(fresh, 20, np.random.default_rng(0)), first)
    for e in (env, copy, fresh):
        e.close()


def test_the_slope_is_drawn_into_the_world():
    env = HumanoidWalkEnv(model="humanoid17_v1", control="pd", arena={"kind": "random", "slope_deg": (5.0, 5.0),
                                                                     "pushes": 0})  # fmt: skip
    obs, info = env.reset(seed=0)
    _, orientation = env.body.client.getBasePositionAndOrientation(env._world.ground_id)
    assert orientation[1] == pytest.approx(np.sin(-0.5 * np.radians(5.0)))
    assert info["torso_z"] == pytest.approx(obs[0]) and 1.0 < obs[0] < 1.6  # height above the sloped ground
    env.close()


@pytest.mark.parametrize(
    ("arena", "match"),
    [({"kind": "random", "friction": (1.0, 0.1)}, "friction"), ({"kind": "random", "slope": 3}, "unknown option"),
     ({"kind": "random", "ice_probability": 2.0}, "ice_probability")],
)  # fmt: skip
def test_bad_random_arena_options_are_named(arena, match):
    with pytest.raises(ValueError, match=match):
        HumanoidWalkEnv(arena=arena)
