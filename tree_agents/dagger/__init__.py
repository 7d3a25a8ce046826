"""DAgger: a student policy (an SB3 ``ActorCriticPolicy``) distilled from an injected teacher on its own states."""

from tree_agents.dagger.collector import MixedCollector, RoundRollout
from tree_agents.dagger.dagger import DAgger
from tree_agents.dagger.evaluation import StudentEvaluation, evaluate_student
from tree_agents.dagger.policies import StandardizedObservation, student_policy_kwargs
from tree_agents.dagger.ppo import ppo_from_student
from tree_agents.dagger.residual import StudentController, wrap_student_residual
from tree_agents.dagger.teachers import ResidualTeacher, make_teacher

__all__ = [
    "DAgger",
    "MixedCollector",
    "ResidualTeacher",
    "RoundRollout",
    "StandardizedObservation",
    "StudentController",
    "StudentEvaluation",
    "evaluate_student",
    "make_teacher",
    "ppo_from_student",
    "student_policy_kwargs",
    "wrap_student_residual",
]
