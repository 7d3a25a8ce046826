"""Mean and 95% confidence interval over seeds (Student's t, since a comparison has few seeds)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

# Two-sided 95% critical values of Student's t for 1-30 degrees of freedom (scipy is not a dependency).
_T95 = (
    12.706,
    4.303,
    3.182,
    2.776,
    2.571,
    2.447,
    2.365,
    2.306,
    2.262,
    2.228,
    2.201,
    2.179,
    2.160,
    2.145,
    2.131,
    2.120,
    2.110,
    2.101,
    2.093,
    2.086,
    2.080,
    2.074,
    2.069,
    2.064,
    2.060,
    2.056,
    2.052,
    2.048,
    2.045,
    2.042,
)


def t95(dof: int) -> float:
    """The two-sided 95% critical value of Student's t.

    :param dof: degrees of freedom, >= 1
    """
    if dof < 1:
        raise ValueError(f"dof must be >= 1, got {dof}")
    return _T95[dof - 1] if dof <= len(_T95) else 1.96


def mean_ci(values: Sequence[float] | np.ndarray, axis: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Mean and the half-width of its 95% interval along ``axis``, NaNs ignored.

    A single value has no interval: its half-width is NaN.

    :param values: samples (one per seed along ``axis``)
    :param axis: the seed axis
    """
    array = np.asarray(values, dtype=np.float64)
    n = np.sum(~np.isnan(array), axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        total = np.nansum(array, axis=axis)
        mean = np.where(n > 0, total / np.maximum(n, 1), np.nan)
        deviations = np.where(np.isnan(array), 0.0, array - np.expand_dims(mean, axis))
        var = np.sum(deviations**2, axis=axis) / np.maximum(n - 1, 1)
        crit = np.array([t95(int(k) - 1) if k >= 2 else math.nan for k in np.ravel(n)]).reshape(np.shape(n))
        half = crit * np.sqrt(var / np.maximum(n, 1))
    return mean, half
