"""Reads the facts the metrics need (dt, total mass, reset infos) from a VecEnv, through its wrappers."""

from __future__ import annotations

import math
from typing import Any

from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper


def innermost_vec_env(venv: VecEnv) -> VecEnv:
    """The VecEnv under all VecEnvWrappers: only it keeps the real ``reset_infos`` (a VecEnvWrapper
    such as VecNormalize holds its own, always empty, list).

    :param venv: a VecEnv, possibly wrapped
    """
    while isinstance(venv, VecEnvWrapper):
        venv = venv.venv
    return venv


def dt_and_mass(venv: VecEnv) -> tuple[float, float]:
    """Seconds per control step and body mass of the first env (all envs of a VecEnv share them).

    :param venv: a VecEnv over HumanoidWalkEnv instances
    """
    dt = float(venv.get_attr("dt", indices=[0])[0])
    mass = float(venv.get_attr("total_mass", indices=[0])[0])
    return dt, mass


def toppling_stiffness(venv: VecEnv) -> float:
    """The body's m g h (N*m) of the first env, NaN if the env does not say (the aid reliance's denominator).

    :param venv: a VecEnv over HumanoidWalkEnv instances
    """
    # has_attr first: a missing attribute inside a SubprocVecEnv worker kills the worker.
    if not venv.has_attr("toppling_stiffness"):
        return math.nan
    return float(venv.get_attr("toppling_stiffness", indices=[0])[0])


def reset_infos(venv: VecEnv) -> list[dict[str, Any]]:
    """The infos of the envs' latest resets.

    :param venv: a VecEnv, possibly wrapped
    """
    return list(innermost_vec_env(venv).reset_infos)
