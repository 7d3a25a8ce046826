"""Two env bugs a user meets early, each with its regression test:
- a pickled or deep-copied env is the same world (it used to share the original's PyBullet client
  id, so its first step differed: torso z 1.19 against 1.24);
- torque-mode mechanical power comes from the commanded torques (PyBullet reports 0 applied torque
  under TORQUE_CONTROL, so power and the cost of transport were always 0 there)."""

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_env.walk_env import JOINT_VELOCITY_SCALE
from humanoid_walk_env.wrappers import PostureActions

# Every control mode on both bodies, with and without the aid (the pd servos and v1 were left out once).
CONFIGS = [
    ("HumanoidWalk-v0", {}),
    ("HumanoidWalk-v0", {"balance_assist": True}),
    ("HumanoidWalk-v0", {"control": "torque"}),
    ("HumanoidWalk-v0", {"control": "torque", "balance_assist": True}),
    ("HumanoidWalk-v0", {"control": "pd"}),
    ("HumanoidWalk-v1", {}),
    ("HumanoidWalk-v1", {"control": "torque", "balance_assist": True}),
    ("HumanoidWalk-v1", {"control": "pd"}),
    ("HumanoidWalk-v1", {"control": "pd", "balance_assist": True}),
    ("HumanoidWalk-v1", {"control": "pd", "physics_rate_power": True}),
]


def _config_id(config) -> str:
    env_id, kwargs = config
    return env_id + ":" + (",".join(f"{k}={v}" for k, v in kwargs.items()) or "default")


def rollout(env, actions):
    return [env.step(a) for a in actions]


@pytest.mark.parametrize("copier", [lambda e: pickle.loads(pickle.dumps(e)), copy.deepcopy], ids=["pickle", "deepcopy"])
@pytest.mark.parametrize("config", CONFIGS, ids=_config_id)
def test_a_copy_continues_the_same_world(config, copier):
    env_id, kwargs = config
    original, reference = gym.make(env_id, **kwargs), gym.make(env_id, **kwargs)
    actions = np.random.default_rng(1).uniform(-1, 1, (40, *original.action_space.shape)).astype(np.float32)
    for env in (original, reference):
        env.reset(seed=3)
        rollout(env, actions[:15])
    twin = copier(original)
    assert twin.unwrapped._sim.client._client != original.unwrapped._sim.client._client
    expected = rollout(reference, actions[15:])
    for env in (original, twin):  # the copy continues bit for bit, and copying did not disturb the original
        got = rollout(env, actions[15:])
        for (o1, r1, t1, u1, i1), (o2, r2, t2, u2, i2) in zip(expected, got):
            np.testing.assert_array_equal(o1, o2)
            assert (r1, t1, u1, i1["torso_z"]) == (r2, t2, u2, i2["torso_z"])
    # resets agree too, and closing the copy leaves the original's client alive
    np.testing.assert_array_equal(twin.reset(seed=7)[0], reference.reset(seed=7)[0])
    twin.close()
    original.step(actions[0])
    for env in (original, reference):
        env.close()


def test_a_wrapped_env_pickles_into_the_same_world():
    env = PostureActions(gym.make("HumanoidWalk-v0", balance_assist=True), decision_interval=5)
    env.reset(seed=0)
    for a in (0, 1, 2):
        env.step(a)
    twin = pickle.loads(pickle.dumps(env))
    for a in (3, 0, 1, 4):
        o1, *_ = env.step(a)
        o2, *_ = twin.step(a)
        np.testing.assert_array_equal(o1, o2)
    env.close()
    twin.close()


def test_a_closed_env_refuses_to_pickle_clearly():
    env = gym.make("HumanoidWalk-v0")
    env.close()
    with pytest.raises(ValueError, match="closed HumanoidWalkEnv"):
        pickle.dumps(env.unwrapped)


