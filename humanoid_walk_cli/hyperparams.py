"""Reads an agent's hyperparameters from its package's YAML file (rl-baselines3-zoo's format: one entry
per env id) and splits off the keys that describe the run rather than the algorithm."""

from __future__ import annotations

import pathlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import yaml

from humanoid_walk_cli.normalize import normalize_kwargs
from humanoid_walk_cli.parsing import UsageError


@dataclass
class RunSettings:
    """One agent's settings for one env, after the YAML entry and the command-line overrides.

    :param n_timesteps: the entry's training budget in agent steps, or None
    :param policy: the policy name, or None (the algorithm's default)
    :param env_wrapper: the rl-zoo3 ``env_wrapper`` entry, or None
    :param env_kwargs: keyword arguments of the env
    :param n_envs: number of parallel envs, or None
    :param algo_kwargs: every other key: keyword arguments of the algorithm
    :param env_id: the env id the entry is for (some builders read their own YAML defaults by it)
    :param assist_curriculum: keyword arguments of ``AssistCurriculum`` (the entry's ``assist_curriculum``),
        or None for a fixed aid
    :param normalize: ``VecNormalize`` keyword arguments (the entry's ``normalize``, rl-zoo3's key), or None
    :param normalize_entry: the entry's ``normalize`` as written (saved in ``config.yml``, as rl-zoo3 saves it)
    :param callback: the entry's ``callback`` (rl-zoo3's: ``pkg.Class``, ``{pkg.Class: {kwargs}}`` or a list of
        them), or None
    """

    n_timesteps: float | None = None
    policy: str | None = None
    env_wrapper: Any = None
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    n_envs: int | None = None
    algo_kwargs: dict[str, Any] = field(default_factory=dict)
    env_id: str | None = None
    assist_curriculum: dict[str, Any] | None = None
    normalize: dict[str, Any] | None = None
    normalize_entry: Any = None
    callback: Any = None


def read_entry(path: pathlib.Path | None, env_id: str) -> dict[str, Any]:
    """The YAML entry of ``env_id`` (an empty dict when there is no file or no entry).

    :param path: the hyperparameter file, or None for an agent without one
    :param env_id: the env id whose entry to read
    """
    if path is None or not path.exists():
        return {}
    with path.open() as stream:
        entries = yaml.safe_load(stream) or {}
    entry = entries.get(env_id, {})
    return dict(entry or {})


def settings(entry: Mapping[str, Any], overrides: Mapping[str, Any]) -> RunSettings:
    """Merge the overrides into the entry and split it.

    :param entry: the YAML entry
    :param overrides: ``--hyperparams`` values (they win)
    """
    merged = {**entry, **overrides}
    n_timesteps = merged.pop("n_timesteps", None)
    if n_timesteps is not None and (not isinstance(n_timesteps, (int, float)) or n_timesteps < 1):
        raise UsageError(f"--hyperparams: n_timesteps must be a number >= 1, got {n_timesteps!r}")
    env_kwargs = merged.pop("env_kwargs", None) or {}
    if not isinstance(env_kwargs, Mapping):
        raise UsageError(f"--hyperparams: env_kwargs must be a mapping, got {env_kwargs!r}")
    n_envs = merged.pop("n_envs", None)
    curriculum = merged.pop("assist_curriculum", None)
    if curriculum is True:
        curriculum = {}
    if curriculum is not None and curriculum is not False and not isinstance(curriculum, Mapping):
        raise UsageError(f"--hyperparams: assist_curriculum must be a mapping or true/false, got {curriculum!r}")
    normalize_entry = merged.pop("normalize", None)
    normalize = normalize_kwargs(normalize_entry, merged.get("gamma"))
    callback = merged.pop("callback", None)
    if callback is not None:
        callback_chain(callback)  # a malformed entry is refused before any env is built
    # rl-zoo3 keys this CLI does not apply: say so rather than pass them to the algorithm.
    for unsupported in ("frame_stack", "vec_env_wrapper"):
        if unsupported in merged:
            raise UsageError(f"--hyperparams: {unsupported!r} is not supported by humanoid-walk")
    return RunSettings(
        n_timesteps=None if n_timesteps is None else float(n_timesteps),
        policy=merged.pop("policy", None),
        env_wrapper=merged.pop("env_wrapper", None),
        env_kwargs=dict(env_kwargs),
        n_envs=None if n_envs is None else int(n_envs),
        algo_kwargs=merged,
        assist_curriculum=dict(curriculum) if isinstance(curriculum, Mapping) else None,
        normalize=normalize,
        normalize_entry=normalize_entry if normalize is not None else None,
        callback=callback,
    )


def callback_chain(spec: Any) -> list[tuple[str, dict[str, Any]]]:
    """The callbacks of an rl-zoo3 ``callback`` entry as (dotted path, keyword arguments), in order.

    :param spec: ``"pkg.Class"``, ``{"pkg.Class": {kwargs}}`` or a list of those
    :raises UsageError: any other form
    """
    items = [spec] if isinstance(spec, (str, Mapping)) else spec
    if not isinstance(items, list):
        raise UsageError(f"callback: expected 'pkg.Class', {{'pkg.Class': {{...}}}} or a list of them, got {spec!r}")
    chain: list[tuple[str, dict[str, Any]]] = []
    for item in items:
        if isinstance(item, str) and "." in item:
            chain.append((item, {}))
        elif isinstance(item, Mapping) and len(item) == 1:
            ((path, kwargs),) = item.items()
            if not isinstance(path, str) or "." not in path or not isinstance(kwargs or {}, Mapping):
                raise UsageError(f"callback: expected {{'pkg.Class': {{kwargs}}}}, got {item!r}")
            chain.append((path, dict(kwargs or {})))
        else:
            raise UsageError(f"callback: expected 'pkg.Class' or {{'pkg.Class': {{...}}}}, got {item!r}")
    return chain
