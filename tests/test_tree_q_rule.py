"""PartitionTreeQ's learning rule: sound splits, bounded bookkeeping, per-env queues, propagation
state (traces, replay) that survives save/load. Each regression test here failed before its fix."""

from __future__ import annotations

import pathlib
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from stable_baselines3.common.vec_env import DummyVecEnv

from tree_agents import PartitionTreeQ
from tree_agents.partition_tree import ExampleBuffers, GrowthRule, Split
from tree_agents.tree_q import TreeQTable


def test_ring_pointer_after_replace_still_overwrites_the_oldest() -> None:
    buffers = ExampleBuffers(n_features=1, buffer_size=4)
    for k in range(6):  # the ring wraps: it holds 2, 3, 4, 5, stored as [4, 5, 2, 3]
        buffers.add(0, np.array([float(k)]), float(k))
    buffers.replace(0, *buffers.get_ordered(0))
    buffers.add(0, np.array([6.0]), 6.0)
    # The oldest (2) must be the one overwritten; storage order would have dropped 4.
    assert sorted(buffers.get(0)[1].tolist()) == [3.0, 4.0, 5.0, 6.0]


def test_a_split_keeps_each_childs_newest_examples() -> None:
    """Through the table: after a split of a wrapped ring, the next example drops the oldest."""
    table = TreeQTable(1, 1, GrowthRule(min_samples_split=4, max_leaves=2), buffer_size=4)
    table.rule = GrowthRule(min_samples_split=4, max_leaves=1)  # fill without splitting
    for k in range(6):
        table.update(np.array([1.0 + k]), 0, float(k), alpha=0.0)
    table.rule = GrowthRule(min_samples_split=4, max_leaves=2)
    table.split_leaf(0, Split(feature=0, threshold=0.5, score=0.0, parent_score=1.0, n_left=0))
    right = 1  # every example (x >= 1) went right
    table.rule = GrowthRule(min_samples_split=4, max_leaves=1)
    table.update(np.array([10.0]), 0, 6.0, alpha=0.0)
    assert sorted(table.buffers.get(right)[1].tolist()) == [3.0, 4.0, 5.0, 6.0]


def _two_sided_table(split_prior: float, min_samples_leaf: int) -> TreeQTable:
    """Action 0 has 20 examples with targets -1 (x < 0) and 5 (x >= 0): the 20th splits the leaf.
    Action 1 has one example, an outlier of 100 on the right; its value before the split is 3."""
    rule = GrowthRule(min_samples_split=20, min_samples_leaf=min_samples_leaf)
    table = TreeQTable(1, 2, rule, buffer_size=40, split_prior=split_prior)
    table.update(np.array([0.9]), action=1, target=100.0, alpha=0.0)
    table.q[0, 1] = 3.0
    for x in np.linspace(-1, 1, 20)[np.random.default_rng(0).permutation(20)]:
        table.update(np.array([x]), action=0, target=-1.0 if x < 0 else 5.0, alpha=0.1)
    assert table.n_leaves == 2
    return table


def test_one_example_does_not_set_a_childs_value() -> None:
    table = _two_sided_table(split_prior=0.0, min_samples_leaf=2)
    left, right = table.tree.apply(np.array([[-0.5], [0.5]]))
    # Before the fix the right child's action-1 value was the single outlier, 100.
    assert table.q[right, 1] == table.q[left, 1] == 3.0
    assert table.q[left, 0] == pytest.approx(-1.0) and table.q[right, 0] == pytest.approx(5.0)


def test_child_values_shrink_toward_the_parent_by_their_count() -> None:
    table = _two_sided_table(split_prior=10.0, min_samples_leaf=1)
    left, right = table.tree.apply(np.array([[-0.5], [0.5]]))
    # Action 0's value at the split: 20 updates of alpha 0.1 toward the targets, in their order.
    parent = 0.0
    for x in np.linspace(-1, 1, 20)[np.random.default_rng(0).permutation(20)]:
        parent += 0.1 * ((-1.0 if x < 0 else 5.0) - parent)
    assert table.q[left, 0] == pytest.approx((10 * -1.0 + 10.0 * parent) / 20)
    assert table.q[right, 0] == pytest.approx((10 * 5.0 + 10.0 * parent) / 20)
    # One outlier against a prior worth ten examples moves the value a eleventh of the way.
    assert table.q[right, 1] == pytest.approx((100.0 + 10 * 3.0) / 11)


