"""Builds Stable-Baselines3's DQN, PPO and SAC for the HumanoidWalk envs from one place, with default
hyperparameters in ``baselines/hyperparams/{dqn,ppo,sac}.yml`` (rl-baselines3-zoo's format: one entry per
env id, holding ``n_timesteps``, ``policy``, ``n_envs``, ``env_kwargs``, ``env_wrapper`` and the
algorithm's own keyword arguments), so every comparison uses the same settings."""

from __future__ import annotations

import functools
import importlib
import pathlib
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import gymnasium as gym
import yaml
from stable_baselines3 import DQN, PPO, SAC
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

import humanoid_walk_env  # noqa: F401  (registers the env ids)

ALGOS: dict[str, type[BaseAlgorithm]] = {"dqn": DQN, "ppo": PPO, "sac": SAC}
HYPERPARAMS_DIR = pathlib.Path(__file__).parent / "hyperparams"
#: Keys of an entry that describe the run (the env, the budget), not the algorithm.
RUN_KEYS = ("n_timesteps", "policy", "n_envs", "env_kwargs", "env_wrapper")
#: rl-zoo3 keys this factory does not apply: refused rather than silently dropped.
UNSUPPORTED_KEYS = ("normalize", "frame_stack", "callback", "vec_env_wrapper", "monitor_kwargs")

WrapperSpec = str | Mapping[str, Any] | Sequence[str | Mapping[str, Any]] | None


def _check_algo(algo: str) -> str:
    if algo not in ALGOS:
        raise ValueError(f"algo must be one of {sorted(ALGOS)}, got {algo!r}")
    return algo


def hyperparams_path(algo: str) -> pathlib.Path:
    """The default YAML file of ``algo``.

    :param algo: "dqn", "ppo" or "sac"
    """
    return HYPERPARAMS_DIR / f"{_check_algo(algo)}.yml"


def load_hyperparams(algo: str, env_id: str, path: str | pathlib.Path | None = None) -> dict[str, Any]:
    """A copy of the YAML entry of ``env_id`` for ``algo``.

    :param algo: "dqn", "ppo" or "sac"
    :param env_id: the env id whose entry to read
    :param path: another YAML file in the same format, or None for the default one
    """
    file = hyperparams_path(algo) if path is None else pathlib.Path(path)
    with file.open() as stream:
        entries = yaml.safe_load(stream) or {}
    if env_id not in entries:
        raise ValueError(f"env_id {env_id!r} has no entry in {file}; entries: {sorted(entries)}")
    entry = dict(entries[env_id] or {})
    unsupported = [key for key in UNSUPPORTED_KEYS if key in entry]
    if unsupported:
        raise ValueError(f"hyperparameters {unsupported} of {file} are not supported by baselines.sb3")
    return entry


def _import(path: str) -> Any:
    module_name, _, attribute = path.rpartition(".")
    try:
        return getattr(importlib.import_module(module_name), attribute)
    except (ImportError, AttributeError, ValueError) as error:
        raise ValueError(f"env_wrapper: cannot import {path!r} ({error})") from error


def _apply_wrappers(env: gym.Env, chain: Sequence[tuple[str, dict[str, Any]]]) -> gym.Env:
    for path, kwargs in chain:
        env = _import(path)(env, **kwargs)
    return env


def wrapper_class(spec: WrapperSpec) -> Callable[[gym.Env], gym.Env] | None:
    """The rl-zoo3 ``env_wrapper`` entry as one callable (innermost wrapper first), picklable for
    SubprocVecEnv workers.

    :param spec: None, ``"pkg.Wrapper"``, ``{"pkg.Wrapper": {kwargs}}`` or a list of those
    """
    if spec is None:
        return None
    items = [spec] if isinstance(spec, (str, Mapping)) else list(spec)
    chain: list[tuple[str, dict[str, Any]]] = []
    for item in items:
        if isinstance(item, str):
            chain.append((item, {}))
        elif isinstance(item, Mapping) and len(item) == 1:
            ((path, kwargs),) = item.items()
            chain.append((str(path), dict(kwargs or {})))
        else:
            raise ValueError(f"env_wrapper: expected 'pkg.Wrapper' or {{'pkg.Wrapper': {{...}}}}, got {item!r}")
    for path, _ in chain:
        _import(path)  # fail here, not inside a worker
    return functools.partial(_apply_wrappers, chain=chain)


