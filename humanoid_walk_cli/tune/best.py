"""Writes a study's best trial as a hyperparameter file in the package's format (rl-baselines3-zoo's:
one entry per env id), which ``train`` and ``compare`` read when it replaces or is merged into the
algo's file under ``<package>/hyperparams/``."""

from __future__ import annotations

import os
import pathlib
import tempfile
from typing import Any

import optuna
import yaml
from optuna.trial import TrialState

from humanoid_walk_cli.hyperparams import read_entry
from humanoid_walk_cli.tune.objective import HYPERPARAMS_ATTR, WRAPPER_ATTR, TuneConfig


def best_trial(study: optuna.Study) -> optuna.trial.FrozenTrial | None:
    """The finished trial with the highest value, or None if no trial completed.

    :param study: the study (maximising)
    """
    complete = study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
    return max(complete, key=lambda t: t.value) if complete else None


def best_entry(config: TuneConfig, trial: optuna.trial.FrozenTrial) -> dict[str, Any]:
    """The YAML entry of the trial: the algo's current entry for the env (budget, policy, env
    arguments), the study's fixed overrides, then the trial's values and env wrapper.

    :param config: the study's settings
    :param trial: a finished trial of the study
    """
    spec_path = _hyperparams_path(config.algo)
    entry = read_entry(spec_path, config.env_id)
    entry.update(config.hyperparams)
    entry.update(trial.user_attrs.get(HYPERPARAMS_ATTR, {}))
    if trial.user_attrs.get(WRAPPER_ATTR) is not None:
        entry["env_wrapper"] = trial.user_attrs[WRAPPER_ATTR]
    if config.env_kwargs:
        entry["env_kwargs"] = {**(entry.get("env_kwargs") or {}), **config.env_kwargs}
    if config.n_timesteps is not None and "n_timesteps" not in entry:
        entry["n_timesteps"] = config.n_timesteps
    return entry


def _hyperparams_path(algo: str) -> pathlib.Path | None:
    from humanoid_walk_cli.algos import get_algo

    return get_algo(algo).hyperparams_path()


def write_best(path: pathlib.Path, config: TuneConfig, study: optuna.Study) -> optuna.trial.FrozenTrial | None:
    """Write (or update the env's entry of) ``path`` with the best trial; other env ids are kept.

    The file is replaced in one rename, so workers finishing together never leave half a file.

    :param path: the YAML file
    :param config: the study's settings
    :param study: the study
    :return: the best trial, or None (and nothing written) if no trial completed
    """
    trial = best_trial(study)
    if trial is None:
        return None
    entries: dict[str, Any] = {}
    if path.exists():
        entries = yaml.safe_load(path.read_text()) or {}
    entries[config.env_id] = best_entry(config, trial)
    header = (
        f"# {config.algo} hyperparameters in rl-baselines3-zoo's format, written by `humanoid-walk tune`.\n"
        f"# {config.env_id}: study {study.study_name!r}, trial {trial.number}, "
        f"forward velocity {trial.value:.3f} m/s in a greedy run of {config.eval_steps} control steps.\n"
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w") as stream:
        stream.write(header + yaml.safe_dump(entries, sort_keys=False))
    os.replace(tmp, path)
    return trial
