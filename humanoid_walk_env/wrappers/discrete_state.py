"""The paper's discrete state of the NN + Q agent, read from the observation's named indices: the cycle
phase in bins, which feet touch (4 classes), and the head left or right of and ahead of or behind the
centroid of the feet (4 classes). Vectorised over a batch of observations."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk_env.wrappers.scaled_controller_actions import PHASE_NAME

#: Foot contact classes.
NO_FOOT, LEFT_FOOT, RIGHT_FOOT, BOTH_FEET = 0, 1, 2, 3


def phase_bin(phase: float | np.ndarray, n_bins: int) -> np.ndarray:
    """The bin of a cycle phase in [0, 1) (taken modulo 1), 0 .. n_bins - 1.

    :param phase: phase or phases
    :param n_bins: number of equal bins per cycle (the paper: 900 steps in intervals of 10, 90 bins)
    """
    if n_bins < 1:
        raise ValueError(f"n_bins must be >= 1, got {n_bins}")
    phase = np.mod(np.asarray(phase, dtype=np.float64), 1.0)
    return np.minimum((phase * n_bins).astype(np.int64), n_bins - 1)


def foot_contact_class(left: float | np.ndarray, right: float | np.ndarray) -> np.ndarray:
    """NO_FOOT, LEFT_FOOT, RIGHT_FOOT or BOTH_FEET from the two contact flags (> 0.5 is touching).

    :param left: left_foot_contact value(s)
    :param right: right_foot_contact value(s)
    """
    return (np.asarray(left) > 0.5).astype(np.int64) + 2 * (np.asarray(right) > 0.5).astype(np.int64)


def head_class(head_forward: float | np.ndarray, head_lateral: float | np.ndarray) -> np.ndarray:
    """0 .. 3: bit 0 set when the head is ahead of the feet's centroid (+x), bit 1 when it is left (+y).

    :param head_forward: head minus feet centroid along +x, metres
    :param head_lateral: head minus feet centroid along +y, metres
    """
    ahead = (np.asarray(head_forward) > 0.0).astype(np.int64)
    left = (np.asarray(head_lateral) > 0.0).astype(np.int64)
    return ahead + 2 * left


class GaitStateEncoder:
    """Maps observations to the paper's NN + Q discrete state,
    ``state = (phase_bin * 4 + foot_contact_class) * 4 + head_class``, in ``0 .. n_states - 1``.

    :param observation_names: the observation's names (``env.get_wrapper_attr("observation_names")``);
        must hold ``cycle_phase`` (appended by ScaledControllerActions), the two foot contacts and
        ``head_forward`` / ``head_lateral``
    :param phase_bins: bins per cycle
    """

    def __init__(self, observation_names: Sequence[str], phase_bins: int = 10) -> None:
        names = list(observation_names)
        needed = (PHASE_NAME, "left_foot_contact", "right_foot_contact", "head_forward", "head_lateral")
        missing = [n for n in needed if n not in names]
        if missing:
            raise ValueError(
                f"observation_names lacks {missing} (wrap the env in ScaledControllerActions with "
                f"append_phase=True for {PHASE_NAME!r})"
            )
        if isinstance(phase_bins, bool) or not isinstance(phase_bins, (int, np.integer)) or phase_bins < 1:
            raise ValueError(f"phase_bins must be an integer >= 1, got {phase_bins!r}")
        self.phase_bins = int(phase_bins)
        self.n_states = self.phase_bins * 16
        self._phase, self._left, self._right, self._forward, self._lateral = (names.index(n) for n in needed)

    def encode(self, observation: np.ndarray) -> np.ndarray:
        """The discrete state of one observation (a 0-d array) or of a batch (shape ``(batch,)``).

        :param observation: shape ``(obs_dim,)`` or ``(batch, obs_dim)``
        """
        obs = np.asarray(observation)
        phase = phase_bin(obs[..., self._phase], self.phase_bins)
        feet = foot_contact_class(obs[..., self._left], obs[..., self._right])
        head = head_class(obs[..., self._forward], obs[..., self._lateral])
        return (phase * 4 + feet) * 4 + head

    def decode(self, state: int | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(phase bin, foot contact class, head class) of a state; the inverse of ``encode``.

        :param state: state index or indices
        """
        state = np.asarray(state, dtype=np.int64)
        return state // 16, (state // 4) % 4, state % 4
