"""PartitionTreeQ: Q-learning over the states of a learned partition tree (the paper's first approach)."""

from __future__ import annotations

import io
import pathlib
from collections.abc import Sequence
from typing import Any, ClassVar, TypeVar

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.save_util import load_from_zip_file
from stable_baselines3.common.type_aliases import GymEnv, MaybeCallback, Schedule

from tree_agents.common import (
    check_fraction,
    check_int,
    check_q_init,
    check_q_learning_arguments,
    dump_time_logs,
    epsilon_greedy_actions,
    exploration_schedule,
    record_rollout_logs,
)
from tree_agents.partition_tree.rule import GrowthRule
from tree_agents.tree_q.nstep import NStepQueues, PendingTarget
from tree_agents.tree_q.policies import MlpPolicy, TreeQPolicy
from tree_agents.tree_q.presets import PAPER_SETTINGS
from tree_agents.tree_q.replay import TransitionReplay
from tree_agents.tree_q.table import TreeQTable
from tree_agents.tree_q.traces import EligibilityTraces

SelfPartitionTreeQ = TypeVar("SelfPartitionTreeQ", bound="PartitionTreeQ")

# Written into every saved zip, so ``load`` can tell its own files from any other algorithm's.
SAVE_FORMAT = "tree_agents.PartitionTreeQ/1"
# The longest an exploratory action is held (exploration_hold).
MAX_HOLD = 100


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
    :param q_init: the Q-value of every fresh state: one number, or one per action (e.g. higher for a
        controller's own command, so that greedy keeps it in a state until another action has earned more)
    :param split_prior: a child's value for an action is its side's mean target shrunk toward the
        parent's value as toward a prior worth this many examples (0: the plain mean); a side with
        fewer than ``min_samples_leaf`` examples of an action keeps the parent's value
    :param refresh_targets: recompute the buffered targets with the current Q before they value a
        split (the stored bootstrap values are otherwise those of the time they were stored)
    :param trace_lambda: Watkins's Q(lambda) over the leaves (0: off; needs ``n_step=1``): each TD
        error also updates the env's earlier pairs by (gamma lambda)^k, cut after exploration
    :param replay_size: Dyna-style replay: keep the last ``replay_size`` transitions (0: off) and
        replay ``replay_updates`` of them through the current tree after every env step
    :param replay_updates: replayed transitions per env step (with ``replay_size > 0``)
    :param exploration_hold: temporally extended exploration (Dabney, Ostrovski and Barreto 2021's
        epsilon-z-greedy): an exploratory action in training is held for a number of steps drawn
        from a zeta distribution of this exponent (> 1, capped at 100 steps); 0: one step (plain
        epsilon-greedy). Held random actions travel where one-step dithering cancels out.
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
        n_step: int = 8,
        exploration_fraction: float = 0.2,
        exploration_initial_eps: float = 1.0,
        exploration_final_eps: float = 0.05,
        min_samples_split: int = 20,
        min_gain: float = 0.0,
        criterion: str = "std",
        min_samples_leaf: int = 5,
        max_leaves: int | None = 512,
        max_depth: int | None = None,
        buffer_size: int | None = None,
        split_interval: int = 1,
        inherit_q: bool = True,
        q_init: float | Sequence[float] = 0.0,
        split_prior: float = 5.0,
        refresh_targets: bool = False,
        trace_lambda: float = 0.0,
        replay_size: int = 10_000,
        replay_updates: int = 4,
        exploration_hold: float = 0.0,
        stats_window_size: int = 100,
        tensorboard_log: str | None = None,
        policy_kwargs: dict[str, Any] | None = None,
        verbose: int = 0,
        seed: int | None = None,
        device: th.device | str = "cpu",
        _init_setup_model: bool = True,
    ) -> None:
        super().__init__(policy, env, learning_rate=learning_rate, policy_kwargs=policy_kwargs,
                         stats_window_size=stats_window_size, tensorboard_log=tensorboard_log, verbose=verbose,
                         device=device, support_multi_env=True, seed=seed)  # fmt: skip
        self.gamma, self.n_step = gamma, n_step
        self.exploration_fraction = exploration_fraction
        self.exploration_initial_eps, self.exploration_final_eps = exploration_initial_eps, exploration_final_eps
        # GrowthRule checks min_samples_split, min_gain, criterion, min_samples_leaf, the limits.
        self.rule = GrowthRule(min_samples_split=min_samples_split, min_gain=min_gain, criterion=criterion,
                               min_samples_leaf=min_samples_leaf, max_leaves=max_leaves, max_depth=max_depth,
                               split_interval=split_interval)  # fmt: skip
        self.buffer_size = 2 * min_samples_split if buffer_size is None else buffer_size
        self.inherit_q, self.q_init, self.split_prior = inherit_q, q_init, split_prior
        self.refresh_targets, self.trace_lambda, self.exploration_hold = refresh_targets, trace_lambda, exploration_hold
        self.replay_size, self.replay_updates = replay_size, replay_updates
        self._check_settings()
        self.exploration_rate = self.exploration_initial_eps
        self.replay: TransitionReplay | None = None
        self.table: TreeQTable | None = None
        self._save_format = SAVE_FORMAT
        # The mean |TD error| since the last log dump, as a sum and a count: bounded however
        # long a run goes without dumping (log_interval=None).
        self._td_error_sum, self._td_error_count = 0.0, 0
        if _init_setup_model:
            self._setup_model()

    def _check_settings(self) -> None:
        """Every setting checked and converted in this one place (a ValueError naming the first bad one)."""
        _, self.gamma, self.exploration_fraction, self.exploration_initial_eps, self.exploration_final_eps = (
            check_q_learning_arguments(self.learning_rate, self.gamma, self.exploration_fraction,
                                       self.exploration_initial_eps, self.exploration_final_eps)
        )  # fmt: skip
        self.n_step = check_int("n_step", self.n_step, 1)
        self.buffer_size = int(self.buffer_size)
        if self.buffer_size < self.rule.min_samples_split:
            raise ValueError(
                f"buffer_size must be >= min_samples_split ({self.rule.min_samples_split}), got {self.buffer_size}"
            )
        self.inherit_q, self.refresh_targets = bool(self.inherit_q), bool(self.refresh_targets)
        self.q_init = check_q_init(self.q_init)
        if not np.isfinite(self.split_prior) or self.split_prior < 0:
            raise ValueError(f"split_prior must be a finite number >= 0, got {self.split_prior}")
        self.split_prior = float(self.split_prior)
        self.trace_lambda = check_fraction("trace_lambda", self.trace_lambda)
        if self.trace_lambda > 0 and self.n_step != 1:
            raise ValueError(
                f"trace_lambda needs n_step=1 (Q(lambda) is the other way to propagate), got n_step={self.n_step}"
            )
        self.replay_size = check_int("replay_size", self.replay_size, 0)
        self.replay_updates = check_int("replay_updates", self.replay_updates, 0)
        hold = self.exploration_hold
        if hold != 0 and not (np.isfinite(hold) and hold > 1):
            raise ValueError(f"exploration_hold must be 0 (off) or a zeta exponent > 1, got {hold}")
        self.exploration_hold = float(hold)

    @classmethod
    def paper(
        cls: type[SelfPartitionTreeQ], policy: str | type[TreeQPolicy], env: GymEnv | str | None, **kwargs: Any
    ) -> SelfPartitionTreeQ:
        """The paper's agent: ``PAPER_SETTINGS`` (see ``tree_agents.tree_q.presets``), then ``kwargs``.

        :param policy: as for the constructor
        :param env: as for the constructor
        :param kwargs: any other constructor argument (they win over the preset's)
        """
        return cls(policy, env, **{**PAPER_SETTINGS, **kwargs})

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
        if not isinstance(self.q_init, float):
            self.q_init = check_q_init(self.q_init, n_actions)
        # On load, the saved attributes are restored before this runs: keep the saved table.
        if self.table is None:
            self.table = TreeQTable(
                n_features,
                n_actions,
                self.rule,
                self.buffer_size,
                self.inherit_q,
                self.q_init,
                split_prior=self.split_prior,
                refresh_targets=self.refresh_targets,
            )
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
        if self.replay_size > 0 and self.replay is None:
            self.replay = TransitionReplay(n_features, self.replay_size)
        # The in-flight state of the envs' episodes; saved with the model, and restarted by a
        # ``learn`` that resets the envs.
        if getattr(self, "_nstep", None) is None or len(self._nstep) != self.n_envs:
            self._nstep = NStepQueues(self.n_envs, self.n_step, self.gamma)
        if getattr(self, "_traces", None) is None or len(self._traces) != self.n_envs:
            self._traces = EligibilityTraces(self.n_envs, self.gamma, self.trace_lambda) if self.trace_lambda else None

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "_td_error_sum", "_td_error_count"]

    # -------------------------------------------------------------- acting
    def _flat(self, obs: np.ndarray) -> np.ndarray:
        return np.asarray(obs).reshape(len(obs), -1)

    def _explore_in_training(self, obs: np.ndarray) -> np.ndarray:
        """The training actions: epsilon-greedy, or with ``exploration_hold`` its held variant."""
        if not self.exploration_hold:
            return self._explore(obs)
        assert self.table is not None
        n = len(obs)
        if getattr(self, "_hold_left", None) is None or len(self._hold_left) != n:
            self._hold_left = np.zeros(n, dtype=np.int64)
            self._hold_action = np.zeros(n, dtype=np.int64)
        actions = epsilon_greedy_actions(self.table.q_values(obs), 0.0, self._rng)
        holding = self._hold_left > 0
        start = ~holding & (self._rng.random(n) < self.exploration_rate)
        if start.any():
            k = int(start.sum())
            self._hold_action[start] = self._rng.integers(self.action_space.n, size=k)  # type: ignore[attr-defined]
            self._hold_left[start] = np.minimum(self._rng.zipf(self.exploration_hold, size=k), MAX_HOLD)
        explore = self._hold_left > 0
        actions[explore] = self._hold_action[explore]
        self._hold_left[explore] -= 1
        return actions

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
        # Each env's transition goes into that env's own n-step queue.
        pending: list[tuple[int, PendingTarget]] = []
        for i in range(len(actions)):
            truncated = bool(dones[i] and infos[i].get("TimeLimit.truncated", False))
            final = infos[i].get("terminal_observation") if dones[i] else None
            if final is not None:
                final = np.asarray(final).reshape(-1)
            for p in self._nstep.push(
                i, obs[i], int(actions[i]), float(rewards[i]), new_obs[i], bool(dones[i]), truncated, final
            ):
                pending.append((i, p))
        alpha = float(self.lr_schedule(self._current_progress_remaining))
        if pending:
            # One batched tree descent for all bootstrap values of this step.
            boot = [p for _, p in pending if p.bootstrap_obs is not None]
            values = self.table.values(np.stack([p.bootstrap_obs for p in boot])) if boot else np.zeros(0)
            boot_value = {id(p): v for p, v in zip(boot, values)}
            greedy = self._greedy_mask(obs, actions) if self._traces is not None else None
            for env, p in pending:
                target = p.partial_return + p.discount * boot_value.get(id(p), 0.0)
                td = self.table.update(p.obs, p.action, target, alpha, p.partial_return, p.discount, p.bootstrap_obs)
                if self._traces is not None:
                    assert greedy is not None
                    self._credit_trace(env, p, td, alpha, bool(greedy[env]))
                if self.replay is not None:
                    self.replay.add(p.obs, p.action, p.partial_return, p.discount, p.bootstrap_obs)
                self._td_error_sum += abs(td)
                self._td_error_count += 1
            self._n_updates += len(pending)
        if self._traces is not None:
            for i in np.flatnonzero(dones):
                self._traces.clear(int(i))
        if self.replay is not None and len(self.replay) > 0 and self.replay_updates > 0:
            self._replay(alpha, self.replay_updates * len(actions))

    def _greedy_mask(self, obs: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """Whether each env's action was greedy under the Q-values it was chosen from."""
        assert self.table is not None
        q = self.table.q_values(obs)
        return q[np.arange(len(actions)), actions] >= q.max(axis=1)

    def _credit_trace(self, env: int, p: PendingTarget, td: float, alpha: float, greedy: bool) -> None:
        """Watkins's Q(lambda): the env's earlier pairs share this TD error by (gamma lambda)^k."""
        assert self._traces is not None and self.table is not None
        if not greedy:
            self._traces.clear(env)
        trace_obs, trace_actions, weights = self._traces.pairs(env)
        if len(trace_actions):
            leaves = self.table.tree.apply(trace_obs)
            # Several traced pairs in one (leaf, action) (aliased states: a young tree) move it as their
            # sequential steps would, by 1 - prod(1 - alpha w) of td; summed steps overshoot td once the
            # weights add up past 1 / alpha. A pair alone in its cell moves by alpha w td, as before.
            flat = leaves * self.table.q.shape[1] + trace_actions
            cells, inverse, counts = np.unique(flat, return_inverse=True, return_counts=True)
            kept = np.ones(len(cells))
            np.multiply.at(kept, inverse, 1.0 - alpha * weights)
            alone = np.bincount(inverse, weights=alpha * td * weights, minlength=len(cells))
            self.table.q.reshape(-1)[cells] += np.where(counts == 1, alone, (1.0 - kept) * td)
        self._traces.push(env, p.obs, p.action)

    def _replay(self, alpha: float, n: int) -> None:
        """Dyna-style: ``n`` stored transitions updated again, targets from the current tree."""
        assert self.replay is not None and self.table is not None
        obs, actions, partial, discount, boot = self.replay.sample(n, self._rng)
        targets = partial + discount * self.table.values(boot)
        self.table.update_batch(obs, actions, targets, alpha)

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
            if self.trace_lambda:
                self._traces = EligibilityTraces(self.env.num_envs, self.gamma, self.trace_lambda)
        callback.on_training_start(locals(), globals())
        callback.on_rollout_start()
        while self.num_timesteps < total_timesteps:
            self._update_current_progress_remaining(self.num_timesteps, total_timesteps)
            self.exploration_rate = self.exploration_schedule(self._current_progress_remaining)
            obs = self._flat(self._last_obs)  # type: ignore[arg-type]
            actions = self._explore_in_training(obs)
            new_obs, rewards, dones, infos = self.env.step(actions)
            self.num_timesteps += self.env.num_envs
            callback.update_locals(locals())
            if not callback.on_step():
                break
            self._update_info_buffer(infos, dones)
            self._learn_from_step(obs, actions, rewards, self._flat(new_obs), dones, infos)
            self._last_obs = new_obs
            self._last_episode_starts = dones
            if self.exploration_hold and dones.any():
                self._hold_left[dones] = 0  # a held action does not carry into the next episode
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
        if self._td_error_count:
            self.logger.record("train/td_error", self._td_error_sum / self._td_error_count)
            self._td_error_sum, self._td_error_count = 0.0, 0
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