def test_refreshed_targets_use_the_current_values() -> None:
    table = TreeQTable(1, 1, GrowthRule(min_samples_split=4, max_leaves=1), buffer_size=8, refresh_targets=True)
    for x in (0.1, 0.2, 0.3):
        table.update(np.array([x]), 0, target=1.0, alpha=0.0, partial_return=1.0, discount=0.5, bootstrap_obs=[x])
    table.q[0, 0] = 10.0  # the bootstrap state's value has moved since the targets were stored
    table._refresh(0)
    np.testing.assert_allclose(table.buffers.get(0)[1], 1.0 + 0.5 * 10.0)


def test_td_error_record_stays_bounded_without_log_dumps() -> None:
    """No attribute but the tree (and the env, the policy that holds the tree and SB3's bounded episode
    buffer) grows with training: a TD-error record that kept every error grew tenfold here."""
    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=0)
    grows = {"table", "policy", "env", "ep_info_buffer"}

    def sizes() -> dict[str, int]:
        return {k: len(pickle.dumps(v)) for k, v in model.__dict__.items() if k not in grows}

    model.learn(300, log_interval=None)
    short = sizes()
    model.learn(3000, log_interval=None)
    assert model.table is not None and model.table.n_leaves > 1  # it did learn (the tree grew)
    assert sizes() == short


class _Constant(gym.Env):
    """Observation ``value`` and reward ``reward`` at every step; terminates after 3 steps."""

    observation_space = spaces.Box(-2.0, 2.0, (1,), np.float32)
    action_space = spaces.Discrete(1)

    def __init__(self, value: float, reward: float) -> None:
        self.value, self.reward, self.t = value, reward, 0

    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        super().reset(seed=seed)
        self.t = 0
        return np.full(1, self.value, np.float32), {}

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict]:
        self.t += 1
        return np.full(1, self.value, np.float32), self.reward, self.t >= 3, False, {}


def test_each_env_of_a_vecenv_keeps_its_own_n_step_queue() -> None:
    venv = DummyVecEnv([lambda: _Constant(-1.0, 0.0), lambda: _Constant(1.0, 1.0)])
    model = PartitionTreeQ("TreeQPolicy", venv, n_step=3, gamma=1.0, max_leaves=1, buffer_size=200)
    model.learn(60)
    assert model.table is not None
    X, y = model.table.buffers.get(0)
    # Env 0 earns nothing: every return from its states is 0. A shared queue would mix env 1's
    # rewards into them. Env 1's are the 3-, 2- and 1-step Monte-Carlo returns.
    assert set(y[X[:, 0] < 0].tolist()) == {0.0}
    assert set(y[X[:, 0] > 0].tolist()) == {1.0, 2.0, 3.0}


@pytest.mark.parametrize(
    "kwargs", [{"trace_lambda": 0.9, "n_step": 1}, {"replay_size": 500, "refresh_targets": True, "split_prior": 5.0}]
)
def test_save_load_keeps_traces_replay_and_queues(tmp_path: pathlib.Path, kwargs: dict) -> None:
    model = PartitionTreeQ("TreeQPolicy", "CartPole-v1", seed=0, **kwargs)
    model.learn(1500)
    path = tmp_path / "m.zip"
    model.save(path)
    loaded = PartitionTreeQ.load(path)
    for name in ("split_prior", "refresh_targets", "trace_lambda", "replay_size", "replay_updates", "n_step"):
        assert getattr(loaded, name) == getattr(model, name), name
    assert loaded.table is not None and model.table is not None
    np.testing.assert_array_equal(loaded.table.q, model.table.q)
    assert loaded.table.split_prior == model.table.split_prior
    assert (loaded.table.returns is None) == (model.table.returns is None)
    assert [list(map(lambda t: t[2], q)) for q in loaded._nstep.queues] == [
        list(map(lambda t: t[2], q)) for q in model._nstep.queues
    ]
    if model.replay is not None:
        assert loaded.replay is not None and len(loaded.replay) == len(model.replay) > 0
        np.testing.assert_array_equal(loaded.replay.obs, model.replay.obs)
        np.testing.assert_array_equal(loaded.replay.partial_returns, model.replay.partial_returns)
    if model._traces is not None:
        assert loaded._traces is not None
        assert [len(t) for t in loaded._traces.traces] == [len(t) for t in model._traces.traces]
        for a, b in zip(loaded._traces.traces, model._traces.traces):
            for (oa, aa), (ob, ab) in zip(a, b):
                np.testing.assert_array_equal(oa, ob)
                assert aa == ab


