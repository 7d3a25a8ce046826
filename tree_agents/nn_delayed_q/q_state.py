"""The discrete state the scale-picking Q-learner sees: the paper's (cycle phase in bins of 10 steps,
4 foot-contact classes, head left/right and ahead/behind of the feet's centroid), from
``humanoid_walk_env.wrappers.GaitStateEncoder``, optionally crossed with bins of any observation entry
(the torso's lean, its tilt rate, the head's offset: what balance needs).

Named richer states (``STATE_BINS``) are settings, not code paths: ``state_bins="balance"`` crosses the
paper's state with the torso's pitch and roll and their rates, the quantities a balance controller's
feedback reads.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from humanoid_walk_env.wrappers import GaitStateEncoder

#: Named sets of extra bins (observation name -> increasing thresholds).
STATE_BINS: dict[str, dict[str, tuple[float, ...]]] = {
    "paper": {},
    # Leaning back / upright / forward, and the same for falling rates and the sideways lean: 3^4 = 81x.
    "balance": {
        "torso_pitch": (-0.1, 0.1),
        "torso_wy": (-0.5, 0.5),
        "torso_roll": (-0.1, 0.1),
        "torso_wx": (-0.5, 0.5),
    },
}


def resolve_state_bins(
    state_bins: str | Mapping[str, Sequence[float]] | None, lean_thresholds: Sequence[float] | None = None
) -> dict[str, tuple[float, ...]]:
    """The extra bins as a dict, from a name of ``STATE_BINS``, a mapping, or None (the paper's state);
    ``lean_thresholds`` adds ``torso_pitch`` (the older spelling of the same thing).

    :param state_bins: a name, a mapping observation name -> increasing thresholds, or None
    :param lean_thresholds: torso pitch thresholds, or None
    """
    if state_bins is None:
        bins: dict[str, tuple[float, ...]] = {}
    elif isinstance(state_bins, str):
        if state_bins not in STATE_BINS:
            raise ValueError(f"state_bins must be one of {list(STATE_BINS)} or a mapping, got {state_bins!r}")
        bins = dict(STATE_BINS[state_bins])
    elif isinstance(state_bins, Mapping):
        bins = {}
        for name, thresholds in state_bins.items():
            values = np.asarray(thresholds, dtype=np.float64)
            if values.ndim != 1 or len(values) == 0 or np.any(~np.isfinite(values)) or np.any(np.diff(values) <= 0):
                raise ValueError(f"state_bins[{name!r}] must be increasing finite thresholds, got {thresholds!r}")
            bins[str(name)] = tuple(float(v) for v in values)
    else:
        raise ValueError(f"state_bins must be one of {list(STATE_BINS)}, a mapping or None, got {state_bins!r}")
    if lean_thresholds is not None:
        thresholds = np.asarray(lean_thresholds, dtype=np.float64)
        if thresholds.ndim != 1 or len(thresholds) == 0 or np.any(np.diff(thresholds) <= 0):
            raise ValueError(f"lean_thresholds must be increasing radians, got {lean_thresholds!r}")
        bins["torso_pitch"] = tuple(float(t) for t in thresholds)
    return bins


class QStateEncoder:
    """``state = gait_state * n_extra + extra``, where ``extra`` numbers the bins of the extra entries
    (mixed radix, the first entry most significant); with no extra bins (the paper's state) it is the
    gait state.

    :param observation_names: names of the (ScaledControllerActions-wrapped) observation
    :param cycle_steps: control steps per gait cycle
    :param phase_bin_steps: control steps per phase bin (the paper: 10)
    :param lean_thresholds: increasing torso pitch thresholds in radians that cut the lean into
        ``len + 1`` bins (for instance ``(-0.1, 0.1)``), or None
    :param state_bins: extra bins, see :func:`resolve_state_bins` (``"balance"``: pitch, roll and their rates)
    """

    def __init__(
        self,
        observation_names: Sequence[str],
        cycle_steps: int,
        phase_bin_steps: int = 10,
        lean_thresholds: Sequence[float] | None = None,
        state_bins: str | Mapping[str, Sequence[float]] | None = None,
    ) -> None:
        if isinstance(phase_bin_steps, bool) or not isinstance(phase_bin_steps, (int, np.integer)):
            raise ValueError(f"phase_bin_steps must be an integer >= 1, got {phase_bin_steps!r}")
        if phase_bin_steps < 1:
            raise ValueError(f"phase_bin_steps must be an integer >= 1, got {phase_bin_steps!r}")
        # Bins of `phase_bin_steps` control steps each; the last one may be shorter.
        self.gait = GaitStateEncoder(observation_names, phase_bins=-(-int(cycle_steps) // int(phase_bin_steps)))
        self.bins = resolve_state_bins(state_bins, lean_thresholds)
        names = list(observation_names)
        missing = [name for name in self.bins if name not in names]
        if missing:
            raise ValueError(f"state_bins names {missing}, which are not in observation_names")
        self.lean_thresholds = None if "torso_pitch" not in self.bins else np.asarray(self.bins["torso_pitch"])
        self._index = np.array([names.index(name) for name in self.bins], dtype=np.int64)
        self._thresholds = [np.asarray(t) for t in self.bins.values()]
        sizes = [len(t) + 1 for t in self._thresholds]
        self._radix = np.array([int(np.prod(sizes[i + 1 :])) for i in range(len(sizes))], dtype=np.int64)
        self.n_lean_bins = int(np.prod(sizes)) if sizes else 1
        self.n_states = self.gait.n_states * self.n_lean_bins

    def encode(self, observation: np.ndarray) -> np.ndarray:
        """
        :param observation: shape (obs_dim,) or (batch, obs_dim)
        :return: int64 state index(es) in ``0 .. n_states - 1``
        """
        state = self.gait.encode(observation)
        if not self.bins:
            return state
        obs = np.asarray(observation)
        extra = np.zeros(np.shape(state), dtype=np.int64)
        for index, thresholds, radix in zip(self._index, self._thresholds, self._radix):
            extra = extra + np.searchsorted(thresholds, obs[..., index]) * radix
        return state * self.n_lean_bins + extra
