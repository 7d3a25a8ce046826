"""AssistCurriculum on real PyBullet envs and real SB3 / tree agents: it lowers the aid when its
criterion holds, never below 0, raises it on a collapse, keeps its level in the saved model, and
reaches the envs through SubprocVecEnv and wrappers."""

from __future__ import annotations

import math

import gymnasium as gym
import pytest
from stable_baselines3 import DQN, PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import humanoid_walk_env  # noqa: F401
from humanoid_walk_env.wrappers import PostureActions
from humanoid_walk_sb3.assist_curriculum import STATE_ATTRIBUTE, AssistCurriculum, ExplorationBoost

# Any episode meets this criterion (no length or speed asked): every window lowers the aid.
ALWAYS = {"min_episode_length": 0, "min_velocity": -100.0, "velocity_fraction": 0.0, "window": 1}


def _short_env(steps: int = 20, postures: bool = False):
    env = gym.make("humanoid_walk_env:HumanoidWalk-v0", balance_assist=True, max_episode_steps=steps)
    return PostureActions(env, decision_interval=5) if postures else env


def _ppo(venv) -> PPO:
    return PPO("MlpPolicy", venv, n_steps=64, batch_size=32, n_epochs=1, seed=0, device="cpu")


class Record(BaseCallback):
    """Per step: the agent's step count, its exploration rate and the envs' aid kp."""

    def __init__(self) -> None:
        super().__init__()
        self.rows: list[tuple[int, float, list[float]]] = []

    def _on_step(self) -> bool:
        rate = float(getattr(self.model, "exploration_rate", math.nan))
        self.rows.append((self.model.num_timesteps, rate, list(self.training_env.get_attr("assist_kp"))))
        return True


def test_lowers_by_its_factor_when_the_criterion_holds_and_goes_to_zero_below_the_floor(tmp_path):
    venv = DummyVecEnv([_short_env])
    curriculum = AssistCurriculum(factor=0.5, floor=200.0, save_path=str(tmp_path), **ALWAYS)
    model = _ppo(venv)
    model.learn(64 * 3, callback=curriculum)
    kps = [kp for _, kp in curriculum.state["history"]]
    # 1500 -> 750 -> 375 -> 187.5 < floor -> 0, then it stays at 0 (met there, it has nowhere lower to go).
    assert kps == [1500.0, 750.0, 375.0, 0.0]
    assert curriculum.lowest_kp == 0.0
    assert venv.get_attr("assist_kp") == [curriculum.kp]
    assert venv.get_attr("assist_kd") == [curriculum.kp * 0.1]
    # The walker of every level it met is kept, with the curriculum's state at that moment.
    assert {p.name for p in tmp_path.iterdir()} >= {"assist_kp_1500.zip", "assist_kp_750.zip", "assist_kp_0.zip"}
    kept = PPO.load(tmp_path / "assist_kp_750.zip", device="cpu")
    assert getattr(kept, STATE_ATTRIBUTE)["kp"] == 750.0
    # kp 0's walker is the first that met the criterion there (one 20-step episode after the lowering),
    # not re-saved after every later episode at kp 0.
    reached_zero = curriculum.state["history"][-1][0]
    assert curriculum.state["control_steps"] >= reached_zero + 60  # several episodes at kp 0 followed
    weaned = getattr(PPO.load(tmp_path / "assist_kp_0.zip", device="cpu"), STATE_ATTRIBUTE)
    assert weaned["kp"] == 0.0 and weaned["control_steps"] == reached_zero + 20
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
    model.learn(64 * 3, callback=curriculum)
    # 500 / 0.5: one stage up after patience, then 1000 / 0.5 = 2000 is capped at the start, 1500, and stays.
    assert [kp for _, kp in curriculum.state["history"]] == [1500.0, 500.0, 1000.0, 1500.0]
    assert venv.get_attr("assist_kp") == [1500.0]
    venv.close()


