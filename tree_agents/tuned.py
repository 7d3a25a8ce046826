"""Every learner's tuned settings together with the env they were tuned on, in one call.

A hyperparameter entry (rl-baselines3-zoo's format, one per env id, in ``tree_agents/hyperparams/``
and ``baselines/hyperparams/``) describes the model's arguments *and* the env: ``env_kwargs`` (the
balance aid is on in every entry of this project) and ``env_wrapper`` (the action set). Taking the
model arguments alone and applying them to ``gym.make(env_id)`` trains on another env: unaided, with
continuous actions, where nothing walks. ``tuned_setup`` returns both::

    from tree_agents import PartitionTreeQ
    from tree_agents.tuned import n_timesteps, tuned_setup

    model_kwargs, env = tuned_setup("tree-q", "HumanoidWalk-v0", seed=0)
    model = PartitionTreeQ(env=env, seed=0, **model_kwargs)   # model_kwargs holds the policy too
    model.learn(n_timesteps("tree-q", "HumanoidWalk-v0"))

The same call serves ``"nn-delayed-q"``, ``"dqn"`` and ``"ppo"``; ``ALGO_CLASSES`` names the class of each.
"""

from __future__ import annotations

import importlib
import pathlib
from collections.abc import Mapping
from typing import Any

from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv

from baselines import sb3

HYPERPARAMS_FILES: dict[str, pathlib.Path] = {
    "tree-q": pathlib.Path(__file__).resolve().parent / "hyperparams" / "tree_q.yml",
    "nn-delayed-q": pathlib.Path(__file__).resolve().parent / "hyperparams" / "nn_delayed_q.yml",
    "dqn": sb3.hyperparams_path("dqn"),
    "ppo": sb3.hyperparams_path("ppo"),
}
#: The class each entry's model arguments are for (dotted paths: imported on use).
ALGO_CLASSES: dict[str, str] = {
    "tree-q": "tree_agents.PartitionTreeQ",
    "nn-delayed-q": "tree_agents.NNDelayedQ",
    "dqn": "stable_baselines3.DQN",
    "ppo": "stable_baselines3.PPO",
}


def _check_algo(algo: str) -> str:
    if algo not in HYPERPARAMS_FILES:
        raise ValueError(f"algo must be one of {sorted(HYPERPARAMS_FILES)}, got {algo!r}")
    return algo


def tuned_entry(algo: str, env_id: str = "HumanoidWalk-v0") -> dict[str, Any]:
    """A copy of the whole YAML entry of ``env_id`` for ``algo`` (model arguments and env keys).

    :param algo: "tree-q", "nn-delayed-q", "dqn" or "ppo"
    :param env_id: an env id with an entry in the algo's file
    """
    return sb3.load_hyperparams(_check_algo(algo), env_id, path=HYPERPARAMS_FILES[algo])


def n_timesteps(algo: str, env_id: str = "HumanoidWalk-v0") -> int:
    """The entry's training budget, in agent steps (``learn``'s ``total_timesteps``).

    :param algo: "tree-q", "nn-delayed-q", "dqn" or "ppo"
    :param env_id: an env id with an entry in the algo's file
    """
    return int(tuned_entry(algo, env_id)["n_timesteps"])


def algo_class(algo: str) -> type:
    """The SB3-style class of ``algo`` (PartitionTreeQ, NNDelayedQ, DQN or PPO).

    :param algo: "tree-q", "nn-delayed-q", "dqn" or "ppo"
    """
    module_name, _, class_name = ALGO_CLASSES[_check_algo(algo)].rpartition(".")
    return getattr(importlib.import_module(module_name), class_name)


def tuned_setup(
    algo: str,
    env_id: str = "HumanoidWalk-v0",
    seed: int | None = None,
    n_envs: int | None = None,
    env_kwargs: Mapping[str, Any] | None = None,
    vec_env_cls: type[VecEnv] = DummyVecEnv,
) -> tuple[dict[str, Any], VecEnv]:
    """The model arguments of an entry and the env it describes.

    :param algo: "tree-q", "nn-delayed-q", "dqn" or "ppo"
    :param env_id: an env id with an entry in the algo's file
    :param seed: seed of the first env (the model's own seed is the caller's to pass)
    :param n_envs: number of envs; None: the entry's ``n_envs`` or 1
    :param env_kwargs: env arguments that win over the entry's (e.g. ``{"assist_kp": 750.0}``)
    :param vec_env_cls: DummyVecEnv or SubprocVecEnv
    :return: ``(model_kwargs, env)``: ``model_kwargs`` holds ``policy`` and the algorithm's keyword
        arguments (``cls(env=env, **model_kwargs)``); ``env`` is the VecEnv of ``env_kwargs`` and the
        ``env_wrapper`` chain, each env under a Monitor, as ``humanoid-walk train`` builds it
    """
    entry = tuned_entry(algo, env_id)
    if env_kwargs:
        entry["env_kwargs"] = {**(entry.get("env_kwargs") or {}), **env_kwargs}
    env = sb3.make_env(env_id, entry, n_envs=n_envs, seed=seed, vec_env_cls=vec_env_cls)
    model_kwargs = {key: value for key, value in entry.items() if key not in sb3.RUN_KEYS}
    model_kwargs["policy"] = entry.get("policy", "MlpPolicy")
    return model_kwargs, env
