"""PartitionTreeQ: it learns, bootstraps correctly, and behaves as an SB3 algorithm."""

from __future__ import annotations

import csv
import pathlib

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.wrappers import TimeLimit
from stable_baselines3 import DQN
from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback, EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.logger import configure
from stable_baselines3.common.monitor import Monitor

from tree_agents import PartitionTreeQ
from tree_agents.partition_tree import GrowthRule
from tree_agents.tree_q import TreeQTable
from tree_agents.tree_q.hyperparams import tree_q_hyperparams

# The defaults learn CartPole in a test-sized budget: 10,000 steps give greedy returns of 210, 362
# and 158 on seeds 0, 1, 2 (random: about 22); docs/tree_agent.md reports the margin asserted here.
CARTPOLE_STEPS = 10_000
CARTPOLE_MARGIN = 150.0


class _Countdown(gym.Env):
    """A constant observation, reward 1 per step; ends after ``length`` steps by termination
    (``terminate=True``) or never by itself (wrapped in a TimeLimit, it is truncated)."""

    observation_space = spaces.Box(-1.0, 1.0, (1,), np.float32)
    action_space = spaces.Discrete(1)

    def __init__(self, length: int, terminate: bool) -> None:
        self.length, self.terminate, self.t = length, terminate, 0

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.t = 0
        return np.zeros(1, np.float32), {}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict]:
        self.t += 1
        return np.zeros(1, np.float32), 1.0, self.terminate and self.t >= self.length, False, {}


class _Named(gym.Wrapper):
    observation_names = ("cart_x", "cart_v", "pole_angle", "pole_omega")


def _random_score(n_episodes: int = 30) -> float:
    env = gym.make("CartPole-v1")
    env.action_space.seed(123)
    returns = []
    for episode in range(n_episodes):
        env.reset(seed=1000 + episode)
        total, done = 0.0, False
        while not done:
            _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            total += float(reward)
            done = terminated or truncated
        returns.append(total)
    return float(np.mean(returns))


def test_defaults_learn_cartpole_far_above_random() -> None:
    random_score = _random_score()
    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=0)
    model.learn(CARTPOLE_STEPS)
    eval_env = Monitor(gym.make("CartPole-v1"))
    eval_env.reset(seed=123)
    trained, _ = evaluate_policy(model, eval_env, n_eval_episodes=10)
    assert model.table is not None and model.table.n_leaves > 1
    assert random_score < 30 and trained > CARTPOLE_MARGIN, (trained, random_score)


@pytest.mark.parametrize("n_step", [1, 3])
def test_bootstraps_on_truncation_not_on_termination(n_step: int) -> None:
    # Without replay, whose extra steps on the one state would only add noise to the fixed point.
    gamma, kw = 0.9, dict(learning_rate=0.05, exploration_initial_eps=0.0, exploration_final_eps=0.0, replay_size=0)
    truncated = PartitionTreeQ("TreeQPolicy", TimeLimit(_Countdown(3, False), 3), gamma=gamma, n_step=n_step, **kw)
    truncated.learn(2000)
    terminated = PartitionTreeQ("TreeQPolicy", _Countdown(3, True), gamma=gamma, n_step=n_step, **kw)
    terminated.learn(2000)
    assert truncated.table is not None and terminated.table is not None
    # Cut by a time limit, the state's future goes on: Q -> 1 / (1 - gamma).
    assert truncated.table.q[0, 0] == pytest.approx(1 / (1 - gamma), rel=0.05)
    # Terminating after 3 steps: the fixed point of the three targets seen per episode.
    if n_step == 1:
        expected = 3 / (3 - 2 * gamma)  # Q = (2 (1 + gamma Q) + 1) / 3
    else:
        expected = (3 + 2 * gamma + gamma**2) / 3  # three Monte-Carlo returns
    assert terminated.table.q[0, 0] == pytest.approx(expected, rel=0.05)


def test_save_load_gives_identical_actions(tmp_path: pathlib.Path) -> None:
    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=1)
    model.learn(3000)
    path = tmp_path / "tree_q.zip"
    model.save(path)
    loaded = PartitionTreeQ.load(path, env=make_vec_env("CartPole-v1", n_envs=1))
    obs = np.random.default_rng(0).normal(scale=[1.0, 1.0, 0.1, 1.0], size=(500, 4)).astype(np.float32)
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    assert loaded.table is not None and model.table is not None
    assert loaded.table.n_leaves == model.table.n_leaves > 1
    np.testing.assert_array_equal(loaded.table.q, model.table.q)
    assert (loaded.n_step, loaded.inherit_q, loaded.rule) == (model.n_step, model.inherit_q, model.rule)
    loaded.learn(500, reset_num_timesteps=False)  # and training goes on from there
    assert loaded.num_timesteps >= 3500


def test_vecenv_of_two_envs() -> None:
    env = make_vec_env("CartPole-v1", n_envs=2, seed=0)
    model = PartitionTreeQ("TreeQPolicy", env, seed=0)
    model.learn(2000)
    assert model.num_timesteps == 2000
    assert model.table is not None and model.table.n_leaves > 1
    actions, _ = model.predict(env.reset(), deterministic=True)
    assert actions.shape == (2,)


def test_callback_returning_false_stops_training() -> None:
    class StopAt(BaseCallback):
        def _on_step(self) -> bool:
            return self.n_calls < 25

    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=0)
    model.learn(5000, callback=StopAt())
    assert model.num_timesteps == 25


