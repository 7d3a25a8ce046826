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
