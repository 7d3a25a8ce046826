"""The intervals over seeds: IQM with a percentile bootstrap, stratified by task (stats.py), checked
against exact enumeration of every resample, and the tables and plots that use them."""

import itertools
import math

import numpy as np
import pytest

from humanoid_walk_cli.stats import INTERVAL_NOTE, bootstrap_ci, iqm, stratified_bootstrap_ci


def test_iqm_is_the_mean_of_the_middle_half():
    assert iqm([3.0, 1.0, 2.0]) == pytest.approx(2.0)  # n = 3: nothing cut, the mean
    assert iqm([1.0, 2.0, 3.0, 100.0]) == pytest.approx(2.5)  # one value cut from each end
    assert iqm([0, 1, 2, 3, 4, 5, 6, 7]) == pytest.approx(3.5)  # two cut from each end
    np.testing.assert_allclose(iqm(np.array([[1.0, 10.0], [3.0, 30.0]]), axis=0), [2.0, 20.0])


def exact_quantiles(values, q):
    """Every one of the n^n equally likely resamples, enumerated: the bootstrap's exact distribution."""
    stats = [iqm(np.array(s)) for s in itertools.product(values, repeat=len(values))]
    return np.quantile(stats, q, method="inverted_cdf")  # the discrete distribution's own quantiles


@pytest.mark.parametrize("values", [[0.1, 0.9], [0.2, 1.1, 1.4], [0.0, 0.5, 0.6, 2.0]])
def test_bootstrap_matches_the_exact_resample_distribution(values):
    point, low, high = bootstrap_ci(values, n_resamples=40_000, seed=1)
    exact_low, exact_high = exact_quantiles(values, [0.025, 0.975])
    assert point == pytest.approx(iqm(values))
    span = max(values) - min(values)
    assert low == pytest.approx(exact_low, abs=0.03 * span) and high == pytest.approx(exact_high, abs=0.03 * span)
    assert min(values) <= low <= point <= high <= max(values)  # never wider than the seeds themselves


def test_two_seeds_span_the_seeds_not_a_t_interval():
    _, low, high = bootstrap_ci([0.4, 1.2])
    assert (low, high) == (pytest.approx(0.4), pytest.approx(1.2))  # a t-interval: 0.8 +- 5.1


def test_one_seed_has_no_interval_and_nans_are_dropped():
    point, low, high = bootstrap_ci([0.7])
    assert point == 0.7 and math.isnan(low) and math.isnan(high)
    point, low, _ = bootstrap_ci([math.nan, 0.5, 0.5])
    assert point == 0.5 and low == 0.5
    assert all(math.isnan(v) for v in bootstrap_ci([math.nan, math.nan]))


def test_curves_use_the_same_resampled_seeds_at_every_point():
    curves = np.array([[0.0, 1.0, 2.0], [1.0, 2.0, 3.0]])  # seed 1 = seed 0 + 1 everywhere
    point, low, high = bootstrap_ci(curves)
    np.testing.assert_allclose(point, [0.5, 1.5, 2.5])
    np.testing.assert_allclose(high - low, [1.0, 1.0, 1.0])


def test_stratified_resampling_stays_within_each_task():
    # Two tasks with no spread inside: every stratified resample pools one 0 and one 10, so the
    # interval is a point; an unstratified bootstrap over the pool would spread from 0 to 10.
    point, low, high = stratified_bootstrap_ci([[0.0], [10.0]])
    assert point == low == high == pytest.approx(5.0)


def test_bad_arguments_raise_value_errors_naming_them():
    with pytest.raises(ValueError, match="confidence"):
        bootstrap_ci([1.0, 2.0], confidence=1.5)
    with pytest.raises(ValueError, match="n_resamples"):
        bootstrap_ci([1.0, 2.0], n_resamples=10)
    with pytest.raises(ValueError, match="strata"):
        stratified_bootstrap_ci([])


def test_the_results_table_says_which_interval(tmp_path):
    from humanoid_walk_cli.records import RunSummary
    from humanoid_walk_cli.results import markdown, rows, write_csv

    assert "IQM" in INTERVAL_NOTE and "bootstrap" in INTERVAL_NOTE and "Student" not in INTERVAL_NOTE
    runs = [
        RunSummary(algo="tree-q", env_id="HumanoidWalk-v0", seed=seed, control_steps=100, agent_steps=20,
                   wall_time=1.0, interrupted=False, final_velocity=v, train={},
                   evaluation={"forward_velocity": v}, model_path=None)
        for seed, v in enumerate((0.4, 1.2))
    ]
    table = rows(runs, {"tree-q": "tree Q"})
    text = markdown(table)
    assert "0.80 [0.40, 1.20]" in text and INTERVAL_NOTE in text
    write_csv(table, tmp_path / "r.csv")
    header = (tmp_path / "r.csv").read_text().splitlines()[0]
    assert "final_velocity_iqm" in header and "final_velocity_ci_low" in header and "ci95" not in header
