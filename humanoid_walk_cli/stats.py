"""Summaries over seeds that say what they are: the interquartile mean (IQM) over seeds and, beside it,

- below ``MIN_BOOTSTRAP_RUNS`` (5) runs, the **range** of the runs, [min, max], called a range. A percentile
  bootstrap over 2 seeds gives exactly [min, max] too, but that covers the true IQM only about half the time,
  not 95%: with so few seeds no interval earns the word;
- from 5 runs on, a **95% stratified percentile bootstrap interval** (the rliable recommendation, Agarwal et
  al., *Deep RL at the edge of the statistical precipice*, NeurIPS 2021): every resample draws each task's
  runs with replacement within the task, then pools them.

:func:`seed_interval` picks between them; :func:`interval_kind` names the one a table shows. This is numpy
alone: ``rliable`` 1.2 installs here without downgrading anything, but does not import (its dependency
``arch`` 7.2 fails against pandas 3), so its method is reimplemented and checked against the exact resample
distribution in the tests. A Student-t interval over 2 seeds would multiply their spread by 12.7 (the t
quantile at 1 degree of freedom): bands of several m/s around curves that differ by tenths.

IQM: the mean of the middle 50% of the values (``scipy.stats.trim_mean(x, 0.25)``: ``floor(n / 4)``
values cut from each end), which is the plain mean for 2 or 3 seeds and more robust to one outlying
seed from 4 on.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

#: Bootstrap resamples per interval (rliable uses 2,000-50,000; 5,000 keeps tables fast and stable).
N_RESAMPLES = 5000
CONFIDENCE = 0.95
#: Runs (per task) from which an interval is a 95% bootstrap interval; below, the runs' range.
MIN_BOOTSTRAP_RUNS = 5
#: The two kinds of interval, as tables and CSV files name them.
RANGE, CI95 = "range", "95% CI"


def _trimmed_mean_of_sorted(sorted_values: np.ndarray, axis: int) -> np.ndarray:
    n = sorted_values.shape[axis]
    cut = int(0.25 * n)
    kept = np.take(sorted_values, np.arange(cut, n - cut), axis=axis)
    return kept.mean(axis=axis)


def iqm(values: Sequence[float] | np.ndarray, axis: int = 0) -> np.ndarray:
    """The interquartile mean along ``axis`` (no NaNs expected: drop them first).

    :param values: samples, one per seed along ``axis``
    :param axis: the seed axis
    """
    array = np.asarray(values, dtype=np.float64)
    if array.shape[axis] == 0:
        raise ValueError("values must hold at least one sample along axis")
    return _trimmed_mean_of_sorted(np.sort(array, axis=axis), axis)


def stratified_bootstrap_ci(
    strata: Sequence[Sequence[float] | np.ndarray],
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """IQM over all runs of all strata and its percentile bootstrap interval: every resample draws
    each stratum's runs (its seeds) with replacement, within the stratum, then pools them.

    A stratum is one task (ground, agent); its runs are arrays of equal shape (scalars, or curves of
    equal length), so an interval is computed per curve point with the same resampled seeds.

    :param strata: per task, its runs along the first axis
    :param confidence: the interval's coverage, in (0, 1)
    :param n_resamples: bootstrap resamples, >= 100
    :param seed: seed of the resampling (the tables are reproducible)
    :return: (IQM, lower, upper); with a single run in all, lower and upper are NaN
    """
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence}")
    if n_resamples < 100:
        raise ValueError(f"n_resamples must be >= 100, got {n_resamples}")
    arrays = [np.asarray(s, dtype=np.float64) for s in strata]
    if not arrays or any(a.shape[0] == 0 for a in arrays):
        raise ValueError("strata must be non-empty, each with at least one run")
    pooled = np.concatenate(arrays, axis=0)
    point = iqm(pooled, axis=0)
    if pooled.shape[0] < 2:
        nan = np.full(np.shape(point), math.nan)
        return point, nan, nan.copy()
    rng = np.random.default_rng(seed)
    draws = [a[rng.integers(0, a.shape[0], size=(n_resamples, a.shape[0]))] for a in arrays]
    resampled = np.concatenate(draws, axis=1)  # (n_resamples, runs, ...)
    stats = iqm(resampled, axis=1)
    alpha = (1.0 - confidence) / 2.0
    low, high = np.quantile(stats, [alpha, 1.0 - alpha], axis=0)
    return point, low, high


def bootstrap_ci(
    values: Sequence[float] | np.ndarray,
    confidence: float = CONFIDENCE,
    n_resamples: int = N_RESAMPLES,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """IQM over seeds and its percentile bootstrap interval, for one task. Scalar values that are NaN
    (not measured in that run) are dropped; none left gives NaN.

    :param values: one value per seed, or curves (seeds along the first axis)
    :param confidence: the interval's coverage, in (0, 1)
    :param n_resamples: bootstrap resamples, >= 100
    :param seed: seed of the resampling
    :return: (IQM, lower, upper)
    """
    array = np.asarray(values, dtype=np.float64)
    if array.ndim == 1:
        array = array[~np.isnan(array)]
        if array.size == 0:
            return np.asarray(math.nan), np.asarray(math.nan), np.asarray(math.nan)
    return stratified_bootstrap_ci([array], confidence, n_resamples, seed)


def interval_kind(n_runs: int) -> str:
    """``"range"`` below ``MIN_BOOTSTRAP_RUNS`` runs (and for one run, which has no interval), else ``"95% CI"``.

    :param n_runs: the runs of the smallest task
    """
    return CI95 if n_runs >= MIN_BOOTSTRAP_RUNS else RANGE


def seed_interval(
    values: Sequence[float] | np.ndarray, n_resamples: int = N_RESAMPLES, seed: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """IQM over seeds and the interval a table shows beside it: the runs' [min, max] below
    ``MIN_BOOTSTRAP_RUNS`` runs, else the 95% percentile bootstrap interval. NaN scalars (not measured in that
    run) are dropped first; :func:`interval_kind` of the runs left names which it is.

    :param values: one value per seed, or curves (seeds along the first axis)
    :param n_resamples: bootstrap resamples, >= 100
    :param seed: seed of the resampling
    :return: (IQM, lower, upper); one run: NaN bounds; no run: all NaN
    """
    array = np.asarray(values, dtype=np.float64)
    if array.ndim == 1:
        array = array[~np.isnan(array)]
        if array.size == 0:
            return np.asarray(math.nan), np.asarray(math.nan), np.asarray(math.nan)
    if array.shape[0] >= MIN_BOOTSTRAP_RUNS:
        return stratified_bootstrap_ci([array], CONFIDENCE, n_resamples, seed)
    point = iqm(array, axis=0)
    if array.shape[0] < 2:
        nan = np.full(np.shape(point), math.nan)
        return point, nan, nan.copy()
    return point, array.min(axis=0), array.max(axis=0)


def runs_measured(values: Sequence[float]) -> int:
    """How many of ``values`` are measured (not NaN): what :func:`seed_interval` counts.

    :param values: one value per seed
    """
    return int(np.count_nonzero(~np.isnan(np.asarray(values, dtype=np.float64))))


def format_interval(point: float, low: float, high: float, kind: str, digits: int) -> str:
    """A table cell: ``"0.80 [0.52, 1.10]"`` for a 95% interval, ``"0.80 (range 0.40 to 1.20)"`` for a range,
    ``"0.80"`` for one run, ``"n/a"`` for none.

    :param point: the IQM
    :param low: the lower bound
    :param high: the upper bound
    :param kind: ``RANGE`` or ``CI95``
    :param digits: decimals
    """
    if math.isnan(point):
        return "n/a"
    if math.isnan(low):
        return f"{point:.{digits}f}"
    if kind == RANGE:
        return f"{point:.{digits}f} (range {low:.{digits}f} to {high:.{digits}f})"
    return f"{point:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


#: What the tables and plots say about their intervals.
INTERVAL_NOTE = (
    "IQM over seeds (interquartile mean: the plain mean for 2-3 seeds); beside it, from "
    f"{MIN_BOOTSTRAP_RUNS} seeds on, [its 95% stratified percentile bootstrap interval, {N_RESAMPLES} resamples], "
    f"and below {MIN_BOOTSTRAP_RUNS} seeds (range min to max) of the seeds, which is no confidence interval; "
    "one seed: no interval"
)
