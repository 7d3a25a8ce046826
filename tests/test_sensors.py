"""The env's sensor options: per-channel noise and bias on the observation and a control delay of 0-2 steps.

They must replay bit for bit from a seed (also through pickle and deepcopy), change nothing at their defaults,
touch only what they name, and reject bad values by name."""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_cli.envs import make_vec_env, normalise_env_kwargs
from humanoid_walk_cli.parsing import parse_key_values
from humanoid_walk_env.walk_env import JOINT_VELOCITY_SCALE


def rollout(env_id: str = "HumanoidWalk-v1", steps: int = 40, seed: int = 3, actions=None, **kwargs):
    env = gym.make(env_id, **kwargs).unwrapped
    obs, info = env.reset(seed=seed)
    rng = np.random.default_rng(0)
    observed, xs = [obs], [info["x_position"]]
    for t in range(steps):
        a = actions[t] if actions is not None else rng.uniform(-0.3, 0.3, env.action_space.shape)
        obs, _, terminated, _, info = env.step(a)
        observed.append(obs)
        xs.append(info["x_position"])
        if terminated:
            break
    names = env.observation_names
    env.close()
    return np.array(observed), np.array(xs), names


def test_the_defaults_and_empty_options_change_nothing() -> None:
    base, x_base, _ = rollout()
    for kwargs in ({"sensor_noise": None, "sensor_bias": None, "control_delay": 0},
                   {"sensor_noise": {}, "sensor_bias": {}}, {"sensor_noise": {"torso_vx": 0.0}}):  # fmt: skip
        obs, xs, _ = rollout(**kwargs)
        assert np.array_equal(obs, base) and np.array_equal(xs, x_base), kwargs


def test_a_bias_shifts_exactly_its_channels_in_physical_units_and_leaves_the_world_alone() -> None:
    clean, x_clean, names = rollout()
    bias = {"torso_vy": 0.05, "left_knee_pos": 0.01, "right_knee_vel": -0.2}
    biased, x_biased, _ = rollout(sensor_bias=bias)
    assert np.array_equal(x_biased, x_clean)  # the simulator's world is not touched, only what is observed
    env = gym.make("HumanoidWalk-v1").unwrapped
    knee = env.joint_names.index("left_knee")
    half = 0.5 * (env.joint_upper[knee] - env.joint_lower[knee])
    env.close()
    expected = np.zeros(len(names))
    expected[names.index("torso_vy")] = 0.05
    expected[names.index("left_knee_pos")] = 0.01 / half  # rad -> the normalised joint position
    expected[names.index("right_knee_vel")] = -0.2 * JOINT_VELOCITY_SCALE  # rad/s -> the scaled velocity
    np.testing.assert_allclose(biased - clean, np.broadcast_to(expected, clean.shape), atol=2e-6)
    assert np.count_nonzero(np.abs(biased - clean).max(axis=0) > 1e-7) == 3


def test_noise_has_the_asked_spread_on_its_channels_only_and_replays_from_the_seed() -> None:
    zeros, kept = np.zeros((300, 17)), {"terminate_when_unhealthy": False}  # 301 observations each
    clean, _, names = rollout(steps=300, actions=zeros, **kept)
    noisy, _, _ = rollout(steps=300, actions=zeros, sensor_noise={"torso_velocity": 0.1}, **kept)
    again, _, _ = rollout(steps=300, actions=zeros, sensor_noise={"torso_velocity": 0.1}, **kept)
    other, _, _ = rollout(steps=300, actions=zeros, seed=4, sensor_noise={"torso_velocity": 0.1}, **kept)
    assert len(noisy) == 301
    assert np.array_equal(noisy, again)  # the same seed: bit for bit
    v = [names.index(n) for n in ("torso_vx", "torso_vy", "torso_vz")]
    diff = (noisy - clean)[:, v]  # zero actions: the same world, so the difference is the noise
    assert np.all(np.abs(diff.std(axis=0) - 0.1) < 0.015), diff.std(axis=0)
    assert np.all(np.abs(diff.mean(axis=0)) < 0.02)
    others = [i for i in range(len(names)) if i not in v]
    assert np.array_equal(noisy[:, others], clean[:, others])
    assert not np.array_equal(other[1:, v], noisy[1:, v])  # another seed, other draws


def test_a_noisy_delayed_env_copied_mid_episode_goes_on_bit_for_bit() -> None:
    env = gym.make("HumanoidWalk-v1", sensor_noise="imu", sensor_bias={"torso_vy": 0.05}, control_delay=2).unwrapped
    env.reset(seed=11)
    rng = np.random.default_rng(1)
    for _ in range(25):
        env.step(rng.uniform(-0.3, 0.3, 17))
    copies = [copy.deepcopy(env), pickle.loads(pickle.dumps(env))]
    actions = rng.uniform(-0.3, 0.3, (15, 17))
    original = [env.step(a)[0] for a in actions]
    for c in copies:
        assert np.array_equal([c.step(a)[0] for a in actions], original)
        c.close()
    env.close()


