"""Argument checks shared by the tree agents, so the same argument is judged the same way in both.

Each check raises a ``ValueError`` naming the argument and what is allowed, and returns the value
converted to its plain Python type.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from humanoid_walk_env.checks import check_fraction, check_number, is_number
from humanoid_walk_env.checks import check_int as _check_int


def check_int(name: str, value: int, minimum: int) -> int:
    """An integer >= ``minimum``; a whole float such as 4.0 is accepted, as YAML gives.

    :param name: the argument's name, for the message
    :param value: the value to check
    :param minimum: the least allowed value
    """
    return _check_int(name, value, minimum, whole_floats=True)


def check_positive(name: str, value: float) -> float:
    """A finite number > 0.

    :param name: the argument's name, for the message
    :param value: the value to check
    """
    return check_number(name, value, 0.0, strict=True)


def check_q_init(value: Any, n_actions: int | None = None) -> float | tuple[float, ...]:
    """A fresh state's Q-values: one finite number for every action, or one per action (a bias toward some
    actions until experience says otherwise, e.g. toward a controller's own command: the others must earn
    their way past it).

    :param value: a number or a sequence of numbers
    :param n_actions: the number of actions a sequence must have (None: not checked yet)
    """
    if is_number(value) and np.isfinite(value):
        return float(value)
    if isinstance(value, (list, tuple, np.ndarray)) and len(value) > 0:
        values = tuple(value)
        if all(is_number(v) and np.isfinite(v) for v in values) and (n_actions is None or len(values) == n_actions):
            return tuple(float(v) for v in values)
    wanted = "a finite number or a sequence of finite numbers" + ("" if n_actions is None else f", {n_actions} of them")
    raise ValueError(f"q_init must be {wanted} (one per action), got {value!r}")


def check_learning_rate(value: Any) -> Any:
    """A tabular Q-learning step size: a number in (0, 1], or a schedule (a callable of the
    remaining progress, checked by SB3 when called). Above 1 a step overshoots its target, so
    the table's values oscillate and grow instead of averaging.

    :param value: the learning rate or schedule
    """
    if callable(value):
        return value
    if not is_number(value) or not 0.0 < value <= 1.0:
        raise ValueError(f"learning_rate must be a number in (0, 1] or a schedule, got {value!r}")
    return float(value)


def check_q_learning_arguments(
    learning_rate: Any,
    gamma: float,
    exploration_fraction: float,
    exploration_initial_eps: float,
    exploration_final_eps: float,
) -> tuple[Any, float, float, float, float]:
    """The arguments every tabular Q-learner of this package takes, checked alike.

    ``exploration_fraction=0`` is allowed and means no decay: epsilon is
    ``exploration_final_eps`` from the first step (see :func:`exploration_schedule`).

    :param learning_rate: the step size alpha or a schedule, see :func:`check_learning_rate`
    :param gamma: the discount factor, in [0, 1]
    :param exploration_fraction: the share of training over which epsilon decays, in [0, 1]
    :param exploration_initial_eps: epsilon at the start, in [0, 1]
    :param exploration_final_eps: epsilon after the decay, in [0, 1]
    :return: the same values, converted
    """
    return (
        check_learning_rate(learning_rate),
        check_fraction("gamma", gamma),
        check_fraction("exploration_fraction", exploration_fraction),
        check_fraction("exploration_initial_eps", exploration_initial_eps),
        check_fraction("exploration_final_eps", exploration_final_eps),
    )
