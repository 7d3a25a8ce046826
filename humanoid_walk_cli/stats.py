"""Summaries over seeds that mean something at 2-5 seeds: the interquartile mean (IQM) with a percentile
bootstrap interval over seeds, stratified by task when several tasks are pooled (the rliable
recommendation, Agarwal et al. 2021), in numpy alone.

A Student-t interval over 2 seeds multiplies their spread by 12.7 (the t quantile at 1 degree of
freedom): bands of several m/s around curves that differ by tenths. The bootstrap interval instead stays
inside what the seeds gave: at 2 seeds it runs from the one seed to the other.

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


#: What the tables and plots say about their intervals.
INTERVAL_NOTE = (
    "IQM over seeds (interquartile mean: the plain mean for 2-3 seeds) [95% percentile bootstrap "
    f"interval over seeds, {N_RESAMPLES} resamples]; one seed: no interval"
)
