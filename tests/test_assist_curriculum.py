"""AssistCurriculum on real PyBullet envs and real SB3 / tree agents: it lowers the aid when its
criterion holds, never below 0, raises it on a collapse, keeps its level in the saved model, and
reaches the envs through SubprocVecEnv and wrappers."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3 import DQN, PPO
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import humanoid_walk_env  # noqa: F401
from humanoid_walk_env.assist_curriculum import STATE_ATTRIBUTE, AssistCurriculum, ExplorationBoost
from humanoid_walk_env.wrappers import PostureActions

# Any episode meets this criterion (no length or speed asked): every window lowers the aid.
ALWAYS = {"min_episode_length": 0, "min_velocity": -100.0, "velocity_fraction": 0.0, "window": 1}


def _short_env(steps: int = 20, postures: bool = False):
    env = gym.make("humanoid_walk_env:HumanoidWalk-v0", balance_assist=True, max_episode_steps=steps)
    return PostureActions(env, decision_interval=5) if postures else env


def _ppo(venv) -> PPO:
    return PPO("MlpPolicy", venv, n_steps=64, batch_size=32, n_epochs=1, seed=0, device="cpu")


def test_lowers_by_its_factor_when_the_criterion_holds_and_goes_to_zero_below_the_floor(tmp_path):
    venv = DummyVecEnv([_short_env])
    curriculum = AssistCurriculum(factor=0.5, floor=200.0, save_path=str(tmp_path), **ALWAYS)
    model = _ppo(venv)
    model.learn(64 * 3, callback=curriculum)
    kps = [kp for _, kp in curriculum.state["history"]]
    # 1500 -> 750 -> 375 -> 187.5 < floor -> 0, then it stays at 0: never below.
    assert kps[:5] == [1500.0, 750.0, 375.0, 0.0, 0.0][: len(kps[:5])] and len(kps) >= 4
    assert min(kps) == 0.0 and all(kp >= 0.0 for kp in kps)
    assert curriculum.lowest_kp == 0.0
    assert venv.get_attr("assist_kp") == [curriculum.kp]
    assert venv.get_attr("assist_kd") == [curriculum.kp * 0.1]
    # The walker of every level it met is kept, with the curriculum's state at that moment.
    assert {p.name for p in tmp_path.iterdir()} >= {"assist_kp_1500.zip", "assist_kp_750.zip", "assist_kp_0.zip"}
    kept = PPO.load(tmp_path / "assist_kp_750.zip", device="cpu")
    assert getattr(kept, STATE_ATTRIBUTE)["kp"] == 750.0
    venv.close()


def test_does_not_lower_when_the_episodes_are_too_short():
    venv = DummyVecEnv([_short_env])
    curriculum = AssistCurriculum(min_episode_length=600, min_velocity=-100.0, window=1, patience=0)
    _ppo(venv).learn(128, callback=curriculum)
    assert curriculum.kp == 1500.0 and len(curriculum.state["history"]) == 1
    assert venv.get_attr("assist_kp") == [1500.0]
    venv.close()


def test_raises_the_aid_back_one_stage_on_a_collapse():
    venv = DummyVecEnv([_short_env])
    model = _ppo(venv)
    # Resume a curriculum that had reached kp 500 from 1500; its 20-step episodes are a collapse.
    setattr(model, STATE_ATTRIBUTE, {
        "kp": 500.0, "start_kp": 1500.0, "lowest_met_kp": 500.0, "stage": 3, "best_velocity": -math.inf,
        "stage_start": 0, "control_steps": 0, "history": [[0, 1500.0], [0, 500.0]],
    })  # fmt: skip
    curriculum = AssistCurriculum(factor=0.5, min_episode_length=600, window=1, patience=40, collapse_length=100)
    model.learn(64, callback=curriculum)
    assert curriculum.state["history"][2][1] == 1000.0  # 500 / 0.5: one stage up
    assert curriculum.kp <= 1500.0  # never above where it started
    venv.close()


def test_survives_save_and_load(tmp_path):
    venv = DummyVecEnv([_short_env])
    curriculum = AssistCurriculum(factor=0.5, floor=10.0, **ALWAYS)
    model = _ppo(venv)
    model.learn(64, callback=curriculum)
    reached = curriculum.kp
    assert reached < 1500.0
    model.save(tmp_path / "model.zip")
    fresh = DummyVecEnv([_short_env])
    assert fresh.get_attr("assist_kp") == [1500.0]
    loaded = PPO.load(tmp_path / "model.zip", env=fresh, device="cpu")
    assert getattr(loaded, STATE_ATTRIBUTE)["kp"] == reached
    resumed = AssistCurriculum(factor=0.5, floor=10.0, min_episode_length=10_000, window=1, patience=0)
    loaded.learn(8, callback=resumed, reset_num_timesteps=False)
    assert resumed.kp == reached and fresh.get_attr("assist_kp") == [reached]  # resumed at the same level
    assert resumed.state["history"] == curriculum.state["history"]
    venv.close()
    fresh.close()


def test_works_through_subprocesses_and_wrappers_with_dqn():
    venv = SubprocVecEnv([lambda: _short_env(postures=True)] * 2)
    curriculum = AssistCurriculum(factor=0.75, floor=10.0, exploration_boost=0.5, boost_steps=50, **ALWAYS)
    model = DQN("MlpPolicy", venv, learning_starts=10, seed=0, device="cpu", exploration_final_eps=0.02)
    model.learn(40, callback=curriculum)
    assert curriculum.kp < 1500.0
    # Each env switches at its own episode end; both have had one since the last lowering or will: at
    # least one runs at a lowered level, and none above the start.
    kps = venv.get_attr("assist_kp")
    assert all(kp <= 1500.0 for kp in kps) and min(kps) < 1500.0
    assert isinstance(model.exploration_schedule, ExplorationBoost)
    assert model.exploration_rate > 0.02  # the boost raised epsilon after the last lowering
    venv.close()


def test_works_with_the_tree_agent():
    from tree_agents import PartitionTreeQ

    venv = DummyVecEnv([lambda: _short_env(postures=True)])
    curriculum = AssistCurriculum(factor=0.5, floor=10.0, exploration_boost=0.3, **ALWAYS)
    model = PartitionTreeQ("TreeQPolicy", venv, seed=0)
    model.learn(30, callback=curriculum)
    assert curriculum.kp < 1500.0 and venv.get_attr("assist_kp") == [curriculum.kp]
    venv.close()


@pytest.mark.parametrize("factor", [0.0, 1.0, 1.5, -0.25, math.nan, "0.5"])
def test_factors_outside_zero_one_are_refused(factor):
    with pytest.raises(ValueError, match="factor"):
        AssistCurriculum(factor=factor)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [({"window": 0}, "window"), ({"floor": -1.0}, "floor"), ({"velocity_fraction": 1.5}, "velocity_fraction"),
     ({"exploration_boost": 2.0}, "exploration_boost"), ({"patience": -1}, "patience")],
)  # fmt: skip
def test_other_bad_settings_are_refused_by_name(kwargs, name):
    with pytest.raises(ValueError, match=name):
        AssistCurriculum(**kwargs)


def test_an_env_without_the_aid_is_refused():
    venv = DummyVecEnv([lambda: gym.make("humanoid_walk_env:HumanoidWalk-v0", max_episode_steps=20)])
    with pytest.raises(ValueError, match="no aid"):
        _ppo(venv).learn(8, callback=AssistCurriculum())
    venv.close()


def test_exploration_boost_fades_to_the_agents_own_schedule():
    boost = ExplorationBoost(lambda p: 0.05, boost=0.4, start=0.8, span=0.1)
    assert boost(0.8) == pytest.approx(0.4)
    assert boost(0.75) == pytest.approx(0.2)
    assert boost(0.6) == pytest.approx(0.05)
    assert np.isclose(boost(0.9), 0.4)  # before the change (a resumed run): the boost, not more
