"""A residual learner over a frozen DAgger student: the student is the controller under ``ResidualActions``, so
a fresh PPO learns a bounded correction to the student's walk instead of fine-tuning the student's weights
(which forgets the walk: ``docs/dagger.md``). Nothing hand-made acts: two nets, the student and the residual.

``wrap_student_residual`` is the factory an rl-zoo3 ``env_wrapper`` entry can name, as
``baselines.residual.wrap_residual`` is for a residual over BalancedGait.
"""

from __future__ import annotations

import pathlib
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from humanoid_walk_env.wrappers import ResidualActions, WalkingReward


class StudentController:
    """A frozen student as a ``ResidualActions`` controller: its greedy action, no recurrent state.

    :param student: a model with SB3's ``predict`` (a loaded DAgger student)
    :raises ValueError: a student without ``predict``
    """

    def __init__(self, student: Any) -> None:
        if not callable(getattr(student, "predict", None)):
            raise ValueError(f"student must be a model with predict(obs, deterministic), got {student!r}")
        self.student = student

    def predict(
        self, observation: np.ndarray, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> tuple[np.ndarray, Any]:
        """The student's greedy action; ``state`` is passed through unchanged."""
        return self.student.predict(observation, deterministic=True)[0], state


def load_student(path: str | pathlib.Path) -> Any:
    """A saved DAgger student (a relative path that does not exist here is looked for in the project's root,
    where ``pretrained/`` lies).

    :param path: the student's model zip
    :raises ValueError: no such file
    """
    from tree_agents.dagger.dagger import DAgger

    found = pathlib.Path(path)
    if not found.is_absolute() and not found.exists():
        found = pathlib.Path(__file__).resolve().parents[2] / found
    if not found.is_file():
        raise ValueError(f"student: no model zip at {str(path)!r}")
    return DAgger.load(str(found), device="cpu")


def wrap_student_residual(
    env: gym.Env,
    student: str | pathlib.Path | Any,
    scale: float = 0.15,
    reward: Mapping[str, Any] | bool | None = None,
) -> gym.Env:
    """``WalkingReward(ResidualActions(env, StudentController(student)))``: the residual's observation is the
    env's own (the student has no phase to append).

    :param env: the student's env (``HumanoidWalk-v1`` with ``BalancedGait.env_kwargs()``, or
        ``HumanoidWalkPerturbed-v2``: the same spaces)
    :param student: the student's model zip, or a loaded model
    :param scale: the residual's reach per action entry, in the env's normalised units (``ResidualActions``)
    :param reward: ``WalkingReward``'s arguments; None: its defaults; False: the env's own reward
    :raises ValueError: a student whose spaces are not the env's, or a bad ``reward``
    """
    if not (reward is None or reward is False or isinstance(reward, Mapping)):
        raise ValueError(f"reward must be a mapping of WalkingReward's arguments, None or False, got {reward!r}")
    model = load_student(student) if isinstance(student, (str, pathlib.Path)) else student
    if getattr(model, "observation_space", env.observation_space) != env.observation_space:
        raise ValueError("student: its observation space is not the env's")
    wrapped: gym.Env = ResidualActions(env, StudentController(model), scale=scale, append_phase=False)
    if reward is False:
        return wrapped
    return WalkingReward(wrapped, **dict(reward or {}))
