"""The discrete state the scale-picking Q-learner sees: the paper's (cycle phase in bins of 10 steps,
4 foot-contact classes, head left/right and ahead/behind of the feet's centroid), from
``humanoid_walk_env.wrappers.GaitStateEncoder``, optionally crossed with the torso's lean."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from humanoid_walk_env.wrappers import GaitStateEncoder


class QStateEncoder:
    """
    ``state = gait_state * n_lean_bins + lean_bin``; with ``lean_thresholds=None`` (the paper's state)
    there is one lean bin and the state is the gait state.

    :param observation_names: names of the (ScaledControllerActions-wrapped) observation
    :param cycle_steps: control steps per gait cycle
    :param phase_bin_steps: control steps per phase bin (the paper: 10)
    :param lean_thresholds: increasing torso pitch thresholds in radians that cut the lean into
        ``len + 1`` bins (for instance ``(-0.1, 0.1)``: leaning one way, upright, the other way), or
        None to leave the lean out
    """

    def __init__(
        self,
        observation_names: Sequence[str],
        cycle_steps: int,
        phase_bin_steps: int = 10,
        lean_thresholds: Sequence[float] | None = None,
    ) -> None:
        if isinstance(phase_bin_steps, bool) or not isinstance(phase_bin_steps, (int, np.integer)):
            raise ValueError(f"phase_bin_steps must be an integer >= 1, got {phase_bin_steps!r}")
        if phase_bin_steps < 1:
            raise ValueError(f"phase_bin_steps must be an integer >= 1, got {phase_bin_steps!r}")
        # Bins of `phase_bin_steps` control steps each; the last one may be shorter.
        self.gait = GaitStateEncoder(observation_names, phase_bins=-(-int(cycle_steps) // int(phase_bin_steps)))
        if lean_thresholds is None:
            self.lean_thresholds = None
            self._pitch = -1
        else:
            thresholds = np.asarray(lean_thresholds, dtype=np.float64)
            if thresholds.ndim != 1 or len(thresholds) == 0 or np.any(np.diff(thresholds) <= 0):
                raise ValueError(f"lean_thresholds must be increasing radians, got {lean_thresholds!r}")
            if "torso_pitch" not in observation_names:
                raise ValueError("lean_thresholds needs 'torso_pitch' in observation_names")
            self.lean_thresholds = thresholds
            self._pitch = list(observation_names).index("torso_pitch")
        n_lean = 1 if self.lean_thresholds is None else len(self.lean_thresholds) + 1
        self.n_lean_bins = n_lean
        self.n_states = self.gait.n_states * n_lean

    def encode(self, observation: np.ndarray) -> np.ndarray:
        """
        :param observation: shape (obs_dim,) or (batch, obs_dim)
        :return: int64 state index(es) in ``0 .. n_states - 1``
        """
        state = self.gait.encode(observation)
        if self.lean_thresholds is None:
            return state
        lean = np.searchsorted(self.lean_thresholds, np.asarray(observation)[..., self._pitch])
        return state * self.n_lean_bins + lean
