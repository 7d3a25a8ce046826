"""Builds the envs the CLI trains and runs: checked env kwargs, rl-zoo3-style ``env_wrapper`` specs,
a Monitor per env (its CSV in the run folder) and a Dummy/Subproc VecEnv."""

from __future__ import annotations

import functools
import importlib
import os
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import gymnasium as gym

import humanoid_walk_env
from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_env.arguments import ARGUMENT_NAMES

if TYPE_CHECKING:
    from stable_baselines3.common.vec_env import VecEnv

ENV_IDS: tuple[str, ...] = tuple(humanoid_walk_env.ENV_IDS)
#: ``train``'s and ``enjoy``'s default: the newest id, whose defaults have no aid.
LATEST_ENV_ID: str = humanoid_walk_env.LATEST_ENV_ID
#: What ``compare`` runs by default: both grounds of v0, the paper's body (``--envs`` picks v1's).
COMPARE_ENV_IDS: tuple[str, ...] = ("HumanoidWalk-v0", "HumanoidWalkSlippery-v0")
VEC_ENVS = ("dummy", "subproc")
# Short names a user may type; the env's own argument names work too.
ENV_KWARG_ALIASES = {"friction": "ground_friction", "assist": "balance_assist"}

WrapperSpec = str | Mapping[str, Any] | Sequence[str | Mapping[str, Any]] | None


def check_env_id(env_id: str) -> str:
    """:param env_id: a registered id of this project
    :raises UsageError: any other id"""
    if env_id not in ENV_IDS:
        raise UsageError(f"--env: unknown env {env_id!r}; allowed: {', '.join(ENV_IDS)}")
    return env_id


def normalise_env_kwargs(env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """Resolve aliases (``friction`` -> ``ground_friction``) and reject names the env does not take.

    :param env_kwargs: keyword arguments for ``HumanoidWalkEnv``
    :raises UsageError: an unknown keyword
    """
    allowed = ARGUMENT_NAMES
    out: dict[str, Any] = {}
    for key, value in env_kwargs.items():
        name = ENV_KWARG_ALIASES.get(key, key)
        if name not in allowed:
            raise UsageError(f"--env-kwargs: unknown key {key!r}; allowed: {', '.join([*ENV_KWARG_ALIASES, *allowed])}")
        out[name] = value
    return out


def import_object(path: str) -> Any:
    """``"package.module.Name"`` -> the object.

    :param path: a dotted import path
    :raises UsageError: nothing of that name can be imported
    """
    module_name, _, attribute = path.rpartition(".")
    try:
        return getattr(importlib.import_module(module_name), attribute)
    except (ImportError, AttributeError, ValueError) as error:
        raise UsageError(f"env_wrapper: cannot import {path!r} ({error})") from error


def wrapper_chain(spec: WrapperSpec) -> list[tuple[Callable[..., gym.Env], dict[str, Any]]]:
    """The wrappers of an rl-zoo3 ``env_wrapper`` entry, innermost first.

    :param spec: None, ``"pkg.Wrapper"``, ``{"pkg.Wrapper": {kwargs}}`` or a list of those
    """
    if spec is None:
        return []
    items = [spec] if isinstance(spec, (str, Mapping)) else list(spec)
    chain: list[tuple[Callable[..., gym.Env], dict[str, Any]]] = []
    for item in items:
        if isinstance(item, str):
            chain.append((import_object(item), {}))
        elif isinstance(item, Mapping) and len(item) == 1:
            ((path, kwargs),) = item.items()
            chain.append((import_object(path), dict(kwargs or {})))
        else:
            raise UsageError(f"env_wrapper: expected 'pkg.Wrapper' or {{'pkg.Wrapper': {{...}}}}, got {item!r}")
    return chain


def make_env(
    env_id: str,
    env_kwargs: Mapping[str, Any],
    env_wrapper: WrapperSpec,
    monitor_file: str | None = None,
    render_mode: str | None = None,
    inner_wrapper: Callable[[gym.Env], gym.Env] | None = None,
) -> gym.Env:
    """One env: ``gymnasium.make`` with the kwargs, a Monitor (inside the action wrappers, as
    rl-zoo3 orders them, so its CSV counts control steps), then the wrappers.

    :param env_id: a registered id
    :param env_kwargs: keyword arguments of the env
    :param env_wrapper: the rl-zoo3 ``env_wrapper`` entry
    :param monitor_file: the Monitor's CSV path (without ``.monitor.csv``), or None for no file
    :param render_mode: ``"rgb_array"`` for video, else None
    :param inner_wrapper: applied right after ``gymnasium.make``, under the action wrappers (a video
        recorder goes there, so that it records every control step, not every agent decision)
    """
    # SB3 (and torch) take seconds to import: only here, once the input has been checked.
    from stable_baselines3.common.monitor import Monitor

    kwargs = dict(env_kwargs)
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    env: gym.Env = gym.make(env_id, **kwargs)
    if inner_wrapper is not None:
        env = inner_wrapper(env)
    env = Monitor(env, filename=monitor_file)
    for wrapper, wrapper_kwargs in wrapper_chain(env_wrapper):
        env = wrapper(env, **wrapper_kwargs)
    return env


def make_vec_env(
    env_id: str,
    env_kwargs: Mapping[str, Any],
    env_wrapper: WrapperSpec,
    n_envs: int = 1,
    seed: int | None = None,
    monitor_dir: str | None = None,
    vec_env: str = "dummy",
) -> VecEnv:
    """``n_envs`` envs in one VecEnv; the Monitor files are ``<monitor_dir>/<rank>.monitor.csv``.

    :param env_id: a registered id
    :param env_kwargs: keyword arguments of the env
    :param env_wrapper: the rl-zoo3 ``env_wrapper`` entry
    :param n_envs: number of envs
    :param seed: seed of the first env (env i gets seed + i), or None
    :param monitor_dir: folder of the Monitor CSVs, or None for none
    :param vec_env: ``"dummy"`` (one process) or ``"subproc"`` (one process per env)
    """
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    if vec_env not in VEC_ENVS:
        raise UsageError(f"--vec-env: unknown {vec_env!r}; allowed: {', '.join(VEC_ENVS)}")
    factories = [
        # functools.partial of a module-level function pickles into SubprocVecEnv's workers.
        functools.partial(
            make_env,
            env_id,
            dict(env_kwargs),
            env_wrapper,
            None if monitor_dir is None else os.path.join(monitor_dir, str(rank)),
        )
        for rank in range(n_envs)
    ]
    venv: VecEnv = SubprocVecEnv(factories) if vec_env == "subproc" else DummyVecEnv(factories)
    if seed is not None:
        venv.seed(seed)
    return venv


def decision_interval(venv: VecEnv) -> int:
    """Control steps per agent step of the envs (1 without an action-repeat wrapper).

    :param venv: the VecEnv
    """
    # has_attr first: a missing attribute inside a SubprocVecEnv worker kills the worker.
    if not venv.has_attr("decision_interval"):
        return 1
    return int(venv.get_attr("decision_interval", indices=[0])[0])
