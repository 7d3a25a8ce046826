"""Wrappers for HumanoidWalkEnv: discrete actions (postures, joint steps, scaled controller steps, controller
commands), a residual over a controller (Box), a walking reward, and the paper's discrete gait state."""

from humanoid_walk_env.wrappers.controller_commands import (
    COMMAND_PREFIX,
    CommandedController,
    ControllerCommandActions,
)
from humanoid_walk_env.wrappers.discrete_state import (
    BOTH_FEET,
    LEFT_FOOT,
    NO_FOOT,
    RIGHT_FOOT,
    GaitStateEncoder,
    foot_contact_class,
    head_class,
    phase_bin,
)
from humanoid_walk_env.wrappers.joint_delta_actions import JointDeltaActions
from humanoid_walk_env.wrappers.posture_actions import PostureActions
from humanoid_walk_env.wrappers.residual_actions import (
    CONTROLLER_ACTION_PREFIX,
    ResidualActions,
    ResidualController,
)
from humanoid_walk_env.wrappers.scaled_controller_actions import (
    PHASE_NAME,
    SAGITTAL_LEG_JOINTS,
    JointController,
    ScaledControllerActions,
)
from humanoid_walk_env.wrappers.target_stepper import TargetStepper
from humanoid_walk_env.wrappers.walking_reward import WalkingReward

__all__ = [
    "BOTH_FEET",
    "COMMAND_PREFIX",
    "CONTROLLER_ACTION_PREFIX",
    "LEFT_FOOT",
    "NO_FOOT",
    "PHASE_NAME",
    "RIGHT_FOOT",
    "SAGITTAL_LEG_JOINTS",
    "CommandedController",
    "ControllerCommandActions",
    "GaitStateEncoder",
    "JointController",
    "JointDeltaActions",
    "PostureActions",
    "ResidualActions",
    "ResidualController",
    "ScaledControllerActions",
    "TargetStepper",
    "WalkingReward",
    "foot_contact_class",
    "head_class",
    "phase_bin",
]
