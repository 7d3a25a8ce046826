"""Writes walking-metric records as tensorboard scalars, one place for the keys and the x-axis."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Protocol

from humanoid_walk_env.metrics.walking_metrics import (
    KEY_ASSIST_KP,
    KEY_ASSIST_NEGATIVE_WORK,
    KEY_ASSIST_POSITIVE_WORK,
    KEY_ASSIST_RELIANCE,
    KEY_ASSIST_TORQUE,
    KEY_COST_OF_TRANSPORT,
    KEY_COST_OF_TRANSPORT_WITH_ASSIST,
    KEY_DISTANCE,
    KEY_DISTANCE_BEFORE_FALL,
    KEY_EPISODE_LENGTH,
    KEY_FALLS_PER_MIN,
    KEY_FORWARD_VELOCITY,
    EpisodeRecord,
    IntervalRecord,
)


class ScalarWriter(Protocol):
    """What the writer needs from ``torch.utils.tensorboard.SummaryWriter``."""

    def add_scalar(self, tag: str, scalar_value: float, global_step: int) -> None: ...


def interval_scalars(record: IntervalRecord) -> dict[str, float]:
    """The scalars an interval contributes (the cost of transport and the gait figures where defined).

    :param record: a finished interval
    """
    scalars = {KEY_FORWARD_VELOCITY: record.forward_velocity, KEY_FALLS_PER_MIN: record.falls_per_min}
    optional = {
        KEY_COST_OF_TRANSPORT: record.cost_of_transport,
        KEY_ASSIST_KP: record.assist_kp,
        KEY_ASSIST_TORQUE: record.assist_torque,
        KEY_ASSIST_RELIANCE: record.assist_reliance,
        KEY_ASSIST_POSITIVE_WORK: record.assist_positive_work,
        KEY_ASSIST_NEGATIVE_WORK: record.assist_negative_work,
        KEY_COST_OF_TRANSPORT_WITH_ASSIST: record.cost_of_transport_with_assist,
    }
    scalars.update({key: value for key, value in optional.items() if not math.isnan(value)})
    if record.gait is not None:
        # ``gait/*``: only the figures the interval defines (a figure that is n/a leaves a gap).
        scalars.update(record.gait.scalars())
    return scalars


def episode_scalars(record: EpisodeRecord) -> dict[str, float]:
    """The scalars an episode contributes.

    :param record: a finished episode
    """
    return {
        KEY_DISTANCE: record.distance,
        KEY_DISTANCE_BEFORE_FALL: record.distance_before_fall,
        KEY_EPISODE_LENGTH: float(record.length),
    }


def write_records(writer: ScalarWriter, intervals: Iterable[IntervalRecord], episodes: Iterable[EpisodeRecord]) -> None:
    """Write records with the pooled control steps as the x-axis, so that agents with different
    decision intervals (and baselines that are not SB3 algorithms) line up on simulated time.

    :param writer: a tensorboard SummaryWriter (or anything with ``add_scalar``)
    :param intervals: finished intervals
    :param episodes: finished episodes
    """
    for interval in intervals:
        for key, value in interval_scalars(interval).items():
            writer.add_scalar(key, value, interval.control_steps)
    for episode in episodes:
        for key, value in episode_scalars(episode).items():
            writer.add_scalar(key, value, episode.control_steps)
