"""NNDelayedQ's DAgger imitation: its arguments, its mixing (round i: the nets drive with probability
1 - beta_decay ** i, none in the paper's plain imitation), and the teacher's labels on the states the nets reached.
Real PyBullet, CI-sized budgets."""

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from tree_agents.nn_delayed_q import NNDelayedQ


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"imitation": "dagged"}, "imitation"),
        ({"imitation": "dagger", "dagger_rounds": 0}, "dagger_rounds"),
        ({"imitation": "dagger", "dagger_rounds": 2.5}, "dagger_rounds"),
        ({"imitation": "dagger", "beta_decay": 1.0}, "beta_decay"),
        ({"imitation": "dagger", "beta_decay": -0.1}, "beta_decay"),
        ({"imitation": "dagger", "beta_decay": "half"}, "beta_decay"),
    ],
)
def test_bad_dagger_arguments_raise_value_errors_naming_them(kwargs, argument):
    with pytest.raises(ValueError, match=argument):
        NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", **kwargs)


def test_dagger_rounds_hand_the_nets_their_share_and_plain_imitation_none():
    common = {"seed": 0, "imitation_chunk_size": 200, "imitation_gradient_steps": 50, "walking_metrics": False}
    dagger = NNDelayedQ(
        "NNDelayedQPolicy", "HumanoidWalk-v0", imitation="dagger", dagger_rounds=3, beta_decay=0.5, **common
    )
    dagger.learn(900, imitation_fraction=1.0)
    planned = [p for p, _ in dagger.dagger_shares]
    measured = [m for _, m in dagger.dagger_shares]
    np.testing.assert_allclose(planned, [0.0, 0.5, 0.75])
    np.testing.assert_allclose(measured, planned, atol=0.1)  # 300 control steps a round
    assert measured[0] == 0.0  # round 0 is the paper's data: the teacher alone
    # Chunks of 200 examples, and a refit on the aggregate at each round's end (300, 600, 900).
    assert [t for t, _, _ in dagger.imitation_history] == [200, 300, 500, 600, 800, 900]
    plain = NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", **common)
    plain.learn(300, imitation_fraction=1.0)
    assert plain._training_env.nets_steps == 0 and plain.dagger_shares == []


def test_the_teacher_labels_the_states_the_nets_reach():
    from baselines import BalancedGait

    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    model = NNDelayedQ(
        "NNDelayedQPolicy", env, teacher="balanced", commands="sustainable", decision_interval=10,
        net_inputs="balance", hidden_sizes=(8,), seed=0, walking_metrics=False,
    )  # fmt: skip
    train = model._train_env()
    obs = train.start(model.get_env().reset())
    train.record, train.nets_share = True, 1.0
    state = train.state
    plain_obs = np.asarray(train._obs)
    _, _, _, infos = train.step(np.array([0]))
    # The first control step: the nets drove it, and its label is the teacher's own action in that state.
    teacher = model.actor.step(plain_obs, state, np.array([0]), np.zeros(1, dtype=bool)).actions[0]
    nets = model.actor.step(plain_obs, state, np.array([0]), np.ones(1, dtype=bool)).actions[0]
    assert infos[0]["nets_drove"].all()
    np.testing.assert_array_equal(infos[0]["controller_actions"][0], teacher)
    np.testing.assert_array_equal(infos[0]["controller_observations"][0], obs[0])
    assert np.abs(nets[model.joint_index] - teacher[model.joint_index]).max() > 1e-3  # untrained nets differ
