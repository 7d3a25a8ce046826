"""The separable CMA-ES of examples/stride_search.py (examples/sep_cma.py): it minimises, and says what it needs."""

from __future__ import annotations

import importlib.util
import pathlib

import numpy as np
import pytest

_PATH = pathlib.Path(__file__).resolve().parents[1] / "examples" / "sep_cma.py"
_spec = importlib.util.spec_from_file_location("sep_cma", _PATH)
sep_cma = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(sep_cma)


def test_it_minimises_an_ill_scaled_ellipsoid():
    scales = np.arange(1.0, 11.0)

    def cost(x):
        return float(np.sum((scales * x) ** 2))

    es = sep_cma.SepCMA(np.full(10, 2.0), 1.0, popsize=8, seed=0)
    start = cost(es.mean)
    for _ in range(120):
        points = es.ask()
        es.tell(points, np.array([cost(p) for p in points]))
    assert cost(es.mean) < 1e-3 * start
    # The diagonal learnt the scales: the steepest coordinate got the smallest variance.
    assert es.diag[-1] < es.diag[0]


@pytest.mark.parametrize("kwargs, word", [({"sigma": 0.0}, "sigma"), ({"popsize": 1}, "popsize"),
                                          ({"mean": np.array([np.nan])}, "mean")])  # fmt: skip
def test_bad_arguments_raise_naming_them(kwargs, word):
    args = {"mean": np.zeros(3), "sigma": 1.0} | kwargs
    with pytest.raises(ValueError, match=word):
        sep_cma.SepCMA(**args)


def test_tell_needs_one_finite_cost_per_candidate():
    es = sep_cma.SepCMA(np.zeros(3), 1.0, popsize=4)
    points = es.ask()
    with pytest.raises(ValueError, match="costs"):
        es.tell(points, np.array([1.0, 2.0, np.inf, 0.0]))
    with pytest.raises(ValueError, match="4 points"):
        es.tell(points[:3], np.zeros(3))