def test_a_resumed_learn_keeps_the_running_episodes_gains_to_its_end():
    """A second ``learn`` (reset_num_timesteps=False) does not reset the envs: the new level waits for the
    running episode's end (it used to be set at once, mid-episode)."""
    venv = DummyVecEnv([_short_env])
    model = _ppo(venv)
    model.learn(64)
    left = 20 - venv.get_attr("_elapsed_steps")[0]
    assert 0 < left < 20  # mid-episode (20-step episodes, the random policy may fall sooner: at most left)
    setattr(model, STATE_ATTRIBUTE, {
        "kp": 500.0, "start_kp": 1500.0, "lowest_met_kp": 500.0, "stage": 3, "best_velocity": -math.inf,
        "stage_start": 0, "control_steps": 0, "history": [[0, 1500.0], [0, 500.0]],
    })  # fmt: skip
    record = Record()
    curriculum = AssistCurriculum(min_episode_length=10_000, window=1, patience=0)
    model.learn(64, callback=[curriculum, record], reset_num_timesteps=False)
    kps = [kp[0] for _, _, kp in record.rows]
    # The running episode keeps 1500 to its end (its last step's callback switches the env), then 500.
    switch = kps.index(500.0)
    assert 0 < switch < left and kps[:switch] == [1500.0] * switch and set(kps[switch:]) == {500.0}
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
    start = curriculum.state["boost_start_step"]
    assert 0 < start <= model.num_timesteps  # agent steps (both envs') at the last lowering
    # DQN sets epsilon after each step, from the steps taken so far.
    faded = 0.5 * max(0.0, 1.0 - (model.num_timesteps - start) / 50)
    assert model.exploration_rate == pytest.approx(max(faded, 0.02))
    assert model.exploration_rate > 0.3
    venv.close()


def test_the_boost_counts_nn_delayed_q_steps_and_survives_save_and_load(tmp_path):
    """NNDelayedQ's schedule runs on phase 2's own progress; the boost used to be set in the whole run's
    progress and lasted about twice its steps there. It was also lost on save and load."""
    from tree_agents import NNDelayedQ
    from tree_agents.nn_delayed_q import wrap_for_nn_delayed_q

    def env():
        return wrap_for_nn_delayed_q("HumanoidWalk-v0", balance_assist=True, max_episode_steps=20)

    venv = DummyVecEnv([env])
    model = NNDelayedQ("NNDelayedQPolicy", venv, seed=0, walking_metrics=False, imitation_chunk_size=10)
    # One lowering, at the first episode's end (step 20, in phase 2): 1500 * 0.5 < floor 1000 -> 0.
    curriculum = AssistCurriculum(factor=0.5, floor=1000.0, exploration_boost=0.5, boost_steps=10, **ALWAYS)
    record = Record()
    model.learn(100, callback=[curriculum, record], imitation_fraction=0.05)
    assert [kp for _, kp in curriculum.state["history"]] == [1500.0, 0.0]
    assert curriculum.state["boost_start_step"] == 20
    rate = {n: r for n, r, _ in record.rows}  # the rate each step was taken with (set before the step)
    assert rate[21] == pytest.approx(0.5)
    assert rate[26] == pytest.approx(0.5 * (1 - 5 / 10))
    assert all(rate[n] <= 0.2 for n in range(31, 101)), [rate[n] for n in range(31, 41)]  # faded: the base
    # Saved mid-boost (boost_steps 1000 now), loaded, resumed: the boost is back.
    curriculum.state["boost"] = [0.5, 1000]
    curriculum._install_boost()
    curriculum._save_state()
    model.save(tmp_path / "m.zip")
    loaded = NNDelayedQ.load(tmp_path / "m.zip", env=DummyVecEnv([env]))
    assert not isinstance(loaded.exploration_schedule, ExplorationBoost)  # the agent rebuilds its schedule
    record = Record()
    never = AssistCurriculum(min_episode_length=10_000, window=1)
    loaded.learn(10, callback=[never, record], reset_num_timesteps=False)
    assert isinstance(loaded.exploration_schedule, ExplorationBoost)
    first_step, first_rate, _ = record.rows[0]
    assert first_rate == pytest.approx(0.5 * (1 - (first_step - 1 - 20) / 1000))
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


def _base_schedule(progress_remaining: float) -> float:
    return 0.05 * progress_remaining


def test_exploration_boost_fades_over_agent_steps_to_the_agents_own_schedule():
    steps = [100]
    boost = ExplorationBoost(_base_schedule, boost=0.4, start_step=100, steps=10, clock=lambda: steps[0])
    assert boost(1.0) == pytest.approx(0.4) and boost(0.1) == pytest.approx(0.4)  # progress does not fade it
    steps[0] = 105
    assert boost(0.5) == pytest.approx(0.2)
    steps[0] = 200
    assert boost(1.0) == pytest.approx(0.05) and boost(0.5) == pytest.approx(0.025)
    steps[0] = 90
    assert boost(1.0) == pytest.approx(0.4)  # before the change (a resumed run): the boost, not more
    import pickle

    assert pickle.loads(pickle.dumps(boost))(1.0) == pytest.approx(0.05)  # the clock is not pickled: the base
