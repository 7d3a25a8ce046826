"""ResidualActions over BalancedGait and the WalkingReward, on the real PyBullet env (v1, no aid)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import humanoid_walk_env  # noqa: F401  (registers the env ids)
from baselines.balanced_gait import BalancedGait
from baselines.residual import wrap_residual
from humanoid_walk_env.wrappers import PHASE_NAME, ResidualActions, WalkingReward

ENV_ID = "HumanoidWalk-v1"


def make_env() -> gym.Env:
    return gym.make(ENV_ID, **BalancedGait.env_kwargs())


def test_residual_zero_is_the_controller_bit_for_bit():
    env = make_env()
    gait = BalancedGait(env)
    obs, _ = env.reset(seed=7)
    alone = []
    for _ in range(120):
        action, _ = gait.predict(obs)
        obs, *_ = env.step(action)
        alone.append(obs)
    env.close()

    env = make_env()
    wrapped = ResidualActions(env, BalancedGait(env), scale=0.3, append_phase=True, append_action=True)
    obs, _ = wrapped.reset(seed=7)
    n_obs = env.observation_space.shape[0]
    over = []
    for _ in range(120):
        obs, _, _, _, info = wrapped.step(np.zeros(wrapped.action_space.shape, dtype=np.float32))
        over.append(obs[:n_obs])
        assert info["residual_magnitude"] == 0.0
    np.testing.assert_array_equal(np.array(over), np.array(alone))
    wrapped.close()


def test_the_residual_moves_the_env_action_by_scale_and_is_clipped():
    env = make_env()
    wrapped = ResidualActions(env, BalancedGait(env), scale=0.2, append_phase=False, append_action=True)
    obs, _ = wrapped.reset(seed=1)
    n_obs = env.observation_space.shape[0]
    planned = obs[n_obs:].copy()
    residual = np.linspace(-1, 1, wrapped.action_space.shape[0]).astype(np.float32)
    _, _, _, _, info = wrapped.step(residual)
    np.testing.assert_array_equal(info["controller_action"], planned)
    assert info["residual_magnitude"] == pytest.approx(float(np.mean(np.abs(0.2 * residual))), rel=1e-6)
    # A residual outside [-1, 1] is clipped to it, like the env clips its own actions.
    _, _, _, _, info = wrapped.step(np.full(wrapped.action_space.shape, 5.0, dtype=np.float32))
    np.testing.assert_array_equal(info["residual"], np.ones(wrapped.action_space.shape, dtype=np.float32))
    wrapped.close()


class _ActionsReceived(gym.Wrapper):
    """Between the env and ResidualActions: keeps every action the env itself is given."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.actions: list[np.ndarray] = []

    def step(self, action):
        self.actions.append(np.array(action, copy=True))
        return self.env.step(action)


def test_a_nonzero_residual_moves_the_env_action_by_exactly_scale_times_r():
    """What the env receives is the controller's action plus scale x r (clipped only at the env's bounds), every
    step, and the walk that follows is the controller's with that action: the residual reaches the body."""
    received = _ActionsReceived(make_env())
    wrapped = ResidualActions(received, BalancedGait(received), scale=0.2, append_phase=False, append_action=True)
    obs, _ = wrapped.reset(seed=3)
    rng = np.random.default_rng(0)
    low, high = wrapped.unwrapped.action_space.low, wrapped.unwrapped.action_space.high
    sent, observed = [], []
    for _ in range(30):
        residual = rng.uniform(-1.0, 1.0, wrapped.action_space.shape).astype(np.float32)
        obs, _, _, _, info = wrapped.step(residual)
        expected = np.clip(info["controller_action"] + np.float32(0.2) * residual, low, high)
        np.testing.assert_array_equal(received.actions[-1], expected)
        inside = (expected > low) & (expected < high)
        assert inside.sum() > len(expected) // 2  # most entries unclipped: the difference is the residual
        np.testing.assert_allclose(
            (received.actions[-1] - info["controller_action"])[inside], 0.2 * residual[inside], rtol=1e-5, atol=1e-6
        )
        assert np.abs(received.actions[-1] - info["controller_action"]).max() > 0.05
        sent.append(received.actions[-1])
        observed.append(obs[: received.observation_space.shape[0]])
    wrapped.close()
    # The same actions sent straight to a fresh env give the same observations: nothing else was changed.
    env = make_env()
    env.reset(seed=3)
    for action, seen in zip(sent, observed):
        obs, *_ = env.step(action)
        np.testing.assert_array_equal(obs, seen)
    env.close()


def test_observation_names_and_phase():
    env = make_env()
    wrapped = ResidualActions(env, BalancedGait(env), append_phase=True, append_action=False)
    obs, _ = wrapped.reset(seed=0)
    assert wrapped.observation_names[-1] == PHASE_NAME
    assert obs.shape == wrapped.observation_space.shape == (len(wrapped.observation_names),)
    phases = [obs[-1]]
    for _ in range(40):
        obs, *_ = wrapped.step(np.zeros(wrapped.action_space.shape, dtype=np.float32))
        phases.append(obs[-1])
    assert 0.0 <= min(phases) and max(phases) < 1.0
    assert len(set(np.round(phases, 4))) > 10  # the phase moves with the controller's state machine
    wrapped.close()


