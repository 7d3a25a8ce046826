"""The held-out seed range: a named constant, and a refusal that names the argument."""

import pytest

from humanoid_walk_env.seeds import HELD_OUT_SEEDS, held_out_seeds, is_held_out, refuse_held_out


def test_held_out_range_is_fixed():
    assert (HELD_OUT_SEEDS.start, HELD_OUT_SEEDS.stop) == (90_000, 90_100)
    assert held_out_seeds(3) == [90_000, 90_001, 90_002]
    assert is_held_out(90_050) and not is_held_out(1000)


def test_refuse_held_out_names_the_argument():
    refuse_held_out([0, 1, 1000], "eval_seeds")  # tuning seeds pass
    with pytest.raises(ValueError, match=r"eval_seeds.*90001"):
        refuse_held_out([0, 90_001], "eval_seeds")
    with pytest.raises(ValueError, match="seed"):
        refuse_held_out(90_000, "seed")


def test_held_out_seeds_bad_count():
    with pytest.raises(ValueError, match="n must be"):
        held_out_seeds(0)


@pytest.mark.parametrize(
    ("seed", "names"),
    [(90_000, "training envs"), (90_099, "training envs"), (80_000, "evaluations"), (80_099, "evaluations")],
)
def test_a_tuning_study_refuses_the_held_out_seeds(seed, names):
    """humanoid-walk tune trains every trial on --seed.. and scores it on --seed + 10000: neither may be held out."""
    from humanoid_walk_cli.parsing import UsageError
    from humanoid_walk_cli.tune.objective import TuneConfig

    with pytest.raises(UsageError, match=rf"--seed \(the trials' {names}.*held-out"):
        TuneConfig("tree-q", "HumanoidWalk-v0", n_timesteps=10, seed=seed).check()
    TuneConfig("tree-q", "HumanoidWalk-v0", n_timesteps=10, seed=seed - 1000).check()  # 1000 lower: allowed


def test_train_refuses_a_best_model_chosen_on_held_out_seeds():
    """--eval-freq keeps the best model of its evaluations (reset seed --seed + 30000): a choice."""
    from humanoid_walk_cli.parsing import UsageError
    from humanoid_walk_cli.train import TrainConfig, prepare

    with pytest.raises(UsageError, match=r"--seed \(--eval-freq.*held-out.*90005"):
        prepare(TrainConfig("ppo", "HumanoidWalk-v1", seed=60_005, eval_freq=100))
    prepare(TrainConfig("ppo", "HumanoidWalk-v1", seed=60_005))  # no selection: the seed is the user's
    prepare(TrainConfig("ppo", "HumanoidWalk-v1", seed=3, eval_freq=100))


def test_the_robustness_protocols_headline_presets_measure_on_held_out_seeds():
    from humanoid_walk_cli.robustness.protocol import FULL, QUICK

    assert FULL.seeds == (90_000, 90_001, 90_002, 90_003, 90_004) and QUICK.seeds == (90_000, 90_001)
    assert all(is_held_out(s) for s in (*FULL.seeds, *QUICK.seeds))