def test_eval_and_checkpoint_callbacks(tmp_path: pathlib.Path) -> None:
    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=0)
    eval_cb = EvalCallback(
        Monitor(gym.make("CartPole-v1")), eval_freq=500, n_eval_episodes=2, log_path=str(tmp_path), verbose=0
    )
    ckpt_cb = CheckpointCallback(save_freq=500, save_path=str(tmp_path), name_prefix="tq")
    model.learn(1500, callback=[eval_cb, ckpt_cb])
    assert len(np.load(tmp_path / "evaluations.npz")["results"]) == 3
    saved = sorted(tmp_path.glob("tq_*_steps.zip"))
    assert len(saved) == 3
    assert PartitionTreeQ.load(saved[-1]).table is not None


def test_logs_under_sb3_keys(tmp_path: pathlib.Path) -> None:
    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=0, exploration_final_eps=0.1)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(3000, log_interval=1)
    with open(tmp_path / "progress.csv") as f:
        rows = list(csv.DictReader(f))
    keys = set(rows[0])
    wanted = {"rollout/ep_rew_mean", "time/fps", "train/n_leaves", "train/depth", "train/td_error", "train/epsilon"}
    assert wanted <= keys
    assert float(rows[-1]["train/epsilon"]) == pytest.approx(0.1)
    assert int(rows[-1]["train/n_leaves"]) > 1


def test_random_tie_breaking_and_deterministic_predict() -> None:
    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", exploration_initial_eps=0.0, exploration_final_eps=0.0)
    obs = np.zeros((200, 4), np.float32)  # one state, an all-zero Q-row: every action ties
    explored, _ = model.predict(obs, deterministic=False)
    assert set(explored.tolist()) == {0, 1}
    greedy, _ = model.predict(obs, deterministic=True)
    assert set(greedy.tolist()) == {0}
    single, _ = model.predict(obs[0], deterministic=True)
    assert np.ndim(single) == 0


def test_export_text_uses_the_envs_observation_names() -> None:
    model = PartitionTreeQ("TreeQPolicy", _Named(gym.make("CartPole-v1")), seed=0)
    model.learn(2000)
    text = model.export_text()
    assert model.table is not None and model.table.n_leaves > 1
    assert any(name in text for name in _Named.observation_names)
    assert "x[" not in text
    assert text.count("state ") == model.table.n_leaves


def _table_after_one_split(inherit_q: bool) -> TreeQTable:
    """Twenty examples of action 0 whose targets step at x = 0: the 20th makes the leaf split."""
    table = TreeQTable(1, 2, GrowthRule(min_samples_split=20), buffer_size=40, inherit_q=inherit_q)
    table.q[0, 1] = 3.0  # action 1 has no examples: what do the children make of its value?
    for x in np.linspace(-1, 1, 20)[np.random.default_rng(0).permutation(20)]:
        table.update(np.array([x]), action=0, target=-1.0 if x < 0 else 5.0, alpha=0.1)
    assert table.n_leaves == 2
    return table


def test_inherit_q_reestimates_children_from_their_examples() -> None:
    table = _table_after_one_split(inherit_q=True)
    left, right = table.tree.apply(np.array([[-0.5], [0.5]]))
    assert table.q[left, 0] == pytest.approx(-1.0) and table.q[right, 0] == pytest.approx(5.0)
    assert table.q[left, 1] == table.q[right, 1] == 3.0
    assert table.buffers.count(left * 2) == table.buffers.count(right * 2) == 10


def test_paper_setting_throws_the_parent_away() -> None:
    table = _table_after_one_split(inherit_q=False)
    assert np.all(table.q[:2] == 0.0)
    assert table.buffers.count(0) == table.buffers.count(2) == 0


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"min_samples_split": 1}, "min_samples_split"),
        ({"n_step": 0}, "n_step"),
        ({"gamma": 1.5}, "gamma"),
        ({"criterion": "gini"}, "criterion"),
        ({"exploration_final_eps": 2.0}, "exploration_final_eps"),
        ({"buffer_size": 3}, "buffer_size"),
        ({"max_leaves": 0}, "max_leaves"),
        ({"learning_rate": 0.0}, "learning_rate"),
    ],
)
def test_rejects_bad_arguments(kwargs: dict, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        PartitionTreeQ("TreeQPolicy", "CartPole-v1", **kwargs)


def test_rejects_a_continuous_action_space() -> None:
    with pytest.raises(ValueError, match="Discrete"):
        PartitionTreeQ("TreeQPolicy", "Pendulum-v1")


def test_load_rejects_corrupt_and_foreign_files(tmp_path: pathlib.Path) -> None:
    corrupt = tmp_path / "corrupt.zip"
    corrupt.write_bytes(b"this is not a zip archive" * 10)
    with pytest.raises(ValueError, match="not a readable"):
        PartitionTreeQ.load(corrupt)
    foreign = tmp_path / "dqn.zip"
    DQN("MlpPolicy", "CartPole-v1", learning_starts=10).save(foreign)
    with pytest.raises(ValueError, match="not a PartitionTreeQ model"):
        PartitionTreeQ.load(foreign)


def test_zoo_hyperparams_are_valid_model_arguments() -> None:
    for env_id in ("HumanoidWalk-v0", "HumanoidWalkSlippery-v0"):
        kwargs = tree_q_hyperparams(env_id)
        assert "n_timesteps" not in kwargs and "policy" not in kwargs
        PartitionTreeQ("TreeQPolicy", "CartPole-v1", **kwargs)  # every key is an accepted argument
    with pytest.raises(ValueError, match="env_id"):
        tree_q_hyperparams("CartPole-v1")  # the defaults are CartPole's: no entry of its own
    with pytest.raises(ValueError, match="env_id"):
        tree_q_hyperparams("NoSuchEnv-v0")
