"""Tasks: reward and termination, in dm_control's manner (body, arena, task). An env id composes one task.

- :class:`ForwardTask` (``task="forward"``): v0's and v1's ``dx/dt`` with optional healthy term, control cost and
  fall penalty (the flat keywords ``forward_reward_weight``, ``ctrl_cost_weight``, ``healthy_reward``,
  ``fall_penalty``), frozen with their numbers.
- :class:`WalkingTask` (``task="walking"``): v2's: speed tracking, a healthy term, an energy cost, a fall charge.

A new task subclasses :class:`Task` (``reset``, ``step``, ``term_names``) and is passed as ``task=MyTask(...)``.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from humanoid_walk_env.tasks.base import Task, check_z_range
from humanoid_walk_env.tasks.forward import ForwardTask
from humanoid_walk_env.tasks.walking import WalkingTask

#: ``task=`` names and their classes.
TASKS: dict[str, type[Task]] = {"forward": ForwardTask, "walking": WalkingTask}


def make_task(value: Task | str | Mapping[str, Any] | None, flat: Mapping[str, Any]) -> Task:
    """The env's own task from its ``task`` argument and the flat reward keywords.

    :param value: a :class:`Task` (copied: each env keeps its own episode state), a name in ``TASKS``, a mapping
        of keyword arguments (``{"kind": name, ...}``; no kind: ``"walking"``), or None (``"forward"``)
    :param flat: flat keywords given to the env that belong to the task (``fall_penalty=...``)
    :raises ValueError: an unknown name or keyword, naming it and what is allowed
    """
    if isinstance(value, Task):
        if flat:
            raise ValueError(f"{sorted(flat)}: set these on the Task instance passed as task=, not beside it")
        return copy.deepcopy(value)
    if value is None:
        kind, kwargs = "forward", {}
    elif isinstance(value, str):
        kind, kwargs = value, {}
    elif isinstance(value, Mapping):
        kwargs = dict(value)
        kind = kwargs.pop("kind", "walking")
    else:
        raise ValueError(
            f"task must be a Task, one of {list(TASKS)}, a mapping of its arguments or None, got {value!r}"
        )
    if kind not in TASKS:
        raise ValueError(f"task must be one of {list(TASKS)}, got {kind!r}")
    cls = TASKS[kind]
    kwargs = {**flat, **kwargs}  # the mapping wins, as for every group (``arguments.py``)
    unknown = sorted(set(kwargs) - set(cls.options))
    if unknown:
        raise ValueError(f"task {kind!r}: unknown argument(s) {unknown}; allowed: {list(cls.options)}")
    return cls(**kwargs)


__all__ = ["TASKS", "ForwardTask", "Task", "WalkingTask", "check_z_range", "make_task"]
