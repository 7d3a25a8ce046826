"""``VecNormalize`` as rl-baselines3-zoo applies it: the YAML's ``normalize:`` (``true``, or a mapping of
VecNormalize's keyword arguments such as ``{norm_obs: true, norm_reward: false}``) wraps the training VecEnv;
its running statistics are saved beside the model as ``<run>/<env>/vecnormalize.pkl``; and whoever plays the
model (``enjoy``, ``compare``'s evaluation, ``ladder``, the shipped walkers) loads them with ``training=False``
and ``norm_reward=False``, so that the policy sees observations scaled as in training and the statistics stay
as saved. A learner trained on normalised observations and played without them acts on the wrong inputs."""

from __future__ import annotations

import copy
import math
import pathlib
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import gymnasium as gym

from humanoid_walk_cli.parsing import UsageError

if TYPE_CHECKING:
    from stable_baselines3.common.vec_env import VecEnv, VecNormalize

#: The statistics' file name inside ``<run>/<env>/``, as rl-zoo3 names it.
VECNORMALIZE_FILE = "vecnormalize.pkl"
#: The statistics of ``best_model.zip`` (``examples/residual_learning_curve.py`` keeps the best model's beside it).
BEST_VECNORMALIZE_FILE = "best_vecnormalize.pkl"
#: VecNormalize's keyword arguments a YAML may set (``venv`` and ``training`` are the CLI's).
_BOOL_KEYS = ("norm_obs", "norm_reward")
_POSITIVE_KEYS = ("clip_obs", "clip_reward", "epsilon")
ALLOWED_KEYS = (*_BOOL_KEYS, *_POSITIVE_KEYS, "gamma", "norm_obs_keys")


def normalize_kwargs(value: Any, gamma: Any = None) -> dict[str, Any] | None:
    """The VecNormalize keyword arguments of a ``normalize:`` value, checked; None when it is off.

    As rl-zoo3: ``true`` normalises observations and rewards with VecNormalize's defaults, a mapping gives its
    arguments, and the algorithm's ``gamma`` (when it has one) becomes the reward normaliser's discount unless
    the mapping sets its own. rl-zoo3's Python-string form (``"dict(norm_obs=True)"``) is not evaluated here:
    write the mapping instead.

    :param value: the entry's ``normalize`` (None, a bool or a mapping)
    :param gamma: the algorithm's discount factor, or None
    :raises UsageError: (a ValueError) any other value, an unknown key or a bad setting, naming ``normalize``
    """
    if value is None or value is False:
        return None
    if value is True:
        kwargs: dict[str, Any] = {}
    elif isinstance(value, Mapping):
        kwargs = dict(value)
    else:
        raise UsageError(
            f"normalize: must be true/false or a mapping of VecNormalize arguments "
            f"(e.g. {{norm_obs: true, norm_reward: false}}), got {value!r}"
        )
    unknown = [k for k in kwargs if k not in ALLOWED_KEYS]
    if unknown:
        raise UsageError(f"normalize: unknown key(s) {unknown}; allowed: {', '.join(ALLOWED_KEYS)}")
    for key in _BOOL_KEYS:
        if key in kwargs and not isinstance(kwargs[key], bool):
            raise UsageError(f"normalize: {key} must be true or false, got {kwargs[key]!r}")
    for key in _POSITIVE_KEYS:
        if key in kwargs and not _positive(kwargs[key]):
            raise UsageError(f"normalize: {key} must be a finite number > 0, got {kwargs[key]!r}")
    if "gamma" not in kwargs and gamma is not None:
        kwargs["gamma"] = gamma
    if "gamma" in kwargs and not (_positive(kwargs["gamma"]) and kwargs["gamma"] <= 1):
        raise UsageError(f"normalize: gamma must be a number in (0, 1], got {kwargs['gamma']!r}")
    keys = kwargs.get("norm_obs_keys")
    if keys is not None and (not isinstance(keys, list) or not all(isinstance(k, str) for k in keys)):
        raise UsageError(f"normalize: norm_obs_keys must be a list of observation keys, got {keys!r}")
    return kwargs


def _positive(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value) and value > 0


