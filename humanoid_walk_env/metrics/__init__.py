"""Walking metrics: forward velocity per interval of simulated time, distance per episode, falls per
minute and mechanical cost of transport, and the gait (cadence, step length, duty factor, double support,
flight, symmetry, walk/run/hop/skip: docs/gait_lab.md). The SB3 callback and the policy runner that log them
under the same tensorboard keys live in ``humanoid_walk_sb3`` (this package needs no SB3); importing them from
here still works for a deprecation period."""

from humanoid_walk_env.metrics.assist_tally import AssistTally
from humanoid_walk_env.metrics.gait_cycle import GaitCycleRecorder, LegCycles
from humanoid_walk_env.metrics.gait_events import GaitEvents, window_tally
from humanoid_walk_env.metrics.gait_parameters import REFERENCE, GaitParameters, GaitTally, gait_parameters
from humanoid_walk_env.metrics.joint_ranges import JOINT_REFERENCE, JointRange, joint_ranges, reference_table
from humanoid_walk_env.metrics.records_writer import write_records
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
    WalkingMetrics,
    WalkingSummary,
    cost_of_transport,
)

__all__ = [
    "JOINT_REFERENCE",
    "KEY_ASSIST_KP",
    "KEY_ASSIST_NEGATIVE_WORK",
    "KEY_ASSIST_POSITIVE_WORK",
    "KEY_ASSIST_RELIANCE",
    "KEY_ASSIST_TORQUE",
    "KEY_COST_OF_TRANSPORT",
    "KEY_COST_OF_TRANSPORT_WITH_ASSIST",
    "KEY_DISTANCE",
    "KEY_DISTANCE_BEFORE_FALL",
    "KEY_EPISODE_LENGTH",
    "KEY_FALLS_PER_MIN",
    "KEY_FORWARD_VELOCITY",
    "REFERENCE",
    "AssistTally",
    "EpisodeRecord",
    "GaitCycleRecorder",
    "GaitEvents",
    "GaitParameters",
    "GaitTally",
    "IntervalRecord",
    "JointRange",
    "LegCycles",
    "WalkingMetrics",
    "WalkingSummary",
    "cost_of_transport",
    "gait_parameters",
    "joint_ranges",
    "reference_table",
    "window_tally",
    "write_records",
]

#: The names that moved to ``humanoid_walk_sb3`` (they need SB3), served from here with a DeprecationWarning.
_MOVED = {"WalkingMetricsCallback": "humanoid_walk_sb3.metrics_callback", "run_policy": "humanoid_walk_sb3.runner"}


def __getattr__(name: str):
    if name in _MOVED:
        from humanoid_walk_env._deprecated import moved

        return getattr(moved(f"humanoid_walk_env.metrics.{name}", _MOVED[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
