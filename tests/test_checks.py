"""The one module of number checks (humanoid_walk_env/checks.py) that the env, the wrappers, the curriculum and
the agents share: each bad value is refused naming the argument, bools are not numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from humanoid_walk_env.checks import check_fraction, check_int, check_number


def test_numbers_pass_as_plain_floats_and_ints():
    assert check_number("kp", np.float32(2.5), 0.0) == 2.5 and type(check_number("kp", 3, 0.0)) is float
    assert check_int("n", np.int64(4), 1) == 4 and type(check_int("n", np.int64(4), 1)) is int
    assert check_int("n", 4.0, 1, whole_floats=True) == 4
    assert check_fraction("f", 1) == 1.0 and check_fraction("f", 0.5, low_open=True, high_open=True) == 0.5


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: check_number("kp", True, 0.0), "kp must be a finite number >= 0, got True"),
        (lambda: check_number("kp", -1.0, 0.0), "kp must be a finite number >= 0"),
        (lambda: check_number("hz", 0.0, 0.0, strict=True), "hz must be a finite number > 0"),
        (lambda: check_number("w", math.nan), "w must be a finite number, got nan"),
        (lambda: check_int("n", 4.0, 1), "n must be an integer >= 1, got 4.0"),
        (lambda: check_int("n", 4.5, 1, whole_floats=True), "n must be an integer >= 1"),
        (lambda: check_int("n", False, 0), "n must be an integer >= 0"),
        (lambda: check_fraction("f", 1.0, high_open=True), r"f must be a number in \[0, 1\)"),
        (lambda: check_fraction("f", 0.0, low_open=True), r"f must be a number in \(0, 1\]"),
        (lambda: check_fraction("f", "0.5"), r"f must be a number in \[0, 1\]"),
    ],
)
def test_bad_values_are_refused_naming_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call()