@pytest.mark.parametrize("assist", [False, True], ids=["unaided", "aided"])
def test_torque_mode_power_is_the_commanded_torques_times_joint_speed(assist):
    env = gym.make("HumanoidWalk-v0", control="torque", balance_assist=assist)
    env.reset(seed=0)
    body = env.unwrapped.body
    n = body.n_joints
    actions = np.random.default_rng(0).uniform(-0.5, 0.5, (20, n)).astype(np.float32)
    powers = []
    for a in actions:
        obs, _, terminated, _, info = env.step(a)
        joint_speed = obs[10 + n : 10 + 2 * n].astype(np.float64) / JOINT_VELOCITY_SCALE
        expected = np.abs(a.astype(np.float64) * body.torque_limits * joint_speed).sum()
        np.testing.assert_allclose(info["mechanical_power"], expected, rtol=1e-5)
        powers.append(info["mechanical_power"])
        if terminated:
            break
    assert min(powers) > 0.0  # used to be exactly 0 at every step
    env.close()


def test_position_mode_power_is_unchanged_by_the_fix():
    """Position control reads the motors' applied torques, as before (v0's numbers do not move)."""
    env = gym.make("HumanoidWalk-v0")
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.full(17, 0.3, dtype=np.float32))
    s = env.unwrapped._state
    assert info["mechanical_power"] == float(np.abs(s.joint_torques * s.joint_velocities).sum()) > 0.0
    env.close()


def test_an_episode_too_long_to_replay_refuses_to_pickle_clearly(monkeypatch):
    monkeypatch.setattr("humanoid_walk_env.walk_env.MAX_REPLAY_STEPS", 3)
    env = gym.make("HumanoidWalk-v0", balance_assist=True).unwrapped
    env.reset(seed=0)
    for _ in range(4):
        env.step(np.zeros(17, dtype=np.float32))
    with pytest.raises(ValueError, match="MAX_REPLAY_STEPS=3"):
        pickle.dumps(env)
    env.reset(seed=0)
    pickle.loads(pickle.dumps(env)).close()  # a fresh episode copies again
    env.close()


def test_a_never_reset_env_copies_too():
    env = gym.make("HumanoidWalk-v0").unwrapped
    twin = copy.deepcopy(env)
    np.testing.assert_array_equal(env.reset(seed=1)[0], twin.reset(seed=1)[0])
    env.close()
    twin.close()


@pytest.mark.parametrize(
    ("env_id", "kwargs"),
    [("HumanoidWalk-v0", {"balance_assist": True}), ("HumanoidWalk-v1", {"control": "torque"}),
     ("HumanoidWalk-v1", {"control": "pd"})],
)  # fmt: skip
def test_physics_rate_power_is_the_mean_over_the_physics_steps(env_id, kwargs):
    """physics_rate_power=True: info's power is the mean of sum |tau omega| read after each physics step (an
    independent hook reads it here); the physics is the same as without it, whose end-of-step sample differs."""
    from humanoid_walk_env.substeps import SubstepHook

    class Reader(SubstepHook):
        def __init__(self) -> None:
            self.powers: list[float] = []

        def after_substep(self, env, k: int) -> None:
            body = env.body
            states = body.client.getJointStates(body.body_id, list(body.joint_ids))
            tau = np.array([s[3] for s in states])
            if env.control == "pd":
                tau = tau + env._actuator.servos.offsets
            elif env.control == "torque":
                tau = env._actuator.command_in_force
            self.powers.append(float(np.abs(tau * np.array([s[1] for s in states])).sum()))

    def run(**extra):
        reader = Reader()
        env = gym.make(env_id, substep_hooks=[reader], **kwargs, **extra)
        env.reset(seed=0)
        rng = np.random.default_rng(0)
        rows = []
        for _ in range(20):
            reader.powers.clear()
            obs, _, terminated, _, info = env.step(rng.uniform(-0.5, 0.5, env.action_space.shape).astype(np.float32))
            rows.append((obs, info["mechanical_power"], np.mean(reader.powers)))
            if terminated:
                break
        env.close()
        return rows

    sampled, integrated = run(), run(physics_rate_power=True)
    assert len(sampled) == len(integrated) > 5
    for (o1, _, _), (o2, p2, mean) in zip(sampled, integrated):
        np.testing.assert_array_equal(o1, o2)  # reading the power changes nothing in the world
        assert p2 == pytest.approx(mean, rel=1e-9, abs=1e-9)
    assert any(abs(p1 - p2) > 0.05 * p2 for (_, p1, _), (_, p2, _) in zip(sampled, integrated))