def stats_path(run_dir: pathlib.Path, env_id: str) -> pathlib.Path:
    """Where a run keeps its statistics: ``<run>/<env>/vecnormalize.pkl``.

    :param run_dir: the run folder
    :param env_id: the env id
    """
    return pathlib.Path(run_dir) / env_id / VECNORMALIZE_FILE


def wrap_for_training(venv: VecEnv, kwargs: Mapping[str, Any]) -> VecNormalize:
    """A fresh ``VecNormalize`` over the training VecEnv.

    :param venv: the VecEnv
    :param kwargs: checked keyword arguments (:func:`normalize_kwargs`)
    """
    from stable_baselines3.common.vec_env import VecNormalize

    return VecNormalize(venv, **dict(kwargs))


def frozen_copy(venv: VecEnv, trained: VecNormalize) -> VecNormalize:
    """``venv`` normalised exactly as training normalises now, frozen: the training ``VecNormalize``'s settings
    (``norm_obs``, ``norm_obs_keys``, ``clip_obs``, ``epsilon``, ``gamma``) and a copy of its statistics, with
    ``training=False`` and ``norm_reward=False`` (SB3's ``sync_envs_normalization`` copies only the statistics:
    an evaluation built with VecNormalize's defaults would clip at 10 and add 1e-8 whatever the YAML set).

    :param venv: the evaluation VecEnv
    :param trained: the training VecNormalize
    """
    from stable_baselines3.common.vec_env import VecNormalize

    frozen = VecNormalize(
        venv,
        training=False,
        norm_obs=trained.norm_obs,
        norm_reward=False,
        clip_obs=trained.clip_obs,
        clip_reward=trained.clip_reward,
        gamma=trained.gamma,
        epsilon=trained.epsilon,
        norm_obs_keys=trained.norm_obs_keys,
    )
    frozen.obs_rms = copy.deepcopy(trained.obs_rms)
    frozen.ret_rms = copy.deepcopy(trained.ret_rms)
    return frozen


def load_for_eval(venv: VecEnv, path: pathlib.Path | str) -> VecNormalize:
    """Saved statistics over ``venv``, frozen: ``training=False`` (no update) and ``norm_reward=False``
    (the rewards reported are the env's own), as rl-zoo3's ``enjoy`` loads them.

    :param venv: the VecEnv to play in
    :param path: the saved ``vecnormalize.pkl``
    :raises UsageError: no such file
    """
    from stable_baselines3.common.vec_env import VecNormalize

    from humanoid_walk_sb3.model_files import ModelFileError, load_model

    if not pathlib.Path(path).exists():
        raise UsageError(f"-f/--folder: the run was trained with normalize but has no statistics {path}")
    try:
        normalizer = load_model(VecNormalize, path, venv=venv)
    except ModelFileError as error:
        raise UsageError(str(error)) from error
    normalizer.training = False
    normalizer.norm_reward = False
    return normalizer


def used_normalize(config: Mapping[str, Any]) -> bool:
    """Whether a run's ``config.yml`` says it trained on normalised envs (rl-zoo3's ``normalize`` key).

    :param config: the saved config
    """
    return bool(config.get("normalize", False))


def maybe_load(venv: VecEnv, config: Mapping[str, Any], path: pathlib.Path | str) -> VecEnv:
    """``venv`` with the run's saved statistics when its config says ``normalize``, else ``venv`` itself.

    :param venv: the VecEnv to play in
    :param config: the run's saved config
    :param path: the run's ``vecnormalize.pkl``
    """
    return load_for_eval(venv, path) if used_normalize(config) else venv


class NormalizedObservations(gym.ObservationWrapper):
    """One env's observations scaled by frozen VecNormalize statistics (``enjoy`` plays a single env, not a
    VecEnv): the same ``normalize_obs`` the policy saw in training.

    :param env: the env to play in
    :param path: the saved ``vecnormalize.pkl``
    """

    def __init__(self, env: gym.Env, path: pathlib.Path | str) -> None:
        from stable_baselines3.common.vec_env import DummyVecEnv

        super().__init__(env)
        # VecNormalize.load checks the statistics against a VecEnv's spaces: a view of this env (not stepped).
        self.normalizer = load_for_eval(DummyVecEnv([lambda: env]), path)

    def observation(self, observation: Any) -> Any:
        """:param observation: the env's observation
        :return: it, normalised"""
        return self.normalizer.normalize_obs(observation)
