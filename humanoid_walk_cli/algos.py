"""The agent registry: each algo name -> its hyperparameter file, its default action wrapper, and how to
build, save and load it. The paper's lesson (and the prototype's) sets the defaults: the discrete learners decide
every 5 control steps over rate-limited postures; PPO acts on the continuous joint targets."""

from __future__ import annotations

import importlib
import pathlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

from humanoid_walk_cli.hyperparams import RunSettings
from humanoid_walk_cli.parsing import UsageError

if TYPE_CHECKING:  # SB3 (and torch) take seconds to import: the CLI checks its input first
    from stable_baselines3.common.vec_env import VecEnv


class Agent(Protocol):
    """What every agent offers: SB3's ``predict``."""

    def predict(
        self, observation: Any, state: Any = None, episode_start: Any = None, deterministic: bool = False
    ) -> Any:
        """SB3's policy interface."""
        ...


#: Builds an agent for a VecEnv: (venv, settings, seed, tensorboard folder or None) -> agent.
Builder = Callable[["VecEnv", RunSettings, "int | None", "str | None"], Agent]

POSTURES = {"humanoid_walk_env.wrappers.PostureActions": {"decision_interval": 5}}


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
    :param presets: ``module:NAME`` of a mapping preset name -> settings, which ``--hyperparams
        preset:NAME`` applies over the YAML entry (the other ``--hyperparams`` keys win over it)
    :param env_ids: the env ids it can act in (None: every one); ``compare`` skips the others
    :param load_kwargs: keyword arguments of ``load`` (an off-policy learner played needs no replay buffer:
        ``buffer_size`` 1, as rl-zoo3's ``enjoy`` loads it)
    """

    name: str
    label: str
    hyperparams: tuple[str, str] | None
    default_wrapper: Any
    learner: bool
    build: Builder
    algo_class: str | None = None
    presets: str | None = None
    env_ids: tuple[str, ...] | None = None
    load_kwargs: tuple[tuple[str, Any], ...] = ()

    def with_preset(self, overrides: dict[str, Any]) -> dict[str, Any]:
        """``overrides`` with a ``preset`` key replaced by the preset's settings (the others win).

        :param overrides: the ``--hyperparams`` values
        :raises UsageError: an unknown preset, or one for an agent without presets
        """
        if "preset" not in overrides:
            return dict(overrides)
        rest = {k: v for k, v in overrides.items() if k != "preset"}
        name = overrides["preset"]
        known: dict[str, Any] = {}
        if self.presets is not None:
            module_name, _, attribute = self.presets.partition(":")
            known = getattr(importlib.import_module(module_name), attribute)
        if name not in known:
            allowed = ", ".join(known) or "none"
            raise UsageError(f"--hyperparams: preset {name!r} is unknown for {self.name} (allowed: {allowed})")
        return {**known[name], **rest}

    def supports(self, env_id: str) -> bool:
        """:param env_id: a registered id
        :return: whether this agent can act in it"""
        return self.env_ids is None or env_id in self.env_ids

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
        from humanoid_walk_sb3.model_files import ModelFileError, load_model

        module_name, _, class_name = self.algo_class.rpartition(".")
        cls = getattr(importlib.import_module(module_name), class_name)
        try:
            return load_model(cls, path, env=venv, device="cpu", **dict(self.load_kwargs))
        except ModelFileError as error:
            raise UsageError(str(error)) from error  # one line, exit code 2


def _random(venv: VecEnv, settings: RunSettings, seed: int | None, tb: str | None) -> Agent:
    from baselines import RandomAgent

    return RandomAgent(venv, seed=seed, **settings.algo_kwargs)


def _hand_coded(venv: VecEnv, settings: RunSettings, seed: int | None, tb: str | None) -> Agent:
    from baselines import HandCodedGait

    return HandCodedGait(venv, **settings.algo_kwargs)


def _balanced_gait(venv: VecEnv, settings: RunSettings, seed: int | None, tb: str | None) -> Agent:
    from baselines import BalancedGait, BalancedGaitGains

    kwargs = dict(settings.algo_kwargs)
    gains = kwargs.pop("gains", None)
    try:
        # gains: a mapping of BalancedGaitGains' fields, or a name ("slippery"); sensing:false to be told the ground.
        told = BalancedGaitGains(**gains) if isinstance(gains, dict) and gains else (gains or None)
        return BalancedGait(venv, gains=told, **kwargs)
    except (TypeError, ValueError) as error:
        raise UsageError(f"--hyperparams: balanced-gait rejects {settings.algo_kwargs}: {error}") from error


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


def _baselines_sb3(algo: str) -> Builder:
    """A builder through ``baselines.sb3.build_model``, the one place DQN and PPO are made."""

    def build(venv: VecEnv, settings: RunSettings, seed: int | None, tb: str | None) -> Agent:
        from baselines import sb3

        # The settings already hold the YAML entry merged with --hyperparams; passing the algorithm's
        # keys again as overrides keeps the command line's values.
        overrides = dict(settings.algo_kwargs)
        if settings.policy is not None:
            overrides["policy"] = settings.policy
        try:
            # entry={}: the settings are the resolved YAML entry already (e.g. HumanoidWalk-v1-residual), so the
            # env id's own entry must not fill in what they leave to SB3's defaults.
            return sb3.build_model(
                algo,
                settings.env_id or "HumanoidWalk-v0",
                env=venv,
                overrides=overrides,
                seed=seed,
                tensorboard_log=tb,
                entry={},
            )
        except ValueError as error:
            raise UsageError(f"--hyperparams: {error}") from error

    return build


ALGOS: dict[str, AlgoSpec] = {
    spec.name: spec
    for spec in (
        AlgoSpec("random", "random", ("baselines", "random.yml"), None, False, _random),
        AlgoSpec(
            "hand-coded",
            "hand-coded gait",
            ("baselines", "hand_coded.yml"),
            None,
            False,
            _hand_coded,
            # joint targets: control="position", as v0 and v1 default to (v2's pd actions have 34 entries)
            env_ids=("HumanoidWalk-v0", "HumanoidWalkSlippery-v0", "HumanoidWalk-v1", "HumanoidWalkSlippery-v1"),
        ),
        AlgoSpec(
            "balanced-gait",
            "balanced gait (SIMBICON-style, no aid)",
            ("baselines", "balanced_gait.yml"),
            None,
            False,
            _balanced_gait,
            # it needs v1's body (hip yaw) and control="pd": v1 with its YAML's servo settings, or v2 as registered
            env_ids=("HumanoidWalk-v1", "HumanoidWalkSlippery-v1", "HumanoidWalk-v2", "HumanoidWalkSlippery-v2"),
        ),
        AlgoSpec(
            "tree-q",
            "tree Q (PartitionTreeQ)",
            ("tree_agents", "tree_q.yml"),
            [POSTURES],
            True,
            _sb3_builder("tree_agents.PartitionTreeQ", "TreeQPolicy"),
            "tree_agents.PartitionTreeQ",
            presets="tree_agents.tree_q.presets:PRESETS",
        ),
        AlgoSpec(
            "dqn",
            "DQN",
            ("baselines", "dqn.yml"),
            [POSTURES],
            True,
            _baselines_sb3("dqn"),
            "stable_baselines3.DQN",
        ),
        AlgoSpec(
            "ppo",
            "PPO",
            ("baselines", "ppo.yml"),
            None,
            True,
            _baselines_sb3("ppo"),
            "stable_baselines3.PPO",
        ),
        AlgoSpec(
            "sac",
            "SAC",
            ("baselines", "sac.yml"),
            None,
            True,
            _baselines_sb3("sac"),
            "stable_baselines3.SAC",
            load_kwargs=(("buffer_size", 1),),
        ),
        AlgoSpec(
            "tqc",
            "TQC (sb3-contrib)",
            ("baselines", "tqc.yml"),
            None,
            True,
            _sb3_builder("sb3_contrib.TQC", "MlpPolicy"),
            "sb3_contrib.TQC",
            env_ids=("HumanoidWalk-v2", "HumanoidWalkSlippery-v2", "HumanoidWalkPerturbed-v2"),  # from scratch on v2
            load_kwargs=(("buffer_size", 1),),
        ),
        AlgoSpec(
            "nn-delayed-q",
            "NN + delayed Q (NNDelayedQ)",
            ("tree_agents", "nn_delayed_q.yml"),
            None,  # the plain env: NNDelayedQ acts with its joint action and builds its own training env
            True,
            # The CLI adds the walking-metrics callback to every learner itself: not a second one.
            _sb3_builder("tree_agents.NNDelayedQ", "NNDelayedQPolicy", {"walking_metrics": False}),
            "tree_agents.NNDelayedQ",
        ),
        AlgoSpec(
            "dagger",
            "DAgger student (no controller at run time)",
            ("tree_agents", "dagger.yml"),
            None,
            True,
            _sb3_builder("tree_agents.dagger.DAgger", "MlpPolicy"),
            "tree_agents.dagger.DAgger",
            # its teachers need the humanoid17_v1 body and control="pd": v1 with its YAML's servos, or v2 as registered
            env_ids=("HumanoidWalk-v1", "HumanoidWalkSlippery-v1", "HumanoidWalk-v2", "HumanoidWalkSlippery-v2"),
        ),
    )
}


def get_algo(name: str) -> AlgoSpec:
    """:param name: an algo name
    :raises UsageError: an unknown name"""
    if name not in ALGOS:
        raise UsageError(f"--algo: unknown algo {name!r}; allowed: {', '.join(ALGOS)}")
    return ALGOS[name]
