"""The discrete-action wrappers and the discrete-state helpers, on the real PyBullet env."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import humanoid_walk_env  # noqa: F401  (registers the env ids)
from humanoid_walk_env.wrappers import (
    BOTH_FEET,
    LEFT_FOOT,
    NO_FOOT,
    RIGHT_FOOT,
    GaitStateEncoder,
    JointDeltaActions,
    PostureActions,
    ScaledControllerActions,
    foot_contact_class,
    head_class,
    phase_bin,
)

ENV_ID = "HumanoidWalk-v0"


def make_env(**kwargs) -> gym.Env:
    return gym.make(ENV_ID, balance_assist=True, **kwargs)


class ConstantController:
    """A real controller for the protocol: the same target change at every step."""

    def __init__(self, delta: np.ndarray, cycle_steps: int = 8) -> None:
        self.delta = delta
        self.cycle_steps = cycle_steps
        self.phases: list[float] = []

    def propose(self, observation: np.ndarray, phase: float) -> np.ndarray:
        self.phases.append(phase)
        return self.delta


def joint(env: gym.Env, name: str) -> int:
    return env.unwrapped.joint_names.index(name)


@pytest.fixture(scope="module")
def base_env():
    env = make_env()
    yield env
    env.close()


@pytest.mark.parametrize(
    "wrap",
    [
        lambda e: PostureActions(e),
        lambda e: JointDeltaActions(e),
        lambda e: JointDeltaActions(e, flat=True, joints=["right_knee", "left_knee"]),
        lambda e: ScaledControllerActions(e, ConstantController(np.zeros(17))),
        lambda e: ScaledControllerActions(e, ConstantController(np.zeros(17)), coordinated=True, joints=["right_knee"]),
    ],
    ids=["posture", "delta-multi", "delta-flat", "scaled", "scaled-coordinated"],
)
@pytest.mark.filterwarnings("ignore:.*infinity:UserWarning", "ignore:.*different from the unwrapped:UserWarning")
def test_wrappers_pass_gymnasium_and_sb3_checkers(wrap):
    env = wrap(make_env())
    # The render check would re-make the env in "human" mode, i.e. open PyBullet's GUI.
    gym_check_env(env, skip_render_check=True)
    sb3_check_env(env, warn=False)
    env.close()


def test_posture_actions_defaults_are_gait_key_frames_and_neutral(base_env):
    env = PostureActions(base_env)
    assert env.action_space == gym.spaces.Discrete(5)
    neutral = env.postures[4]
    np.testing.assert_allclose(neutral, np.clip(0.0, env.joint_lower, env.joint_upper))
    # Frame 1 (quarter cycle) has the right leg fully back: hip_y = -0.15 + 0.45 = 0.3 rad.
    assert env.postures[1, joint(base_env, "right_hip_y")] == pytest.approx(0.3)
    assert env.postures[3, joint(base_env, "left_hip_y")] == pytest.approx(0.3)


def test_posture_action_moves_targets_at_the_rate_limit_and_the_joints_follow(base_env):
    knee = joint(base_env, "right_knee")
    env = PostureActions(base_env, postures=[{"right_knee": -1.2}, {}], step_size=0.04, decision_interval=5)
    env.reset(seed=0)
    start = env.targets.copy()
    _, _, _, _, info = env.step(0)
    assert info["control_steps"] == 5
    # Five control steps of at most 0.04 rad toward -1.2: exactly -0.2 rad on the knee; the joints the
    # posture leaves out go to 0 (clipped into range), from the start pose's noise of <= 0.01 rad.
    expected = np.clip(np.zeros(17), env.joint_lower, env.joint_upper)
    expected[knee] = start[knee] - 0.2
    np.testing.assert_allclose(env.targets, expected, atol=1e-12)
    for _ in range(10):
        env.step(0)
    assert env.targets[knee] == pytest.approx(-1.2)
    assert env.unwrapped.joint_positions()[knee] == pytest.approx(-1.2, abs=0.15)
    other = joint(base_env, "left_knee")
    assert env.unwrapped.joint_positions()[other] > -0.3


def test_posture_actions_stop_a_repeat_when_the_episode_ends():
    # A healthy range above the start height: the first control step terminates.
    env = PostureActions(make_env(healthy_z_range=(1.6, 2.0)), decision_interval=5)
    env.reset(seed=0)
    _, _, terminated, _, info = env.step(0)
    assert terminated and info["control_steps"] == 1
    env.close()


def test_joint_delta_flat_moves_one_joint_each_way(base_env):
    env = JointDeltaActions(base_env, delta=0.03, flat=True, joints=["right_knee", "left_hip_y"])
    assert env.action_space == gym.spaces.Discrete(5)
    env.reset(seed=0)
    knee, hip = joint(base_env, "right_knee"), joint(base_env, "left_hip_y")
    before = env.targets.copy()
    env.step(1)  # right_knee down
    after = env.targets.copy()
    assert after[knee] - before[knee] == pytest.approx(-0.03)
    env.step(4)  # left_hip_y up
    assert env.targets[hip] - after[hip] == pytest.approx(0.03)
    env.step(0)  # hold
    np.testing.assert_allclose(env.targets - env.targets, 0.0)
    changed = np.flatnonzero(np.abs(env.targets - before) > 1e-12)
    assert set(changed) == {knee, hip}


def test_joint_delta_multidiscrete_moves_every_joint_and_the_body_follows(base_env):
    env = JointDeltaActions(base_env, delta=0.02, decision_interval=10)
    env.reset(seed=0)
    n = len(env.joint_names)
    action = np.ones(n, dtype=np.int64)
    knee, hip = joint(base_env, "right_knee"), joint(base_env, "right_hip_y")
    action[knee], action[hip] = 0, 0  # bend the knee, swing the hip forward
    start = env.unwrapped.joint_positions()
    for _ in range(3):
        env.step(action)
    moved = env.unwrapped.joint_positions() - start
    assert moved[knee] < -0.3 and moved[hip] < -0.3
    assert np.all(env.targets >= env.joint_lower) and np.all(env.targets <= env.joint_upper)


def test_scaled_controller_scales_each_joint_and_tracks_the_phase(base_env):
    delta = np.zeros(17)
    knee, hip = joint(base_env, "right_knee"), joint(base_env, "right_hip_y")
    delta[knee], delta[hip] = -0.01, -0.01
    controller = ConstantController(delta, cycle_steps=8)
    env = ScaledControllerActions(base_env, controller, joints=["right_knee", "right_hip_y"], decision_interval=3)
    assert env.action_space == gym.spaces.MultiDiscrete([3, 3])
    assert env.cycle_steps == 8
    obs, info = env.reset(seed=0)
    assert env.observation_names[-1] == "cycle_phase" and obs[-1] == 0.0 and info["cycle_phase"] == 0.0
    start = env.targets.copy()
    obs, _, _, _, info = env.step(np.array([0, 2]))  # knee x0.8, hip x1.2, three control steps
    assert env.targets[knee] - start[knee] == pytest.approx(3 * 0.8 * -0.01)
    assert env.targets[hip] - start[hip] == pytest.approx(3 * 1.2 * -0.01)
    assert controller.phases == [0.0, 1 / 8, 2 / 8]
    assert obs[-1] == pytest.approx(3 / 8) and info["cycle_phase"] == pytest.approx(3 / 8)
    for _ in range(2):
        env.step(np.array([1, 1]))
    assert env.phase == pytest.approx(1 / 8)  # nine steps of an eight-step cycle wrap around


def test_scaled_controller_coordinated_decodes_one_scale_per_joint(base_env):
    controller = ConstantController(np.zeros(17))
    joints = ["right_hip_y", "right_knee", "left_knee"]
    env = ScaledControllerActions(base_env, controller, joints=joints, coordinated=True)
    assert env.action_space == gym.spaces.Discrete(27)
    scales = env.joint_scales(2 * 9 + 0 * 3 + 1)  # digits (2, 0, 1)
    idx = [joint(base_env, j) for j in joints]
    np.testing.assert_allclose(scales[idx], [1.2, 0.8, 1.0])
    assert np.sum(scales != 1.0) == 2


@pytest.mark.parametrize(
    ("make", "argument"),
    [
        (lambda e: PostureActions(e, postures=[]), "postures"),
        (lambda e: PostureActions(e, postures=[{"tail": 1.0}]), "postures"),
        (lambda e: PostureActions(e, postures=[[0.0, 1.0]]), "postures"),
        (lambda e: PostureActions(e, step_size=0.0), "step_size"),
        (lambda e: PostureActions(e, decision_interval=0), "decision_interval"),
        (lambda e: JointDeltaActions(e, joints=["right_elbow", "nose"]), "joints"),
        (lambda e: JointDeltaActions(e, delta=-0.1), "delta"),
        (lambda e: ScaledControllerActions(e, ConstantController(np.zeros(17)), scales=(0.8, 0.0)), "scales"),
        (lambda e: ScaledControllerActions(e, ConstantController(np.zeros(17)), joints=["knee"]), "joints"),
        (lambda e: ScaledControllerActions(e, object()), "controller"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(base_env, make, argument):
    with pytest.raises(ValueError, match=argument):
        make(base_env)


def test_discrete_state_helpers():
    np.testing.assert_array_equal(phase_bin(np.array([0.0, 0.099, 0.1, 0.95, 1.02]), 10), [0, 0, 1, 9, 0])
    np.testing.assert_array_equal(
        foot_contact_class(np.array([0.0, 1.0, 0.0, 1.0]), np.array([0.0, 0.0, 1.0, 1.0])),
        [NO_FOOT, LEFT_FOOT, RIGHT_FOOT, BOTH_FEET],
    )
    np.testing.assert_array_equal(head_class(np.array([-0.1, 0.1, -0.1, 0.1]), np.array([-1, -1, 1, 1])), [0, 1, 2, 3])


def test_gait_state_encoder_reads_the_named_indices(base_env):
    env = ScaledControllerActions(base_env, ConstantController(np.zeros(17)))
    encoder = GaitStateEncoder(env.observation_names, phase_bins=6)
    assert encoder.n_states == 96
    names = list(env.observation_names)
    obs = np.zeros((2, len(names)), dtype=np.float32)
    obs[0, names.index("cycle_phase")] = 0.55  # bin 3
    obs[0, names.index("right_foot_contact")] = 1.0  # RIGHT_FOOT
    obs[0, names.index("head_forward")] = 0.2  # ahead, right: head class 1
    obs[0, names.index("head_lateral")] = -0.05
    states = encoder.encode(obs)
    assert states[0] == (3 * 4 + RIGHT_FOOT) * 4 + 1 and states[1] == 0
    phase, feet, head = encoder.decode(states[0])
    assert (phase, feet, head) == (3, RIGHT_FOOT, 1)
    real_obs, _ = env.reset(seed=0)
    assert 0 <= int(encoder.encode(real_obs)) < encoder.n_states
    with pytest.raises(ValueError, match="cycle_phase"):
        GaitStateEncoder(base_env.unwrapped.observation_names)


# --- ControllerCommandActions: a learner chooses what a controller does next --------------------------


def commanded_env(**kwargs) -> gym.Env:
    from baselines.gait_commands import wrap_gait_commands

    return wrap_gait_commands(make_env(), controller="hand-coded", **kwargs)


@pytest.mark.filterwarnings("ignore:.*infinity:UserWarning", "ignore:.*different from the unwrapped:UserWarning")
@pytest.mark.parametrize("append_command", [True, False])
def test_controller_commands_pass_gymnasium_and_sb3_checkers(append_command):
    env = commanded_env(decision_interval=4, append_command=append_command)
    gym_check_env(env, skip_render_check=True)
    sb3_check_env(env, warn=False)
    env.close()


def test_controller_command_zero_replays_the_controller_and_commands_change_the_walk():
    from baselines import HandCodedGait

    env = commanded_env(decision_interval=10)
    assert env.action_space == gym.spaces.Discrete(5)
    assert env.observation_names[-2:] == ("command_cadence", "command_stride")
    obs, info = env.reset(seed=0)
    np.testing.assert_allclose(obs[-2:], [1.0, 1.0])
    # Command 0 (cadence 1, stride 1) is the hand-coded gait, step for step.
    plain = make_env()
    gait = HandCodedGait(plain)
    plain_obs, _ = plain.reset(seed=0)
    state = None
    for _ in range(3):
        obs, _, _, _, info = env.step(0)
        assert info["control_steps"] == 10 and info["command"] == 0
        for _ in range(10):
            action, state = gait.predict(plain_obs, state)
            plain_obs, *_ = plain.step(action)
    np.testing.assert_array_equal(obs[:-2], plain_obs)
    # A faster cadence (command 2) walks further than a slower one (command 1) in the same time.
    distance = {}
    for command in (1, 2):
        env.reset(seed=0)
        for _ in range(30):
            _, _, terminated, _, info = env.step(command)
            assert not terminated
        distance[command] = info["x_position"]
    assert distance[2] > distance[1] + 0.5
    plain.close()
    env.close()


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"commands": []}, "commands"),
        ({"commands": {"cadence": 1.0}}, "commands"),
        ({"commands": [{"cadence": 1.0}, {"stride": 1.0}]}, "commands"),
        ({"commands": [{"speed": 1.0}]}, "commands"),
        ({"commands": [{"cadence": float("nan")}]}, "commands"),
        ({"commands": [{"cadence": "fast"}]}, "commands"),
        ({"decision_interval": 0}, "decision_interval"),
        ({"initial_command": 5}, "initial_command"),
        ({"controller": "ballet"}, "controller"),
    ],
)
def test_controller_commands_bad_arguments_raise_value_error_naming_them(kwargs, argument):
    from baselines.gait_commands import wrap_gait_commands

    env = make_env()
    with pytest.raises(ValueError, match=argument):
        wrap_gait_commands(env, **{"controller": "hand-coded", **kwargs})
    env.close()


def test_controller_commands_refuse_a_controller_without_the_protocol(base_env):
    from humanoid_walk_env.wrappers import ControllerCommandActions

    with pytest.raises(ValueError, match="controller"):
        ControllerCommandActions(base_env, object(), [{"target_speed": 1.0}])


def test_controller_commands_append_the_phase_and_record_the_controller():
    env = commanded_env(decision_interval=5, append_phase=True, record_controller=True)
    assert env.observation_names[-1] == "cycle_phase"
    obs, _ = env.reset(seed=0)
    assert obs[-1] == 0.0
    obs, _, _, _, info = env.step(0)
    # 5 control steps of a 60-step cycle at cadence 1.0
    assert obs[-1] == pytest.approx(5 / 60)
    assert info["controller_observations"].shape == (5, env.observation_space.shape[0])
    assert info["controller_actions"].shape == (5, 17)
    np.testing.assert_allclose(info["controller_observations"][:, -1], np.arange(5) / 60, atol=1e-6)
    env.close()


class InfoRecorder(gym.Wrapper):
    """Keeps every control step's info, between a repeating wrapper and the env."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.infos: list[dict] = []

    def step(self, action):
        out = self.env.step(action)
        self.infos.append(out[-1])
        return out


