"""Pickling and ``copy.deepcopy`` of an env by replay: a copy is rebuilt from the constructor's arguments and
replays the episode so far (the random state at its reset, then every action since).

The PyBullet client itself cannot be pickled: a copy that kept its id shared (or, in another process,
missed) the original's physics server. Restoring a saved Bullet world is not enough either: the solver's
warm-start impulses are not in it, and the copy drifted 1e-7 per step from the original. The env is
deterministic, so a replayed copy's world is bit for bit the original's.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

#: Actions an episode records for pickling (the copy replays them); past it the episode cannot be copied.
MAX_REPLAY_STEPS = 100_000


class EpisodeRecord:
    """The random state of the episode's reset and the actions since, up to ``max_steps`` of them.

    :param max_steps: the most actions kept; a longer episode can no longer be copied
    """

    def __init__(self, max_steps: int = MAX_REPLAY_STEPS) -> None:
        self.max_steps = int(max_steps)
        # The reset's random state: its bit generator's class and state (a dict of ints), not a deepcopy
        # of the generator, which cost about 40 us at every reset for a copy that is rarely made.
        self.reset_rng: tuple[type, dict[str, Any]] | None = None
        self.actions: list[np.ndarray] = []
        self.overflowed = False

    def start(self, np_random: np.random.Generator) -> None:
        """A reset: keep the random state it draws from and forget the actions."""
        bit_generator = np_random.bit_generator
        self.reset_rng = (type(bit_generator), bit_generator.state)
        self.actions = []
        self.overflowed = False

    def add(self, action: np.ndarray) -> None:
        """A step's checked action."""
        if len(self.actions) < self.max_steps:
            self.actions.append(action)
        else:
            self.overflowed = True  # too long to record: this episode can no longer be copied

    def check_copyable(self) -> None:
        """:raises ValueError: the episode is longer than ``max_steps``."""
        if self.overflowed or (self.reset_rng is None and self.actions):
            raise ValueError(
                f"cannot pickle a HumanoidWalkEnv more than MAX_REPLAY_STEPS={self.max_steps} steps into an "
                "episode (its copy replays the episode); call reset() first"
            )

    def replay(self, env: Any) -> None:
        """Replay the episode in ``env``, a freshly built env of the same arguments (nothing if never reset)."""
        if self.reset_rng is None:
            return
        kind, state = self.reset_rng
        bit_generator = kind()
        bit_generator.state = copy.deepcopy(state)
        env._np_random = np.random.Generator(bit_generator)
        env.reset()
        for action in self.actions:
            env.step(action)


def pickled_state(env: Any, init_kwargs: dict[str, Any], rebuilt: frozenset[str]) -> dict[str, Any]:
    """What ``__getstate__`` returns: the constructor's arguments and the Python-side state, less what is
    ``rebuilt`` (the client's own objects).

    :param env: the env
    :param init_kwargs: every constructor argument
    :param rebuilt: the attribute names the constructor builds anew in the copy
    """
    return {"init_kwargs": init_kwargs, "python_state": {k: v for k, v in env.__dict__.items() if k not in rebuilt}}
