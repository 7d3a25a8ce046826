"""The pieces both tree agents share (tree_agents.common): exploration, schedules, argument checks."""

import numpy as np
import pytest

from tree_agents import NNDelayedQ, PartitionTreeQ
from tree_agents.common import (
    check_int,
    check_learning_rate,
    epsilon_greedy_actions,
    exploration_schedule,
    greedy_actions,
)


def test_greedy_breaks_ties_at_random_and_follows_the_maximum():
    rng = np.random.default_rng(0)
    picks = greedy_actions(np.zeros((3000, 3)), rng)
    counts = np.bincount(picks, minlength=3)
    assert np.all(counts > 850), counts
    q = np.array([[0.0, 2.0, 2.0], [5.0, 0.0, 1.0]])
    picks = np.array([greedy_actions(q, rng) for _ in range(200)])
    assert set(picks[:, 0]) == {1, 2} and set(picks[:, 1]) == {0}
    explore = epsilon_greedy_actions(np.tile([[9.0, 0.0, 0.0]], (3000, 1)), 0.3, rng)
    # Greedy 70 % of the time, plus a third of the random 30 %: 80 % action 0.
    assert 0.76 < np.mean(explore == 0) < 0.84


def test_a_zero_exploration_fraction_means_final_epsilon_throughout():
    schedule = exploration_schedule(1.0, 0.05, 0.0)
    assert schedule(1.0) == schedule(0.5) == schedule(0.0) == pytest.approx(0.05)
    decaying = exploration_schedule(1.0, 0.0, 0.5)
    assert decaying(1.0) == pytest.approx(1.0) and decaying(0.75) == pytest.approx(0.5)
    assert decaying(0.2) == pytest.approx(0.0)


def test_checks_name_the_argument():
    with pytest.raises(ValueError, match="learning_rate"):
        check_learning_rate(1.5)
    assert check_learning_rate(1.0) == 1.0
    assert check_int("n_step", 4.0, 1) == 4  # YAML may give a whole float
    with pytest.raises(ValueError, match="n_step"):
        check_int("n_step", 2.5, 1)


@pytest.mark.parametrize(
    ("kwargs", "accepted"),
    [
        ({"exploration_fraction": 0.0}, True),
        ({"exploration_fraction": 1.0}, True),
        ({"exploration_fraction": -0.1}, False),
        ({"exploration_fraction": 1.1}, False),
        ({"learning_rate": 1.0}, True),
        ({"learning_rate": 1.5}, False),
        ({"learning_rate": 0.0}, False),
        ({"gamma": 1.01}, False),
        ({"exploration_initial_eps": 1.2}, False),
    ],
)
def test_both_agents_judge_the_shared_arguments_alike(kwargs, accepted):
    name = next(iter(kwargs))
    makers = (
        lambda: PartitionTreeQ("TreeQPolicy", "CartPole-v1", **kwargs),
        lambda: NNDelayedQ("NNDelayedQPolicy", "HumanoidWalk-v0", walking_metrics=False, **kwargs),
    )
    for make in makers:
        if accepted:
            model = make()
            assert model.env is not None
            model.env.close()
        else:
            with pytest.raises(ValueError, match=name):
                make()
