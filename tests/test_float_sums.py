"""float_sums.numpy_sum: the same float as numpy's sum, bit for bit (the physics-rate power relies on it)."""

from __future__ import annotations

import numpy as np

from humanoid_walk_env.float_sums import numpy_sum


def test_numpy_sum_is_numpys_sum_bit_for_bit():
    rng = np.random.default_rng(0)
    for n in [*range(1, 70), 127, 128, 129, 200, 300]:
        for _ in range(200):
            # magnitudes over 7 decades and both signs: every rounding order shows up
            x = rng.normal(0.0, 1.0, n) * 10.0 ** rng.uniform(-3.0, 4.0, n)
            assert numpy_sum(x.tolist()) == float(x.sum()), n
            assert numpy_sum(tuple(np.abs(x).tolist())) == float(np.abs(x).sum()), n


def test_a_plain_sum_would_differ():
    """The check above can fail: a left-to-right sum rounds differently for some draws."""
    rng = np.random.default_rng(1)
    x = [rng.normal(0.0, 1.0, 17) * 10.0 ** rng.uniform(-3.0, 4.0, 17) for _ in range(200)]
    assert any(sum(v.tolist()) != float(v.sum()) for v in x)


def test_signed_zeros():
    for n in (2, 17):
        assert str(numpy_sum([-0.0] * n)) == str(float(np.full(n, -0.0).sum()))
    assert numpy_sum([0.0] * 17) == 0.0
