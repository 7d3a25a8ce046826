"""The robustness lab's env options (``pushes``, ``ground_slope``, ``friction_schedule``): what they do to the
body, their refusals, and replay after pickling."""

import copy
import math
import pickle

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait

PD = BalancedGait.env_kwargs()


def _hold(env):
    """An action that holds the current pose (pd targets at the joint angles, no offsets)."""
    a = np.zeros(env.action_space.shape)
    a[: env.body.n_joints] = env.target_to_action(env.joint_positions())
    return a


def test_a_push_adds_its_impulse_to_the_whole_body_momentum():
    # Friction 0: nothing but the push moves the centre of mass horizontally, so dv = J / m.
    push = [0.5, 150.0, -100.0, 0.0, 0.2]  # 30, -20 N s
    env = gym.make("HumanoidWalk-v1", ground_friction=0.0, pushes=[push], **PD).unwrapped
    env.reset(seed=0)
    com = env._world.pushes.centre_of_mass
    a = _hold(env)
    positions, forces = [com()], []
    for _ in range(60):
        info = env.step(a)[4]
        positions.append(com())
        forces.append(info["push_force"])
    v = np.diff(np.array(positions), axis=0) / env.dt
    dv = v[55] - v[20]  # before the push (0.5 s = step 30) and after it (0.7 s = step 42)
    expected = np.array([30.0, -20.0]) / env.total_mass
    np.testing.assert_allclose(dv[:2], expected, rtol=0.1)
    # info["push_force"]: the mean over each step's physics steps, summing to the impulse; zero outside the push
    np.testing.assert_allclose(np.sum(forces, axis=0) * env.dt, [30.0, -20.0, 0.0], atol=1e-9)
    assert forces[29] == (0.0, 0.0, 0.0) and forces[35] == (150.0, -100.0, 0.0) and forces[42] == (0.0, 0.0, 0.0)
    env.close()


def test_no_push_leaves_the_env_bit_for_bit_and_reports_zero_force():
    actions = np.random.default_rng(0).uniform(-0.3, 0.3, (20, 34))
    runs = []
    for kwargs in ({}, {"pushes": [], "ground_slope": 0.0, "friction_schedule": []}):
        env = gym.make("HumanoidWalk-v1", **PD, **kwargs)
        env.reset(seed=2)
        runs.append([env.step(a) for a in actions])
        env.close()
    for (o1, r1, *_, i1), (o2, r2, *_, i2) in zip(*runs):
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2 and i1["push_force"] == i2["push_force"] == (0.0, 0.0, 0.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"pushes": [[1.0, 10.0, 0.0, 0.2]]}, r"pushes\[0\] must be \[time_s, fx, fy, fz, duration_s\]"),
        ({"pushes": [[1.0, 10.0, 0.0, 0.0, 0.0]]}, r"pushes\[0\]: duration_s must be > 0"),
        ({"pushes": [[-1.0, 10.0, 0.0, 0.0, 0.2]]}, r"pushes\[0\]: time_s must be >= 0"),
        ({"pushes": [[1.0, float("nan"), 0.0, 0.0, 0.2]]}, r"pushes\[0\] must hold finite numbers"),
        ({"pushes": "left"}, "pushes must be a list"),
        ({"pushes": [[1.0, 10.0, 0.0, 0.0, 0.2], [2.0, "a", 0.0, 0.0, 0.2]]}, r"pushes\[1\]"),
        ({"ground_slope": 45.0}, r"ground_slope must be a finite number of degrees in \[-30, 30\]"),
        ({"ground_slope": "steep"}, "ground_slope"),
        ({"ground_slope": True}, "ground_slope"),
        ({"friction_schedule": [[2.0, 0.1], [1.0, 1.0]]}, r"friction_schedule\[1\]: times must increase"),
        ({"friction_schedule": [[2.0, -0.1]]}, r"friction_schedule\[0\]: friction must be >= 0"),
        ({"friction_schedule": [2.0, 0.1]}, r"friction_schedule\[0\] must be \[time_s, friction\]"),
    ],
)
def test_bad_perturbations_are_refused_naming_the_option(kwargs, match):
    with pytest.raises(ValueError, match=match):
        gym.make("HumanoidWalk-v1", **kwargs)


def test_the_slope_tilts_the_ground_uphill_along_x_and_heights_follow_it():
    env = gym.make("HumanoidWalk-v1", ground_slope=8.0, **PD).unwrapped
    level = gym.make("HumanoidWalk-v1", **PD).unwrapped
    obs, info = env.reset(seed=0)
    obs_level, _ = level.reset(seed=0)
    assert abs(obs[0] - obs_level[0]) < 0.03  # standing, its height above the ground is about the level one's
    client = env._sim.client
    hit = client.rayTest((2.0, 0.0, 5.0), (2.0, 0.0, -5.0))[0]
    assert hit[0] == env._sim.ground_id and math.isclose(hit[3][2], 2.0 * math.tan(math.radians(8.0)), abs_tol=1e-6)
    # Moved 3 m uphill the torso is 0.42 m higher in the world, but its torso_z (and health) is unchanged.
    pos, orn = client.getBasePositionAndOrientation(env.body.body_id)
    uphill = (3.0, pos[1], pos[2] + 3.0 * math.tan(math.radians(8.0)))
    client.resetBasePositionAndOrientation(env.body.body_id, uphill, orn)
    env._state = env.body.read()
    assert math.isclose(env._info(False, 0.0)["torso_z"], obs[0], abs_tol=1e-4) and env.is_healthy
    env.close()
    level.close()