def test_smoothing_low_passes_the_residual():
    env = make_env()
    wrapped = ResidualActions(env, BalancedGait(env), smoothing=0.75, append_phase=False)
    wrapped.reset(seed=0)
    one = np.ones(wrapped.action_space.shape, dtype=np.float32)
    _, _, _, _, info = wrapped.step(one)
    np.testing.assert_allclose(info["residual"], 0.25 * one)
    _, _, _, _, info = wrapped.step(one)
    np.testing.assert_allclose(info["residual"], (0.75 * 0.25 + 0.25) * one, rtol=1e-6)
    wrapped.set_scale(0.0)
    _, _, _, _, info = wrapped.step(one)
    assert info["residual_magnitude"] == 0.0
    wrapped.close()


def test_both_checkers_pass():
    env = wrap_residual(make_env(), append_action=True)
    gym_check_env(env, skip_render_check=True)
    sb3_check_env(env)
    env.close()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"scale": -0.1}, "scale"),
        ({"scale": [0.1, 0.2]}, "scale"),
        ({"scale": "big"}, "scale"),
        ({"smoothing": 1.0}, "smoothing"),
        ({"smoothing": True}, "smoothing"),
    ],
)
def test_bad_arguments_name_themselves(kwargs, name):
    env = make_env()
    with pytest.raises(ValueError, match=name):
        ResidualActions(env, BalancedGait(env), **kwargs)
    env.close()


def test_bad_controller_and_action_space():
    env = make_env()
    with pytest.raises(ValueError, match="controller"):
        ResidualActions(env, object())
    with pytest.raises(ValueError, match="phase"):

        class NoPhase:
            def predict(self, observation, state=None, episode_start=None, deterministic=True):
                return np.zeros(34, dtype=np.float32), None

        ResidualActions(env, NoPhase(), append_phase=True)
    wrapped = ResidualActions(env, BalancedGait(env))
    with pytest.raises(gym.error.ResetNeeded):
        wrapped.step(np.zeros(wrapped.action_space.shape, dtype=np.float32))
    wrapped.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        wrapped.step(np.full(wrapped.action_space.shape, np.nan, dtype=np.float32))
    env.close()


def test_walking_reward_terms_have_their_known_values():
    """Each term against numbers worked out by hand from the info the env gives (not the formula again)."""
    env = WalkingReward(
        make_env(), target_speed=1.2, speed_weight=2.0, alive_bonus=0.5, fall_penalty=7.0, energy_weight=0.1
    )
    env.reset(seed=0)
    weight = env.unwrapped.total_mass * 9.81
    assert weight == pytest.approx(41.0 * 9.81, rel=0.05)  # the body's 41 kg

    def terms(v: float, power: float, fell: bool) -> tuple[float, tuple]:
        return env.task.reward_terms(v, not fell, fell, power)

    # Speed 0 (standing): tracking 2 x (1 - 1.2 / 1.2) = 0; at 0.6 m/s: 2 x (1 - 0.6 / 1.2) = 1; at 1.2: 2 (best);
    # at 2.4: 0 again (too fast costs as much as standing); at 1.5: 1.5.
    for v, tracking in ((0.0, 0.0), (0.6, 1.0), (1.2, 2.0), (2.4, 0.0), (1.5, 1.5)):
        assert terms(v, 0.0, False)[1][0] == pytest.approx(tracking)
    # Energy: 0.1 x power / (m g); a power of m g x 1 m/s gives 0.1. Walking at 1.2 m/s on it: 2 + 0.5 - 0.1.
    reward, (tracking, alive, energy, fall) = terms(1.2, weight, False)
    assert (tracking, alive, energy, fall) == (pytest.approx(2.0), 0.5, pytest.approx(0.1), 0.0)
    assert reward == pytest.approx(2.4)
    # A fall: no alive bonus, the penalty once: 2 + 0 - 0.1 - 7.
    reward, (_, alive, _, fall) = terms(1.2, weight, True)
    assert (alive, fall, reward) == (0.0, 7.0, pytest.approx(-5.1))
    env.close()


def test_walking_reward_in_an_episode_is_its_terms_and_a_fall_is_penalised():
    env = WalkingReward(
        make_env(), target_speed=1.2, speed_weight=2.0, alive_bonus=0.5, fall_penalty=7.0, energy_weight=0.1
    )
    env.reset(seed=0)
    terminated = truncated = False
    info: dict = {}
    steps, rewards = 0, []
    while not (terminated or truncated) and steps < 400:  # zero actions: the body falls within a few seconds
        _, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
        steps += 1
        rewards.append(reward)
        total = info["reward_tracking"] + info["reward_alive"] - info["reward_energy"] - info["reward_fall"]
        assert reward == pytest.approx(total)
    assert terminated, "a humanoid with zero pd targets and offsets should fall"
    assert info["reward_fall"] == 7.0 and info["reward_alive"] == 0.0
    # The last step pays the penalty once (tracking at most 2, so the step's reward is below 2 - 7).
    assert rewards[-1] < -5.0 and all(r > -5.0 for r in rewards[:-1])
    env.close()


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"target_speed": 0.0}, "target_speed"), ({"fall_penalty": -1}, "fall_penalty"), ({"alive_bonus": "x"}, "alive")],
)
def test_walking_reward_bad_arguments(kwargs, name):
    env = make_env()
    with pytest.raises(ValueError, match=name):
        WalkingReward(env, **kwargs)
    env.close()