@pytest.mark.parametrize("wrapper", ["commands", "postures"])
def test_repeating_wrappers_pass_means_over_the_repeat_of_the_aid(wrapper):
    """The aid's torque, |roll/pitch torque| and power of a decision are means over its control steps, not
    the last step's figures (ControllerCommandActions passed on the last step's, and no tilt torque)."""
    from baselines.gait_commands import wrap_gait_commands

    recorder = InfoRecorder(make_env())
    if wrapper == "commands":
        env = wrap_gait_commands(recorder, controller="hand-coded", decision_interval=6)
    else:
        env = PostureActions(recorder, decision_interval=6)
    env.reset(seed=0)
    for _ in range(8):
        recorder.infos.clear()
        _, _, terminated, _, info = env.step(1)
        steps = recorder.infos
        assert info["control_steps"] == len(steps) == 6
        torques = np.array([s["assist_torque"] for s in steps])
        np.testing.assert_allclose(info["assist_torque"], torques.mean(axis=0), rtol=1e-12)
        tilt = np.hypot(torques[:, 0], torques[:, 1]).mean()
        assert info["assist_tilt_torque"] == pytest.approx(tilt, rel=1e-12)
        for key in ("assist_power", "assist_positive_power", "mechanical_power", "x_velocity"):
            assert info[key] == pytest.approx(np.mean([s[key] for s in steps]), rel=1e-12, abs=1e-12), key
        assert not terminated
    assert np.ptp(torques[:, 1]) > 1.0  # the torque changes within a repeat: the last step's is not the mean
    env.close()
