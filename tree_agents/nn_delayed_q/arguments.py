"""NNDelayedQ's own argument checks (those it shares with PartitionTreeQ are in ``tree_agents.common``)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tree_agents.nn_delayed_q.controller import NET_INPUTS, NET_OUTPUTS
from tree_agents.nn_delayed_q.nets import n_phase_features


def check_hidden_sizes(hidden_sizes: Sequence[int]) -> tuple[int, ...]:
    """A non-empty sequence of layer widths >= 1.

    :param hidden_sizes: the nets' hidden layer widths
    """
    if len(hidden_sizes) == 0 or any(
        isinstance(h, bool) or not isinstance(h, (int, np.integer)) or h < 1 for h in hidden_sizes
    ):
        raise ValueError(f"hidden_sizes must be a non-empty sequence of integers >= 1, got {hidden_sizes!r}")
    return tuple(int(h) for h in hidden_sizes)


def check_phase_encoding(phase_encoding: str) -> str:
    """``"linear"`` or ``"sincos"``.

    :param phase_encoding: the nets' cycle-phase input
    """
    try:
        n_phase_features(phase_encoding)
    except ValueError:
        raise ValueError(f"phase_encoding must be 'linear' or 'sincos', got {phase_encoding!r}") from None
    return phase_encoding


def check_net_output(net_output: str) -> str:
    """One of ``NET_OUTPUTS``.

    :param net_output: what a net learns
    """
    if net_output not in NET_OUTPUTS:
        raise ValueError(f"net_output must be one of {NET_OUTPUTS}, got {net_output!r}")
    return net_output


def check_net_inputs(net_inputs: str) -> str:
    """One of ``NET_INPUTS``.

    :param net_inputs: the nets' input set
    """
    if net_inputs not in NET_INPUTS:
        raise ValueError(f"net_inputs must be one of {NET_INPUTS}, got {net_inputs!r}")
    return net_inputs


def check_scales(scales: Sequence[float] | None) -> None:
    """None, or finite scales > 0 that include 1.0 (phase 1 follows the teacher unscaled).

    :param scales: the scales a Q action picks among
    """
    if scales is None:
        return
    scales_array = np.asarray(scales, dtype=np.float64)
    if scales_array.ndim != 1 or len(scales_array) == 0 or np.any(~np.isfinite(scales_array)):
        raise ValueError(f"scales must be a non-empty sequence of finite numbers, got {scales!r}")
    if np.any(scales_array <= 0):
        raise ValueError(f"scales must all be > 0, got {list(scales)}")
    if not np.any(np.isclose(scales_array, 1.0)):
        raise ValueError(f"scales must contain 1.0 (phase 1 follows the teacher unscaled), got {list(scales)}")


IMITATIONS = ("plain", "dagger")


def check_imitation(imitation: str, dagger_rounds: int, beta_decay: float) -> tuple[str, int, float]:
    """Phase 1's kind and DAgger's settings.

    :param imitation: ``"plain"`` (the paper's: the teacher drives, the nets learn its every step) or
        ``"dagger"`` (round i: the nets drive each control step with probability 1 - beta_decay ** i)
    :param dagger_rounds: DAgger's rounds, an integer >= 1
    :param beta_decay: DAgger's decay of the teacher's share per round, in [0, 1)
    """
    if imitation not in IMITATIONS:
        raise ValueError(f"imitation must be one of {IMITATIONS}, got {imitation!r}")
    if isinstance(dagger_rounds, bool) or not isinstance(dagger_rounds, (int, np.integer)) or dagger_rounds < 1:
        raise ValueError(f"dagger_rounds must be an integer >= 1, got {dagger_rounds!r}")
    if (
        isinstance(beta_decay, bool)
        or not isinstance(beta_decay, (int, float, np.integer, np.floating))
        or not 0.0 <= float(beta_decay) < 1.0
    ):
        raise ValueError(f"beta_decay must be a number in [0, 1), got {beta_decay!r}")
    return imitation, int(dagger_rounds), float(beta_decay)
