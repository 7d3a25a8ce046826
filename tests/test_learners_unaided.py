"""The learners over the balance layer on v1 with no aid: ControllerCommandActions over BalancedGait, the
v1 YAML entries, PartitionTreeQ and NNDelayedQ (both phases) with BalancedGait. CI-sized budgets."""

from __future__ import annotations

import pathlib
import re

import gymnasium as gym
import numpy as np
import pytest
import yaml
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines.balanced_gait import BalancedGait
from baselines.gait_commands import BALANCED_COMMAND_SETS, balanced_commands, wrap_gait_commands
from tree_agents import NNDelayedQ, PartitionTreeQ
from tree_agents.nn_delayed_q.make_env import wrap_commands_for_nn_delayed_q

ROOT = pathlib.Path(__file__).parent.parent
V1_IDS = ("HumanoidWalk-v1", "HumanoidWalkSlippery-v1")
LEARNER_YAMLS = (
    "tree_agents/hyperparams/tree_q.yml",
    "baselines/hyperparams/dqn.yml",
    "tree_agents/hyperparams/nn_delayed_q.yml",
)


def make_v1(env_id: str = "HumanoidWalk-v1") -> gym.Env:
    return gym.make(env_id, **BalancedGait.env_kwargs())


@pytest.mark.parametrize("path", LEARNER_YAMLS)
def test_v1_entries_stand_on_balanced_gait_with_no_aid(path):
    entries = yaml.safe_load((ROOT / path).read_text())
    for env_id in V1_IDS:
        env_kwargs = dict(entries[env_id]["env_kwargs"])
        env_kwargs.pop("healthy_reward", None)  # an older reward for staying up (WalkingReward replaces it)
        assert env_kwargs == BalancedGait.env_kwargs(), (path, env_id)
        ((wrapper, kwargs),) = entries[env_id]["env_wrapper"][0].items()
        if wrapper.endswith("WalkingReward"):
            # NNDelayedQ acts on the plain env (the reward under it) and steers BalancedGait from its own arguments.
            entry = entries[env_id]
            kwargs = {"controller": entry["teacher"], "commands": entry["commands"], "reward": kwargs}
        else:
            assert wrapper.endswith("wrap_gait_commands")
        assert kwargs["controller"] == "balanced"
        # The floor (issue 18): command 0 is BalancedGait's own default on either ground, and a fall costs.
        assert kwargs["commands"] == "sustainable" and kwargs["reward"]["fall_penalty"] > 0


@pytest.mark.filterwarnings("ignore:.*infinity:UserWarning", "ignore:.*different from the unwrapped:UserWarning")
def test_balanced_gait_commands_pass_both_checkers():
    env = wrap_gait_commands(make_v1(), controller="balanced", decision_interval=5, append_phase=True)
    # The default set is the sustainable one (issue 21: the first default, WIDE_SPEEDS, had two known falls).
    assert env.commands == balanced_commands(env.controller, "sustainable")
    assert env.action_space == gym.spaces.Discrete(len(BALANCED_COMMAND_SETS["sustainable"]))
    assert env.observation_names[-4:] == (
        "command_target_speed", "command_step_offset", "command_step_offset_lateral", "cycle_phase"
    )  # fmt: skip
    gym_check_env(env, skip_render_check=True)
    sb3_check_env(env, warn=False)
    env.close()


def test_command_zero_is_balanced_gait_at_its_default_speed_and_walks_unaided():
    env = wrap_gait_commands(make_v1(), controller="balanced", decision_interval=10)
    assert env.commands[0] == {"target_speed": 1.0, "step_offset": 0.0, "step_offset_lateral": 0.0}
    plain = make_v1()
    gait = BalancedGait(plain)
    obs, _ = env.reset(seed=0)
    plain_obs, _ = plain.reset(seed=0)
    state, start = None, np.ones(1, dtype=bool)
    for _ in range(30):  # 5 s, no aid
        obs, _, terminated, _, info = env.step(0)
        assert not terminated
        for _ in range(10):
            action, state = gait.predict(plain_obs[None], state, start)
            start = np.zeros(1, dtype=bool)
            plain_obs, *_ = plain.step(action[0])
    np.testing.assert_array_equal(obs[: len(plain_obs)], plain_obs)  # the appended command follows
    assert info["x_position"] > 3.0
    env.close()
    plain.close()


def test_tree_q_learns_over_balanced_gait_and_splits_on_named_entries():
    env = wrap_gait_commands(make_v1(), controller="balanced", decision_interval=10)
    model = PartitionTreeQ("TreeQPolicy", env, seed=0, min_samples_split=10, min_samples_leaf=3, max_leaves=8)
    model.learn(150)
    text = model.export_text(decimals=2)
    assert model.table is not None and model.table.n_leaves > 1  # it split (8 leaves at this seed and budget)
    # Every test of the tree names an observation entry of the wrapped env.
    tests = re.findall(r"\|--- (\S+) (?:<|>=) ", text)
    assert len(tests) == 2 * (model.table.n_leaves - 1), text
    assert set(tests) <= set(env.observation_names), set(tests) - set(env.observation_names)
    assert text.count("state ") == model.table.n_leaves
    action, _ = model.predict(env.reset(seed=0)[0], deterministic=True)
    assert env.action_space.contains(int(action))


def test_nn_delayed_q_with_a_balanced_gait_teacher_runs_both_phases():
    env = wrap_commands_for_nn_delayed_q(make_v1(), controller="balanced", decision_interval=10)
    model = NNDelayedQ(
        "NNDelayedQPolicy",
        env,
        seed=0,
        net_inputs="balance",
        hidden_sizes=(16, 8),
        phase_encoding="sincos",
        imitation_chunk_size=1000,
        imitation_gradient_steps=200,
        delay=2,
        walking_metrics=False,
    )
    # The nets drive the six sagittal joints' pd targets and their torque offsets.
    assert model.joint_names[:6] == (
        "right_hip_y",
        "right_knee",
        "right_ankle_y",
        "left_hip_y",
        "left_knee",
        "left_ankle_y",
    )
    assert all(name.endswith("_offset") for name in model.joint_names[6:]) and len(model.joint_names) == 12
    model.learn(300, imitation_fraction=0.7)
    assert model.imitation_done and len(model.imitation_history) >= 2
    first, last = model.imitation_history[0][2], model.imitation_history[-1][2]
    moving = first > 1e-6  # a label the teacher never changes scores 0 at once
    assert np.all(last[moving] < first[moving])
    assert np.count_nonzero(model.q_table) > 0
    # The nets drove phase 2 in the agent's own training env; the env it acts on holds no controller of it.
    assert model._training_env.nets_share == 1.0 and not model.get_env().has_attr("controller")
