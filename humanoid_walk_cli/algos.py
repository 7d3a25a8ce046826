"""The agent registry: each algo name -> its hyperparameter file, its default action wrapper, and how to
build, save and load it. The paper's lesson (findings.md) sets the defaults: the discrete learners decide
every 5 control steps over rate-limited postures; PPO acts on the continuous joint targets."""

from __future__ import annotations

import importlib
import pathlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from stable_baselines3.common.vec_env import VecEnv

from humanoid_walk_cli.hyperparams import RunSettings
from humanoid_walk_cli.parsing import UsageError


class Agent(Protocol):
    """What every agent offers: SB3's ``predict``."""

    def predict(
        self, observation: Any, state: Any = None, episode_start: Any = None, deterministic: bool = False
    ) -> Any:
        """SB3's policy interface."""
        ...


#: Builds an agent for a VecEnv: (venv, settings, seed, tensorboard folder or None) -> agent.
Builder = Callable[[VecEnv, RunSettings, "int | None", "str | None"], Agent]

POSTURES = {"humanoid_walk_env.wrappers.PostureActions": {"decision_interval": 5}}
NN_WRAPPER = "tree_agents.nn_delayed_q.make_env.wrap_for_nn_delayed_q"


@dataclass(frozen=True)
class AlgoSpec:
    """One agent of the comparison.

    :param name: the command-line name
    :param label: the name in plots and tables
    :param hyperparams: (package, file name) of its rl-zoo3 YAML under ``<package>/hyperparams/``, or None
    :param default_wrapper: the ``env_wrapper`` when its YAML gives none
    :param learner: True for an SB3 algorithm that trains and saves a zip; False for a fixed policy
    :param build: makes the agent
    :param algo_class: dotted path of the SB3 class that ``load`` reads a zip with (learners only)
    """

    name: str
    label: str
    hyperparams: tuple[str, str] | None
    default_wrapper: Any
    learner: bool
    build: Builder
    algo_class: str | None = None

    def hyperparams_path(self) -> pathlib.Path | None:
        """The YAML file, or None for an agent without one."""
        if self.hyperparams is None:
            return None
        package, file_name = self.hyperparams
        return pathlib.Path(importlib.import_module(package).__file__).parent / "hyperparams" / file_name

    def load(self, path: str, venv: VecEnv) -> Agent:
        """Load a saved learner.

        :param path: the model zip
        :param venv: the env to run it in
        """
        if self.algo_class is None:
            raise UsageError(f"--algo: {self.name} has no saved model to load")
        module_name, _, class_name = self.algo_class.rpartition(".")
        cls = getattr(importlib.import_module(module_name), class_name)
        return cls.load(path, env=venv, device="cpu")


def _random(venv: VecEnv, settings: RunSettings, seed: int | None, tb: str | None) -> Agent:
    from baselines import RandomAgent

    return RandomAgent(venv, seed=seed, **settings.algo_kwargs)


def _hand_coded(venv: VecEnv, settings: RunSettings, seed: int | None, tb: str | None) -> Agent:
    from baselines import HandCodedGait

    return HandCodedGait(venv, **settings.algo_kwargs)


def _sb3_builder(class_path: str, default_policy: str, extra: dict[str, Any] | None = None) -> Builder:
    """A builder for an SB3-style class: ``cls(policy, env, seed=, tensorboard_log=, **kwargs)``."""

    def build(venv: VecEnv, settings: RunSettings, seed: int | None, tb: str | None) -> Agent:
        module_name, _, class_name = class_path.rpartition(".")
        cls = getattr(importlib.import_module(module_name), class_name)
        kwargs = {**(extra or {}), **settings.algo_kwargs}
        try:
            return cls(settings.policy or default_policy, venv, seed=seed, tensorboard_log=tb, device="cpu", **kwargs)
        except TypeError as error:
            # An unknown --hyperparams key lands here: name it as a usage error, not a crash.
            raise UsageError(f"--hyperparams: {class_name} rejects the settings {kwargs}: {error}") from error

    return build


ALGOS: dict[str, AlgoSpec] = {
    spec.name: spec
    for spec in (
        AlgoSpec("random", "random", None, None, False, _random),
        AlgoSpec("hand-coded", "hand-coded gait", None, None, False, _hand_coded),
        AlgoSpec(
            "tree-q",
            "tree Q (PartitionTreeQ)",
            ("tree_agents", "tree_q.yml"),
            [POSTURES],
            True,
            _sb3_builder("tree_agents.PartitionTreeQ", "TreeQPolicy"),
            "tree_agents.PartitionTreeQ",
        ),
        AlgoSpec(
            "dqn",
            "DQN",
            ("baselines", "dqn.yml"),
            [POSTURES],
            True,
            _sb3_builder("stable_baselines3.DQN", "MlpPolicy"),
            "stable_baselines3.DQN",
        ),
        AlgoSpec(
            "ppo",
            "PPO",
            ("baselines", "ppo.yml"),
            None,
            True,
            _sb3_builder("stable_baselines3.PPO", "MlpPolicy"),
            "stable_baselines3.PPO",
        ),
    )
}


def get_algo(name: str) -> AlgoSpec:
    """:param name: an algo name
    :raises UsageError: an unknown name"""
    if name not in ALGOS:
        raise UsageError(f"--algo: unknown algo {name!r}; allowed: {', '.join(ALGOS)}")
    return ALGOS[name]
