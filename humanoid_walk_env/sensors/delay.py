"""A control delay of whole control steps: the action given at step t acts at step t + delay.

Motor drivers, a bus and a controller that runs after the sensors are read put one or two control periods (at
60 Hz, 17-33 ms) between a measurement and the torque it leads to. The env pushes each checked action in and
commands what comes out; the line starts each episode full of the action that holds the start pose (position
and pd control: the start pose's joint targets, no torque offsets) or applies no torque (torque control), so for
the first ``delay`` steps the body is held as it is between a reset and the first action.
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from humanoid_walk_env.checks import check_int

#: The longest delay allowed, in control steps (33 ms at 60 Hz; longer is a different robot).
MAX_CONTROL_DELAY = 2


def check_control_delay(value: object) -> int:
    """The delay in control steps, 0-:data:`MAX_CONTROL_DELAY`.

    :raises ValueError: anything else, naming ``control_delay``
    """
    steps = check_int("control_delay", value, 0, whole_floats=True)
    if steps > MAX_CONTROL_DELAY:
        raise ValueError(f"control_delay must be an integer in [0, {MAX_CONTROL_DELAY}] control steps, got {value!r}")
    return steps


class ActionDelay:
    """A first-in first-out line of ``steps`` actions: one of the env's action hooks (``reset(env)`` at every
    reset, ``act(action)`` on every action before the actuator).

    :param steps: the delay in control steps (0: every action comes straight out)
    """

    def __init__(self, steps: int) -> None:
        self.steps = check_control_delay(steps)
        self._line: deque[np.ndarray] = deque()

    def reset(self, env: Any) -> None:
        """A new episode: the line holds ``steps`` copies of the action that holds the start pose.

        :param env: the env, after its body's reset (``env.hold_action(env.joint_positions())``)
        """
        self.fill(env.hold_action(env.joint_positions()))

    def fill(self, hold: np.ndarray) -> None:
        """Fill the line with ``steps`` copies of ``hold``."""
        self._line = deque(np.array(hold, dtype=np.float64) for _ in range(self.steps))

    def act(self, action: np.ndarray) -> np.ndarray:
        """The env's hook call: :meth:`push`."""
        return self.push(action)

    def push(self, action: np.ndarray) -> np.ndarray:
        """Put this step's action in; return the one that acts now (``steps`` pushes ago).

        :param action: this step's checked action (kept, not copied: the env hands over a fresh array)
        """
        if self.steps == 0:
            return action
        self._line.append(action)
        return self._line.popleft()
