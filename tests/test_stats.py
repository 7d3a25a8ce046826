"""The intervals over seeds: below 5 seeds the seeds' range, called a range; from 5 seeds the IQM's
percentile bootstrap, stratified by task (stats.py), checked against exact enumeration of every resample;
and the tables that say which one they show."""

import itertools
import math

import numpy as np
import pytest

from humanoid_walk_cli.stats import (
    CI95,
    INTERVAL_NOTE,
    RANGE,
    bootstrap_ci,
    format_interval,
    interval_kind,
    iqm,
    seed_interval,
    stratified_bootstrap_ci,
)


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
    # The bootstrap itself (what tables show from 5 seeds), checked where every resample can be enumerated.
    point, low, high = bootstrap_ci(values, n_resamples=40_000, seed=1)
    exact_low, exact_high = exact_quantiles(values, [0.025, 0.975])
    assert point == pytest.approx(iqm(values))
    span = max(values) - min(values)
    assert low == pytest.approx(exact_low, abs=0.03 * span) and high == pytest.approx(exact_high, abs=0.03 * span)
    assert min(values) <= low <= point <= high <= max(values)  # never wider than the seeds themselves


def test_below_five_seeds_the_interval_is_the_range_and_is_called_one():
    # Two seeds: a percentile bootstrap gives [min, max] too, which covers the IQM about half the time, not 95%.
    for values in ([0.4, 1.2], [0.2, 1.1, 1.4], [0.0, 0.5, 0.6, 2.0]):
        point, low, high = seed_interval(values)
        assert point == pytest.approx(iqm(values)) and (low, high) == (min(values), max(values))
        assert interval_kind(len(values)) == RANGE
    assert format_interval(0.8, 0.4, 1.2, RANGE, 2) == "0.80 (range 0.40 to 1.20)"
    assert "95%" not in format_interval(0.8, 0.4, 1.2, interval_kind(2), 2)


def test_from_five_seeds_the_interval_is_the_stratified_bootstrap():
    values = [0.1, 0.5, 0.55, 0.6, 2.0, 0.7]
    assert interval_kind(5) == interval_kind(len(values)) == CI95
    point, low, high = seed_interval(values)
    assert (point, low, high) == tuple(bootstrap_ci(values))  # the same resamples: exactly the bootstrap
    assert min(values) < low < point < high < max(values)  # a 95% interval of the IQM, inside the range
    assert format_interval(0.8, 0.5, 1.1, CI95, 2) == "0.80 [0.50, 1.10]"


def test_the_95_percent_interval_covers_about_95_percent_from_five_seeds():
    # Coverage of the true IQM (the normal's mean, 0) over repeated draws: the range of 2 seeds covers it
    # about half the time, the bootstrap of 8 seeds most of the time (a percentile bootstrap undercovers a
    # little at small n); an interval named 95% must not be the former.
    rng = np.random.default_rng(0)
    two = [min(d) <= 0.0 <= max(d) for d in rng.standard_normal((400, 2))]
    assert 0.4 < np.mean(two) < 0.6
    eight = []
    for d in rng.standard_normal((200, 8)):
        _, low, high = seed_interval(d, n_resamples=500)
        eight.append(low <= 0.0 <= high)
    assert np.mean(eight) > 0.85


def test_one_seed_has_no_interval_and_nans_are_dropped():
    for interval in (bootstrap_ci, seed_interval):
        point, low, high = interval([0.7])
        assert point == 0.7 and math.isnan(low) and math.isnan(high)
        point, low, _ = interval([math.nan, 0.5, 0.5])
        assert point == 0.5 and low == 0.5
        assert all(math.isnan(v) for v in interval([math.nan, math.nan]))
    assert format_interval(0.7, math.nan, math.nan, RANGE, 2) == "0.70"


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
    # Two seeds: their range, called a range, not "[0.40, 1.20]" under a 95% label.
    assert "0.80 (range 0.40 to 1.20)" in text and "[0.40, 1.20]" not in text and INTERVAL_NOTE in text
    assert "range" in INTERVAL_NOTE and "95%" in INTERVAL_NOTE
    write_csv(table, tmp_path / "r.csv")
    lines = (tmp_path / "r.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert "final_velocity_iqm" in header and "final_velocity_low" in header and "ci_low" not in lines[0]
    assert lines[1].split(",")[header.index("final_velocity_interval")] == RANGE