@pytest.mark.parametrize("delay", [1, 2])
def test_a_control_delay_acts_each_action_that_many_steps_later(delay: int) -> None:
    # Torque control: the line starts full of "no torque", what an undelayed env does with zero actions.
    rng = np.random.default_rng(2)
    actions = rng.uniform(-0.2, 0.2, (30, 17))
    delayed, x_delayed, _ = rollout(steps=30, actions=actions, control="torque", control_delay=delay)
    shifted = np.concatenate([np.zeros((delay, 17)), actions])
    plain, x_plain, _ = rollout(steps=30, actions=shifted, control="torque")
    n = min(len(delayed), len(plain))
    assert n > 10 and np.array_equal(delayed[:n], plain[:n]) and np.array_equal(x_delayed[:n], x_plain[:n])


def test_a_delay_holds_the_start_pose_in_position_and_pd_control() -> None:
    for control in ("position", "pd"):
        env = gym.make("HumanoidWalk-v1", control=control, control_delay=2).unwrapped
        env.reset(seed=0)
        start = env.joint_positions()
        for _ in range(2):  # these actions act only from the third step on
            env.step(np.ones(env.action_space.shape))
        assert np.abs(env.joint_positions() - start).max() < 0.02, control
        env.step(np.ones(env.action_space.shape))
        env.step(np.ones(env.action_space.shape))
        assert np.abs(env.joint_positions() - start).max() > 0.05, control
        env.close()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"sensor_noise": {"torso_vy": -0.1}}, r"sensor_noise\['torso_vy'\] must be a finite number >= 0"),
        ({"sensor_bias": {"torso_vy": float("nan")}}, r"sensor_bias\['torso_vy'\] must be a finite number"),
        ({"sensor_noise": {"torso_vyy": 0.1}}, r"sensor_noise: unknown channel 'torso_vyy'; did you mean 'torso_vy'"),
        ({"sensor_noise": "gps"}, r"sensor_noise must be a mapping channel -> number or one of \['imu'\]"),
        ({"sensor_bias": "imu"}, r"sensor_bias must be a mapping channel -> number, got 'imu'"),
        ({"sensor_noise": [0.1]}, r"sensor_noise must be a mapping"),
        ({"sensor_noise": {"torso_velocity": 0.1, "torso_vx": 0.1}}, r"given twice"),
        ({"control_delay": 3}, r"control_delay must be an integer in \[0, 2\]"),
        ({"control_delay": -1}, r"control_delay must be an integer >= 0"),
        ({"control_delay": 0.5}, r"control_delay must be an integer"),
        ({"sensors": {"nois": 0.1}}, r"sensors: unknown key\(s\) \['nois'\]"),
        ({"sensors": {"delay": 3}, "control_delay": 1}, r"control_delay must be an integer in \[0, 2\]"),  # group wins
    ],
)
def test_bad_sensor_options_are_named(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        gym.make("HumanoidWalk-v1", **kwargs)


def test_the_sensors_group_is_the_flat_keywords() -> None:
    flat, _, _ = rollout(steps=20, sensor_noise={"torso_rates": 0.02}, sensor_bias={"torso_vy": 0.05}, control_delay=1)
    group, _, _ = rollout(steps=20, sensors={"noise": {"torso_rates": 0.02}, "bias": {"torso_vy": 0.05}, "delay": 1})
    assert np.array_equal(flat, group)


def test_the_options_are_reachable_from_the_command_line_words() -> None:
    words = ["sensor_noise:{torso_velocity: 0.05, joint_positions: 0.002}", "sensor_bias:{torso_vy: 0.05}",
             "control_delay:1"]  # fmt: skip
    kwargs = normalise_env_kwargs(parse_key_values(words, "--env-kwargs"))
    venv = make_vec_env("HumanoidWalk-v1", kwargs, None, n_envs=1, seed=0)
    assert venv.get_attr("control_delay") == [1]
    noise = venv.get_attr("sensor_noise")[0]
    names = venv.get_attr("observation_names")[0]
    assert noise.bias[names.index("torso_vy")] == 0.05 and noise.std[names.index("torso_vx")] == 0.05
    venv.close()
    from humanoid_walk_env.sensors import IMU_NOISE

    preset = gym.make("HumanoidWalk-v1", sensor_noise="imu").unwrapped
    std = dict(zip(preset.observation_names, preset.sensor_noise.std))
    assert std["torso_wz"] == IMU_NOISE["torso_rates"] and std["left_foot_contact"] == 0.0
    assert gym.make("HumanoidWalk-v1").unwrapped.sensor_noise is None
    preset.close()


def test_the_robustness_protocol_runs_the_sensor_conditions(tmp_path) -> None:
    import csv
    import os
    import pathlib
    import subprocess
    import sys

    root = pathlib.Path(__file__).resolve().parents[1]
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": f"{root}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    command = [sys.executable, "-m", "humanoid_walk_cli", "robustness", "--algo", "balanced-gait", "--preset", "tiny",
               "--sensors", "vy_bias_0.05", "imu_delay1", "-o", "out"]  # fmt: skip
    done = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    rows = [r for r in csv.DictReader((tmp_path / "out" / "robustness.csv").open()) if r["test"] == "sensors"]
    assert sorted(r["sensors"] for r in rows) == ["imu_delay1", "vy_bias_0.05"]
    md = (tmp_path / "out" / "robustness.md").read_text()
    assert "| sensors vy_bias_0.05 (torso_vy bias 0.05), level nominal ground | " in md
    assert "| sensors imu_delay1 (imu noise, delay 1 step), level nominal ground | " in md
    bad = subprocess.run([*command[:-5], "--sensors", "gps"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert bad.returncode == 2 and "--sensors: unknown condition 'gps'; allowed: imu, imu_delay1" in bad.stderr
