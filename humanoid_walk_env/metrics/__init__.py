"""Walking metrics: forward velocity per interval of simulated time, distance per episode, falls per
minute and mechanical cost of transport, and the gait (cadence, step length, duty factor, double support,
flight, symmetry, walk/run/hop/skip: docs/gait_lab.md), with one SB3 callback and one plain runner that log
them under the same tensorboard keys."""

from humanoid_walk_env.metrics.assist_tally import AssistTally
from humanoid_walk_env.metrics.callback import WalkingMetricsCallback
from humanoid_walk_env.metrics.gait_cycle import GaitCycleRecorder, LegCycles
from humanoid_walk_env.metrics.gait_events import GaitEvents, window_tally
from humanoid_walk_env.metrics.gait_parameters import REFERENCE, GaitParameters, GaitTally, gait_parameters
from humanoid_walk_env.metrics.joint_ranges import JOINT_REFERENCE, JointRange, joint_ranges, reference_table
from humanoid_walk_env.metrics.records_writer import write_records
from humanoid_walk_env.metrics.runner import run_policy
from humanoid_walk_env.metrics.walking_metrics import (
    KEY_ASSIST_KP,
    KEY_ASSIST_NEGATIVE_WORK,
    KEY_ASSIST_POSITIVE_WORK,
    KEY_ASSIST_RELIANCE,
    KEY_ASSIST_TORQUE,
    KEY_COST_OF_TRANSPORT,
    KEY_COST_OF_TRANSPORT_WITH_ASSIST,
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
    "JOINT_REFERENCE",
    "KEY_ASSIST_KP",
    "KEY_ASSIST_NEGATIVE_WORK",
    "KEY_ASSIST_POSITIVE_WORK",
    "KEY_ASSIST_RELIANCE",
    "KEY_ASSIST_TORQUE",
    "KEY_COST_OF_TRANSPORT",
    "KEY_COST_OF_TRANSPORT_WITH_ASSIST",
    "KEY_DISTANCE",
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
    "WalkingMetricsCallback",
    "WalkingSummary",
    "cost_of_transport",
    "gait_parameters",
    "joint_ranges",
    "reference_table",
    "run_policy",
    "window_tally",
    "write_records",
]
