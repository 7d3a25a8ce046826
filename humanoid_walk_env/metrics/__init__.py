"""Walking metrics: forward velocity per interval of simulated time, distance per episode, falls per
minute and mechanical cost of transport, with one SB3 callback and one plain runner that log them under
the same tensorboard keys."""

from humanoid_walk_env.metrics.callback import WalkingMetricsCallback
from humanoid_walk_env.metrics.records_writer import write_records
from humanoid_walk_env.metrics.runner import run_policy
from humanoid_walk_env.metrics.walking_metrics import (
    KEY_COST_OF_TRANSPORT,
    KEY_DISTANCE,
    KEY_EPISODE_LENGTH,
    KEY_FALLS_PER_MIN,
    KEY_FORWARD_VELOCITY,
    EpisodeRecord,
    IntervalRecord,
    WalkingMetrics,
    WalkingSummary,
    cost_of_transport,
)

__all__ = [
    "KEY_COST_OF_TRANSPORT",
    "KEY_DISTANCE",
    "KEY_EPISODE_LENGTH",
    "KEY_FALLS_PER_MIN",
    "KEY_FORWARD_VELOCITY",
    "EpisodeRecord",
    "IntervalRecord",
    "WalkingMetrics",
    "WalkingMetricsCallback",
    "WalkingSummary",
    "cost_of_transport",
    "run_policy",
    "write_records",
]