def test_q_lambda_traces_on_one_leaf_move_it_as_sequential_steps() -> None:
    """Five traced pairs aliased in one leaf (weights 0.9^k): 1 - prod(1 - alpha w_k) of the TD error, as
    five sequential steps; the summed steps, alpha * sum(w) = 1.84 of it, went past it."""
    from types import SimpleNamespace

    venv = DummyVecEnv([lambda: _Constant(0.5, 1.0)])
    model = PartitionTreeQ("TreeQPolicy", venv, trace_lambda=0.9, gamma=1.0, n_step=1, max_leaves=1)
    model.learn(3)  # builds the table and the traces
    assert model.table is not None and model._traces is not None
    model._traces.clear()
    model.table.q[:] = 0.0
    for _ in range(5):
        model._traces.push(0, np.array([0.5]), 0)
    model._credit_trace(0, SimpleNamespace(obs=np.array([0.5]), action=0), td=1.0, alpha=0.5, greedy=True)
    weights = 0.9 ** np.arange(1, 6)
    assert model.table.q[0, 0] == pytest.approx(1.0 - np.prod(1.0 - 0.5 * weights))
    assert model.table.q[0, 0] < 1.0
    # One pair alone in its cell moves by alpha * weight * td, exactly as before.
    model.table.q[:] = 0.0
    model._traces.clear()
    model._traces.push(0, np.array([0.5]), 0)
    model._credit_trace(0, SimpleNamespace(obs=np.array([0.5]), action=0), td=0.3, alpha=0.1, greedy=True)
    assert model.table.q[0, 0] == 0.1 * 0.3 * 0.9


def test_q_lambda_needs_one_step_returns() -> None:
    with pytest.raises(ValueError, match="trace_lambda"):
        PartitionTreeQ("TreeQPolicy", "CartPole-v1", trace_lambda=0.9, n_step=4)


def test_the_papers_preset_is_one_line() -> None:
    from humanoid_walk_cli.algos import get_algo
    from humanoid_walk_cli.parsing import UsageError
    from tree_agents.tree_q import PAPER_SETTINGS

    model = PartitionTreeQ.paper("TreeQPolicy", "CartPole-v1", gamma=0.9)
    assert (model.inherit_q, model.n_step, model.rule.min_samples_leaf, model.replay) == (False, 1, 1, None)
    assert model.gamma == 0.9  # the other arguments are the caller's
    spec = get_algo("tree-q")
    assert spec.with_preset({"preset": "paper", "n_step": 3}) == {**PAPER_SETTINGS, "n_step": 3}
    with pytest.raises(UsageError, match="preset"):
        spec.with_preset({"preset": "nope"})


def test_held_exploration_repeats_the_random_action() -> None:
    model = PartitionTreeQ(
        "TreeQPolicy", "CartPole-v1", seed=0, exploration_hold=1.5, exploration_initial_eps=1.0
    )
    model.exploration_rate = 1.0
    obs = np.zeros((1, 4))
    actions = np.array([model._explore_in_training(obs)[0] for _ in range(400)])
    # Plain epsilon-greedy at epsilon 1 changes action every other step; held actions far less often.
    assert np.mean(actions[1:] != actions[:-1]) < 0.35
    with pytest.raises(ValueError, match="exploration_hold"):
        PartitionTreeQ("TreeQPolicy", "CartPole-v1", exploration_hold=0.5)


def test_replayed_rows_on_one_cell_do_not_overshoot() -> None:
    table = TreeQTable(1, 1, GrowthRule(min_samples_split=20), buffer_size=40)
    # 50 rows on the one (leaf, action) at alpha 0.1: summed steps would move it 5x past the target.
    table.update_batch(np.zeros((50, 1)), np.zeros(50, dtype=np.int64), np.full(50, 10.0), alpha=0.1)
    assert table.q[0, 0] == pytest.approx(10.0 * (1 - 0.9**50))
