"""PartitionTreeQ: Q-learning over the states of a learned partition tree (the paper's first approach)."""

from __future__ import annotations

import io
import pathlib
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule

from tree_agents.common import (
    check_int,
    check_q_learning_arguments,
    dump_time_logs,
    epsilon_greedy_actions,
    exploration_schedule,
    record_rollout_logs,
)
from tree_agents.partition_tree.rule import GrowthRule
from tree_agents.tree_q.nstep import NStepQueues, PendingTarget
from tree_agents.tree_q.policies import MlpPolicy, TreeQPolicy
from tree_agents.tree_q.table import TreeQTable

SelfPartitionTreeQ = TypeVar("SelfPartitionTreeQ", bound="PartitionTreeQ")

# Written into every saved zip, so ``load`` can tell its own files from any other algorithm's.
SAVE_FORMAT = "tree_agents.PartitionTreeQ/1"


class PartitionTreeQ(BaseAlgorithm):
    """Tabular Q-learning whose states are the leaves of a partition tree grown while it learns.

    An observation descends the tree to a leaf (a state); Q[leaf, action] is learnt with n-step
    Q-learning under epsilon-greedy exploration. Each (leaf, action) pair keeps its recent examples
    (observation, return target); once a pair holds ``min_samples_split`` of them, the leaf splits
    on the test that best separates their targets (the paper's rule, section 3.2).

    The paper's agent is ``inherit_q=False, n_step=1``; the defaults fix its knowledge leak
    (``inherit_q=True``) and leave the horizon at one step.

    :param policy: ``"TreeQPolicy"`` (alias ``"MlpPolicy"``) or the class
    :param env: the environment (a Box observation space, a Discrete action space); a VecEnv of
        several envs is fine
    :param learning_rate: the Q-learning step size alpha, a float or a schedule of the remaining progress
    :param gamma: the discount factor
    :param n_step: the return horizon (1 = one-step Q-learning, the paper's)
    :param exploration_fraction: the fraction of training over which epsilon falls linearly (0: no
        decay, ``exploration_final_eps`` throughout)
    :param exploration_initial_eps: epsilon at the start
    :param exploration_final_eps: epsilon after ``exploration_fraction`` of training
    :param min_samples_split: examples a (leaf, action) pair must hold before its leaf tries to split (paper: 20)
    :param min_gain: the least impurity reduction a split must bring
    :param criterion: ``"std"`` (paper: std(left) + std(right)) or ``"variance"`` (CART)
    :param min_samples_leaf: the fewest examples either child of a split may receive
    :param max_leaves: the most states the tree may grow (bounds memory); None for no limit
    :param max_depth: the deepest a leaf may be; None for no limit
    :param buffer_size: examples kept per (leaf, action) pair (default ``2 * min_samples_split``)
    :param split_interval: new examples a pair must gather between two split attempts
    :param inherit_q: children start from the parent's values re-estimated on their side's
        examples, and keep those examples (True); or start from ``q_init`` empty (False, the paper's)
    :param q_init: the Q-value of every fresh state
    :param stats_window_size: episodes averaged in the ``rollout/`` logs
    :param tensorboard_log: the tensorboard log directory (None: no tensorboard)
    :param policy_kwargs: extra arguments of the policy
    :param verbose: 0 silent, 1 training logs, 2 debug
    :param seed: the random seed (exploration, tie-breaking, env)
    :param device: kept for SB3's interface; everything runs in numpy on the CPU
    :param _init_setup_model: build the table and policy now (False while loading)
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"TreeQPolicy": TreeQPolicy, "MlpPolicy": MlpPolicy}
    policy: TreeQPolicy

    def __init__(
        self,
        policy: str | type[TreeQPolicy],
        env: GymEnv | str | None,
        learning_rate: float | Schedule = 0.1,
        gamma: float = 0.99,
        n_step: int = 1,
        exploration_fraction: float = 0.2,
        exploration_initial_eps: float = 1.0,
        exploration_final_eps: float = 0.05,
        min_samples_split: int = 20,
        min_gain: float = 0.0,
        criterion: str = "std",
        min_samples_leaf: int = 1,
        max_leaves: int | None = 256,
        max_depth: int | None = None,
        buffer_size: int | None = None,
        split_interval: int = 1,
        inherit_q: bool = True,
        q_init: float = 0.0,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "cpu",
        _init_setup_model: bool = True,
    ) -> None:
        super().__init__(
            policy,
            env,
            learning_rate=learning_rate,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            device=device,
            support_multi_env=True,
            seed=seed,
        )
        (
            _,
            self.gamma,
            self.exploration_fraction,
            self.exploration_initial_eps,
            self.exploration_final_eps,
        ) = check_q_learning_arguments(
            learning_rate, gamma, exploration_fraction, exploration_initial_eps, exploration_final_eps
        )
        self.n_step = check_int("n_step", n_step, 1)
        # GrowthRule checks min_samples_split, min_gain, criterion, min_samples_leaf, the limits.
        self.rule = GrowthRule(
            min_samples_split=min_samples_split,
            min_gain=min_gain,
            criterion=criterion,
            min_samples_leaf=min_samples_leaf,
            max_leaves=max_leaves,
            max_depth=max_depth,
            split_interval=split_interval,
        )
        self.buffer_size = 2 * min_samples_split if buffer_size is None else int(buffer_size)
        if self.buffer_size < min_samples_split:
            raise ValueError(
                f"buffer_size must be >= min_samples_split ({min_samples_split}), got {buffer_size}"
            )
        self.inherit_q = bool(inherit_q)
        self.q_init = float(q_init)
        self.exploration_rate = self.exploration_initial_eps
        self.table: TreeQTable | None = None
        self._save_format = SAVE_FORMAT
        self._td_errors: list[float] = []
        if _init_setup_model:
            self._setup_model()

    # ----------------------------------------------------------------- setup
    def _check_spaces(self) -> None:
        if not isinstance(self.action_space, spaces.Discrete):
            raise ValueError(
                f"env: PartitionTreeQ needs a Discrete action space (a Q-table column per action), "
                f"got {self.action_space}; wrap a continuous env in a discrete action set "
                "(e.g. humanoid_walk_env.wrappers.PostureActions)"
            )
        if not isinstance(self.observation_space, spaces.Box):
            raise ValueError(
                f"env: PartitionTreeQ needs a Box observation space (the tree tests its coordinates), "
                f"got {self.observation_space}"
            )

    def _setup_model(self) -> None:
        self._check_spaces()
        self._setup_lr_schedule()
        self.set_random_seed(self.seed)
        n_features = int(np.prod(self.observation_space.shape))
        n_actions = int(self.action_space.n)  # type: ignore[attr-defined]
        # On load, the saved attributes are restored before this runs: keep the saved table.
        if self.table is None:
            self.table = TreeQTable(n_features, n_actions, self.rule, self.buffer_size, self.inherit_q, self.q_init)
        elif (self.table.tree.n_features, self.table.n_actions) != (n_features, n_actions):
            raise ValueError(
                f"env: the saved table is for {self.table.tree.n_features} observation dimensions and "
                f"{self.table.n_actions} actions, the env has {n_features} and {n_actions}"
            )
        self.policy = self.policy_class(  # type: ignore[assignment]
            self.observation_space, self.action_space, table=self.table, **self.policy_kwargs
        )
        self.exploration_schedule = exploration_schedule(
            self.exploration_initial_eps, self.exploration_final_eps, self.exploration_fraction
        )
        self._rng = np.random.default_rng(self.seed)
        self._nstep = NStepQueues(self.n_envs, self.n_step, self.gamma)

    def _excluded_save_params(self) -> list[str]:
        # The queues hold transitions of episodes in flight; a loaded model starts new ones.
        return [*super()._excluded_save_params(), "_nstep", "_td_errors"]

    # -------------------------------------------------------------- acting
    def _flat(self, obs: np.ndarray) -> np.ndarray:
        return np.asarray(obs).reshape(len(obs), -1)

    def _explore(self, obs: np.ndarray) -> np.ndarray:
        """Epsilon-greedy actions for a batch, greedy ties broken at random."""
        assert self.table is not None
        return epsilon_greedy_actions(self.table.q_values(obs), self.exploration_rate, self._rng)

    def predict(
        self,
        observation: np.ndarray | dict[str, np.ndarray],
        state: tuple[np.ndarray, ...] | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
        """The greedy action (deterministic) or the epsilon-greedy one at the current exploration rate.

        :param observation: one observation or a batch
        :param state: unused (no recurrence), returned as given
        :param episode_start: unused
        :param deterministic: greedy (lowest tied action) if True
        :return: the action(s) and ``state``
        """
        if deterministic:
            return self.policy.predict(observation, state, episode_start, deterministic)
        obs, vectorized = self.policy._obs_batch(observation)  # type: ignore[arg-type]
        actions = self._explore(obs)
        return (actions if vectorized else actions[0]), state

    # ------------------------------------------------------------- learning
    def _learn_from_step(
        self,
        obs: np.ndarray,
        actions: np.ndarray,
        rewards: np.ndarray,
        new_obs: np.ndarray,
        dones: np.ndarray,
        infos: list[dict[str, Any]],
    ) -> None:
        assert self.table is not None
        pending: list[PendingTarget] = []
        for i in range(len(actions)):
            truncated = bool(dones[i] and infos[i].get("TimeLimit.truncated", False))
            final = infos[i].get("terminal_observation") if dones[i] else None
            if final is not None:
                final = np.asarray(final).reshape(-1)
            pending += self._nstep.push(
                i, obs[i], int(actions[i]), float(rewards[i]), new_obs[i], bool(dones[i]), truncated, final
            )
        if not pending:
            return
        # One batched tree descent for all bootstrap values of this step.
        boot = [p for p in pending if p.bootstrap_obs is not None]
        values = self.table.values(np.stack([p.bootstrap_obs for p in boot])) if boot else np.zeros(0)
        boot_value = {id(p): v for p, v in zip(boot, values)}
        alpha = float(self.lr_schedule(self._current_progress_remaining))
        for p in pending:
            target = p.partial_return + p.discount * boot_value.get(id(p), 0.0)
            self._td_errors.append(abs(self.table.update(p.obs, p.action, target, alpha)))
        self._n_updates += len(pending)

    def learn(
        self: SelfPartitionTreeQ,
        total_timesteps: int,
        callback: MaybeCallback = None,
        log_interval: int = 4,
        tb_log_name: str = "PartitionTreeQ",
        reset_num_timesteps: bool = True,
        progress_bar: bool = False,
    ) -> SelfPartitionTreeQ:
        """Train for ``total_timesteps`` env steps (summed over the VecEnv's envs).

        :param total_timesteps: env steps to train for
        :param callback: SB3 callback(s); one returning False from ``on_step`` stops training
        :param log_interval: episodes between two log dumps (None: never)
        :param tb_log_name: the run's name under ``tensorboard_log``
        :param reset_num_timesteps: restart the step counter (and the envs) or continue
        :param progress_bar: show a tqdm/rich progress bar
        :return: self
        """
        fresh_start = reset_num_timesteps or self._last_obs is None
        total_timesteps, callback = self._setup_learn(
            total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar
        )
        assert self.env is not None and self._last_obs is not None
        if fresh_start or len(self._nstep) != self.env.num_envs:
            self._nstep = NStepQueues(self.env.num_envs, self.n_step, self.gamma)
        callback.on_training_start(locals(), globals())
        callback.on_rollout_start()
        while self.num_timesteps < total_timesteps:
            self._update_current_progress_remaining(self.num_timesteps, total_timesteps)
            self.exploration_rate = self.exploration_schedule(self._current_progress_remaining)
            obs = self._flat(self._last_obs)  # type: ignore[arg-type]
            actions = self._explore(obs)
            new_obs, rewards, dones, infos = self.env.step(actions)
            self.num_timesteps += self.env.num_envs
            callback.update_locals(locals())
            if not callback.on_step():
                break
            self._update_info_buffer(infos, dones)
            self._learn_from_step(obs, actions, rewards, self._flat(new_obs), dones, infos)
            self._last_obs = new_obs
            self._last_episode_starts = dones
            for _ in range(int(np.sum(dones))):
                self._episode_num += 1
                if log_interval is not None and self._episode_num % log_interval == 0:
                    self.dump_logs()
        callback.on_rollout_end()
        callback.on_training_end()
        return self

    def dump_logs(self) -> None:
        """Write the logs under SB3's keys, plus the tree's size and the TD error."""
        assert self.table is not None
        record_rollout_logs(self, self.exploration_rate)
        self.logger.record("train/n_leaves", self.table.n_leaves)
        self.logger.record("train/depth", self.table.tree.depth)
        self.logger.record("train/n_splits", self.table.n_splits)
        self.logger.record("train/epsilon", self.exploration_rate)
        self.logger.record("train/learning_rate", float(self.lr_schedule(self._current_progress_remaining)))
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        if self._td_errors:
            self.logger.record("train/td_error", float(np.mean(self._td_errors)))
            self._td_errors = []
        dump_time_logs(self)

    # ------------------------------------------------------- introspection
    def observation_names(self) -> list[str] | None:
        """The env's ``observation_names`` if it has them and they match the observation size."""
        if self.env is None:
            return None
        try:
            names = self.env.get_attr("observation_names")[0]
        except AttributeError:
            return None
        if names is None or len(names) != self.table.tree.n_features:  # type: ignore[union-attr]
            return None
        return [str(n) for n in names]

    def export_text(self, feature_names: list[str] | None = None, decimals: int = 3) -> str:
        """The learned states as text: each test by observation name, each leaf with its Q-row.

        :param feature_names: names of the observation dimensions (default: the env's
            ``observation_names``, else ``x[i]``)
        :param decimals: digits after the point
        """
        assert self.table is not None
        return self.table.export_text(feature_names or self.observation_names(), decimals)

    # ------------------------------------------------------------ save/load
    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        # The policy has no parameters of its own; the tree and table are pickled with the data.
        return ["policy"], []

    @classmethod
    def load(  # type: ignore[override]
        cls: type[SelfPartitionTreeQ],
        path: str | pathlib.Path | io.BufferedIOBase,
        env: GymEnv | None = None,
        device: th.device | str = "auto",
        custom_objects: dict[str, Any] | None = None,
        print_system_info: bool = False,
        force_reset: bool = True,
        **kwargs: Any,
    ) -> SelfPartitionTreeQ:
        """Load a model saved by ``PartitionTreeQ.save``, with its tree and Q-table.

        :param path: the zip file (or a file-like object)
        :param env: the env to continue on (its spaces must match the saved ones)
        :param device: unused beyond SB3's interface
        :param custom_objects: objects to substitute while unpickling
        :param print_system_info: print the saving and the current system's info
        :param force_reset: reset the env before the next ``learn``
        :param kwargs: attributes to override after loading
        :raises ValueError: the file is not a zip, is damaged, or was saved by another algorithm
        """
        try:
            data, _, _ = load_from_zip_file(path, device=device, custom_objects=custom_objects)
        except FileNotFoundError:
            raise
        except Exception as e:
            raise ValueError(f"path: {path!r} is not a readable SB3 model zip ({type(e).__name__}: {e})") from e
        if not data or data.get("_save_format") != SAVE_FORMAT or not isinstance(data.get("table"), TreeQTable):
            raise ValueError(
                f"path: {path!r} is not a PartitionTreeQ model (no tree-Q table of format {SAVE_FORMAT!r} "
                "inside; was it saved by another algorithm?)"
            )
        if isinstance(path, io.BufferedIOBase):
            path.seek(0)
        return super().load(
            path,
            env=env,
            device=device,
            custom_objects=custom_objects,
            print_system_info=print_system_info,
            force_reset=force_reset,
            **kwargs,
        )