@pytest.mark.parametrize("copier", [lambda e: pickle.loads(pickle.dumps(e)), copy.deepcopy], ids=["pickle", "deepcopy"])
def test_a_slope_run_with_a_friction_change_and_a_push_replays_bit_for_bit(copier):
    kwargs = {"ground_slope": -5.0, "friction_schedule": [[0.2, 0.05], [0.4, 1.0]], "pushes": [[0.3, 0, 80, 0, 0.1]]}
    original, reference = (gym.make("HumanoidWalk-v1", **PD, **kwargs) for _ in range(2))
    gait = BalancedGait(original)
    obs, state = original.reset(seed=4)[0], None
    reference.reset(seed=4)
    for _ in range(18):  # 0.3 s: the ice is on, the push about to start
        action, state = gait.predict(obs, state, episode_start=np.array([state is None]))
        obs = original.step(action)[0]
        reference.step(action)
    twin = copier(original)
    assert twin.unwrapped._world.friction.friction == 0.05
    for _ in range(30):  # through the push and back onto friction 1.0
        action, state = gait.predict(obs, state)
        out_ref, out_twin = reference.step(action), twin.step(action)
        np.testing.assert_array_equal(out_ref[0], out_twin[0])
        assert out_ref[4]["push_force"] == out_twin[4]["push_force"] and out_ref[1] == out_twin[1]
        obs = out_ref[0]
    assert twin.unwrapped._world.friction.friction == 1.0
    for env in (original, reference, twin):
        env.close()


def test_the_friction_change_is_unannounced_and_every_reset_restores_the_ground():
    env = gym.make("HumanoidWalk-v1", friction_schedule=[[0.1, 0.1]], **PD).unwrapped
    env.reset(seed=0)
    client, ground = env._sim.client, env._sim.ground_id
    for _ in range(10):
        env.step(_hold(env))
    assert client.getDynamicsInfo(ground, -1)[1] == pytest.approx(0.1) and env.ground_friction == 1.0
    env.reset(seed=0)
    assert client.getDynamicsInfo(ground, -1)[1] == pytest.approx(1.0)
    env.close()


def _momenta(env) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The whole body's centre of mass, linear momentum and angular momentum about the centre of mass (world
    frame), summed over its links from PyBullet's link states: sum m v, and sum m (r - c) x v + R I R^T w."""
    client, body = env.body.client, env.body.body_id
    parts = []
    pos, orn = client.getBasePositionAndOrientation(body)  # the base's inertial frame
    lin, ang = client.getBaseVelocity(body)
    parts.append((-1, pos, orn, lin, ang))
    for j in range(client.getNumJoints(body)):
        s = client.getLinkState(body, j, computeLinkVelocity=1)
        parts.append((j, s[0], s[1], s[6], s[7]))
    masses = np.array([client.getDynamicsInfo(body, j)[0] for j, *_ in parts])
    r = np.array([p[1] for p in parts])
    v = np.array([p[3] for p in parts])
    com = masses @ r / masses.sum()
    angular = np.zeros(3)
    for (j, _, orn, _, w), m, rj, vj in zip(parts, masses, r, v):
        rot = np.array(client.getMatrixFromQuaternion(orn)).reshape(3, 3)
        inertia = rot @ np.diag(client.getDynamicsInfo(body, j)[2]) @ rot.T
        angular += m * np.cross(rj - com, vj) + inertia @ np.asarray(w)
    return com, masses @ v, angular


@pytest.mark.parametrize("yaw", [0.0, math.pi / 2])
def test_a_push_acts_at_the_centre_of_mass_in_the_world_frame(yaw):
    """In free fall (the body lifted 3 m, held in its pose: only internal torques and gravity, which acts at the
    centre of mass), a push changes the linear momentum by its impulse along the *world* axes whatever way the
    body faces, and leaves the angular momentum about the centre of mass unchanged. A force in the link frame
    would turn with the body (yaw 90 deg: along y); one at the base's origin, 0.3 m above the centre of mass,
    would add (r_base - c) x J, about 3 kg m^2/s here."""
    impulse = np.array([12.0, 0.0, 0.0])  # 240 N for 0.05 s, +x in the world, from 0.1 s
    env = gym.make("HumanoidWalk-v1", pushes=[[0.1, 240.0, 0.0, 0.0, 0.05]], **PD).unwrapped
    env.reset(seed=0)
    client, body = env.body.client, env.body.body_id
    pos, _ = client.getBasePositionAndOrientation(body)
    lifted = [pos[0], pos[1], pos[2] + 3.0]
    client.resetBasePositionAndOrientation(body, lifted, client.getQuaternionFromEuler([0, 0, yaw]))
    client.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0])
    for j in range(client.getNumJoints(body)):
        client.resetJointState(body, j, client.getJointState(body, j)[0], 0.0)
    hold = _hold(env)
    snapshots = []
    for _ in range(12):  # 0.2 s: before (steps 0-5), during (6-8) and after the push (9-11)
        snapshots.append(_momenta(env))
        env.step(hold)
    snapshots.append(_momenta(env))
    (c0, p0, l0), (_, p1, l1) = snapshots[4], snapshots[11]
    # Horizontally only the push acts (gravity is vertical): world +x, not the body's x.
    np.testing.assert_allclose((p1 - p0)[:2], impulse[:2], atol=0.15)
    lever = np.linalg.norm(np.cross(np.asarray(pos) - c0, impulse))
    assert lever > 2.0  # the base's origin is far enough from the centre of mass for its torque to show
    assert np.linalg.norm(l1 - l0) < 0.1 * lever, (l1 - l0)
    env.close()
