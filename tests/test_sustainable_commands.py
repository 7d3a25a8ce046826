"""The learners' floor over BalancedGait (issue 18, item 3): the named command set whose command 0 is
BalancedGait itself on both v1 grounds, the walking reward under the commands, and per-action initial Q-values
(the bias toward command 0) in PartitionTreeQ and NNDelayedQ."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines.balanced_gait import BalancedGait
from baselines.gait_commands import BALANCED_COMMAND_SETS, wrap_gait_commands
from tree_agents import NNDelayedQ, PartitionTreeQ
from tree_agents.common import check_q_init
from tree_agents.nn_delayed_q.make_env import wrap_commands_for_nn_delayed_q
from tree_agents.partition_tree.rule import GrowthRule
from tree_agents.partition_tree.split import Split
from tree_agents.tree_q.table import TreeQTable


def make(env_id: str) -> gym.Env:
    return gym.make(env_id, **BalancedGait.env_kwargs())


# On the slippery ground BalancedGait starts with its defaults too (it senses the ground; commands are relative to
# the defaults' speed, which its law scales once it senses slip).
@pytest.mark.parametrize("env_id, speed", [("HumanoidWalk-v1", 1.0), ("HumanoidWalkSlippery-v1", 1.0)])
def test_sustainable_command_zero_is_balanced_gait_on_each_ground(env_id, speed):
    env = wrap_gait_commands(make(env_id), commands="sustainable", decision_interval=10)
    assert len(env.commands) == len(BALANCED_COMMAND_SETS["sustainable"])
    assert env.commands[0] == {"target_speed": speed, "step_offset": 0.0, "step_offset_lateral": 0.0}
    plain = make(env_id)
    gait = BalancedGait(plain)
    obs, _ = env.reset(seed=3)
    plain_obs, _ = plain.reset(seed=3)
    state, start = None, np.ones(1, dtype=bool)
    for _ in range(12):  # 2 s
        obs, *_ = env.step(0)
        for _ in range(10):
            action, state = gait.predict(plain_obs[None], state, start)
            start = np.zeros(1, dtype=bool)
            plain_obs, *_ = plain.step(action[0])
    np.testing.assert_array_equal(obs[: len(plain_obs)], plain_obs)
    env.close()
    plain.close()


def test_walking_reward_under_the_commands_sums_its_terms_and_charges_a_fall():
    reward = {"target_speed": 1.5, "alive_bonus": 0.5, "fall_penalty": 100.0}
    env = wrap_gait_commands(make("HumanoidWalk-v1"), commands="sustainable", decision_interval=10, reward=reward)
    env.reset(seed=0)
    _, r, terminated, _, info = env.step(0)
    assert not terminated and info["control_steps"] == 10 and info["reward_fall"] == 0.0
    # Ten control steps of tracking + alive, each below speed_weight + alive_bonus.
    assert 0.0 < r < 10 * 1.5
    # Command 3 reaches forward at the default speed: a slower walk than command 0's (same reset, same steps).
    env.reset(seed=0)
    fast = sum(env.step(0)[1] for _ in range(30))
    env.reset(seed=0)
    slow = sum(env.step(3)[1] for _ in range(30))
    assert slow < fast
    env.close()


def test_named_commands_and_reward_reject_bad_input():
    with pytest.raises(ValueError, match="commands"):
        wrap_gait_commands(make("HumanoidWalk-v1"), commands="fastest")
    with pytest.raises(ValueError, match="commands"):
        wrap_gait_commands(make("HumanoidWalk-v1"), controller="hand-coded", commands="sustainable")
    with pytest.raises(ValueError, match="reward"):
        wrap_gait_commands(make("HumanoidWalk-v1"), reward=5.0)
    with pytest.raises(ValueError, match="fall_penalty"):
        wrap_commands_for_nn_delayed_q(make("HumanoidWalk-v1"), reward={"fall_penalty": -1.0})


def test_q_init_checks():
    assert check_q_init(2) == 2.0
    assert check_q_init([0, -5.0], 2) == (0.0, -5.0)
    for bad in (float("nan"), [], [0.0, "a"], True):
        with pytest.raises(ValueError, match="q_init"):
            check_q_init(bad)
    with pytest.raises(ValueError, match=r"q_init.*4 of them"):
        check_q_init([0.0, 1.0], 4)


def test_tree_q_table_starts_every_leaf_from_the_q_init_row():
    row = [1.0, -1.0, 0.0]
    table = TreeQTable(2, 3, GrowthRule(min_samples_split=2, min_samples_leaf=1), buffer_size=4, inherit_q=False,
                       q_init=row)  # fmt: skip
    np.testing.assert_array_equal(table.q_values(np.zeros((1, 2))), [row])
    table.update(np.zeros(2), 1, target=5.0, alpha=0.5)
    assert table.q[0, 1] == pytest.approx(2.0)  # -1 + 0.5 * (5 - (-1))
    new = table.split_leaf(0, Split(feature=0, threshold=0.5, score=0.0, parent_score=1.0, n_left=1))
    np.testing.assert_array_equal(table.q[[0, new]], [row, row])  # no inheritance: both children restart
    table._reserve(40)  # the grown rows too
    np.testing.assert_array_equal(table.q[39], row)


def test_tree_q_q_init_per_action_sets_the_greedy_choice_of_fresh_states():
    env = wrap_gait_commands(make("HumanoidWalk-v1"), commands="sustainable", decision_interval=10)
    with pytest.raises(ValueError, match="q_init"):
        PartitionTreeQ("TreeQPolicy", env, q_init=[0.0, -1.0])
    model = PartitionTreeQ("TreeQPolicy", env, seed=0, q_init=[-1.0, 0.0, -1.0, -1.0])
    obs, _ = env.reset(seed=0)
    assert int(model.predict(obs, deterministic=True)[0]) == 1
    env.close()


def test_nn_delayed_q_per_action_q_init_starts_phase_two_from_the_row():
    env = wrap_commands_for_nn_delayed_q(make("HumanoidWalk-v1"), commands="sustainable", decision_interval=10)
    row = [0.0, -20.0, -20.0, -20.0]
    model = NNDelayedQ("NNDelayedQPolicy", env, seed=0, q_init=row, net_inputs="balance", hidden_sizes=(8,),
                       walking_metrics=False)  # fmt: skip
    np.testing.assert_array_equal(model.q_table[:, 0], np.broadcast_to(row, model.q_table[:, 0].shape))
    with pytest.raises(ValueError, match="q_init"):
        NNDelayedQ("NNDelayedQPolicy", env, q_init=[0.0, 1.0], walking_metrics=False)
    env.close()