def make_env(
    env_id: str,
    hyperparams: Mapping[str, Any],
    n_envs: int | None = None,
    seed: int | None = None,
    vec_env_cls: type[VecEnv] = DummyVecEnv,
) -> VecEnv:
    """The VecEnv an entry describes: ``env_kwargs`` to the env, a Monitor, then the ``env_wrapper``
    chain (rl-zoo3's order, so the Monitor counts control steps).

    :param env_id: a registered env id
    :param hyperparams: the entry (``load_hyperparams``)
    :param n_envs: number of envs; None: the entry's ``n_envs`` or 1
    :param seed: seed of the first env, or None
    :param vec_env_cls: DummyVecEnv or SubprocVecEnv
    """
    n = int(n_envs if n_envs is not None else hyperparams.get("n_envs", 1))
    if n < 1:
        raise ValueError(f"n_envs must be >= 1, got {n}")
    return make_vec_env(
        env_id,
        n_envs=n,
        seed=seed,
        env_kwargs=dict(hyperparams.get("env_kwargs") or {}),
        wrapper_class=wrapper_class(hyperparams.get("env_wrapper")),
        vec_env_cls=vec_env_cls,
    )


def build_model(
    algo: str,
    env_id: str = "HumanoidWalk-v0",
    env: VecEnv | gym.Env | None = None,
    overrides: Mapping[str, Any] | None = None,
    seed: int | None = None,
    tensorboard_log: str | None = None,
    verbose: int = 0,
    hyperparams_file: str | pathlib.Path | None = None,
    entry: Mapping[str, Any] | None = None,
) -> BaseAlgorithm:
    """A DQN, PPO or SAC with the YAML defaults of ``env_id``, overridden by ``overrides``.

    :param algo: "dqn", "ppo" or "sac"
    :param env_id: the env id whose YAML entry to use
    :param env: an env to train in; None: built from the entry (``make_env``)
    :param overrides: entry keys that win over the YAML (run keys or algorithm kwargs)
    :param seed: seed of the algorithm and of the built env
    :param tensorboard_log: tensorboard folder, or None
    :param verbose: SB3's verbosity
    :param hyperparams_file: another YAML file, or None for the default one
    :param entry: the entry itself instead of ``env_id``'s in the YAML (the CLI passes the one it resolved, e.g.
        ``HumanoidWalk-v1-residual``, so that no key of ``env_id``'s entry leaks into it)
    :return: the untrained model; train it with ``model.learn(default_timesteps(...), callback=...)``
    """
    base = load_hyperparams(algo, env_id, hyperparams_file) if entry is None else dict(entry)
    hyperparams = {**base, **(overrides or {})}
    if env is None:
        env = make_env(env_id, hyperparams, seed=seed)
    kwargs = {key: value for key, value in hyperparams.items() if key not in RUN_KEYS}
    policy, common = hyperparams.get("policy", "MlpPolicy"), {"seed": seed, "verbose": verbose, "device": "cpu"}
    try:
        return ALGOS[algo](policy, env, tensorboard_log=tensorboard_log, **common, **kwargs)
    except TypeError as error:
        raise ValueError(f"overrides: {algo} rejects the hyperparameters {kwargs}: {error}") from error


def default_timesteps(algo: str, env_id: str = "HumanoidWalk-v0", hyperparams_file: str | None = None) -> int:
    """The entry's ``n_timesteps`` (agent decisions, not control steps).

    :param algo: "dqn", "ppo" or "sac"
    :param env_id: the env id whose YAML entry to read
    :param hyperparams_file: another YAML file, or None for the default one
    """
    return int(load_hyperparams(algo, env_id, hyperparams_file)["n_timesteps"])
