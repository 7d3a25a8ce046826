"""Sums of a few Python floats in exactly numpy's order, for the hot path.

Per physics step the env sums 17 joint powers; ``float(np.array(values).sum())`` costs a few microseconds of
array building and ufunc dispatch for that, the same sum of plain floats a fraction of it. numpy adds float64
arrays pairwise (8 running sums over blocks of 128, combined as a tree; halves of longer arrays recursively), so
a plain ``sum()`` would round differently: :func:`numpy_sum` keeps numpy's order, so the result is the same
float bit for bit (``tests/test_float_sums.py`` checks it against numpy for lengths 1-300).
"""

from __future__ import annotations

from collections.abc import Sequence


def numpy_sum(values: Sequence[float]) -> float:
    """``float(np.asarray(values, dtype=np.float64).sum())`` without numpy: the same additions in the same order.

    :param values: the floats (a list or tuple)
    """
    n = len(values)
    if n < 8:
        total = 0.0  # numpy's start: a sum of -0.0 is 0.0
        for v in values:
            total += v
        return total
    if n <= 128:
        r0, r1, r2, r3, r4, r5, r6, r7 = values[:8]
        end = n - n % 8
        for i in range(8, end, 8):
            r0 += values[i]
            r1 += values[i + 1]
            r2 += values[i + 2]
            r3 += values[i + 3]
            r4 += values[i + 4]
            r5 += values[i + 5]
            r6 += values[i + 6]
            r7 += values[i + 7]
        total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
        for i in range(end, n):
            total += values[i]
        return total + 0.0  # numpy adds the blocks to its start of 0.0: a sum of -0.0 is 0.0
    half = n // 2
    half -= half % 8
    return numpy_sum(values[:half]) + numpy_sum(values[half:]) + 0.0
