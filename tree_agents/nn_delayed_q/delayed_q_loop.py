"""Phase 2's loop: the nets drive the joints, and a tabular Q-learner picks each joint's scale,
credited with the reward ``delay`` steps later (:class:`DelayedTransitions`, :func:`q_update`).

Epsilon and the learning rate follow phase 2's own progress, so the decay is not spent during
imitation.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.utils import safe_mean

from tree_agents.common import dump_time_logs, epsilon_greedy_actions, record_rollout_logs
from tree_agents.nn_delayed_q.delayed_q import DelayedTransitions, q_update

if TYPE_CHECKING:
    from tree_agents.nn_delayed_q.nn_delayed_q import NNDelayedQ


def run_delayed_q_learning(
    model: NNDelayedQ, total_timesteps: int, callback: BaseCallback, log_interval: int | None
) -> None:
    """Phase 2 until ``total_timesteps`` or a callback stops it.

    :param model: the algorithm (its env, Q-table, encoder and settings)
    :param total_timesteps: the step count at which training ends
    :param callback: called at every step
    :param log_interval: episodes between two log dumps (None: never)
    """
    assert model.env is not None and model.q_table is not None
    n_envs = model.env.num_envs
    n_heads = model.q_table.shape[1]
    model._transitions = DelayedTransitions(n_envs, n_heads, model.delay)
    phase_start = model.num_timesteps
    phase_steps = max(total_timesteps - phase_start, 1)
    td_errors: list[float] = []
    while model.num_timesteps < total_timesteps:
        progress_remaining = 1.0 - (model.num_timesteps - phase_start) / phase_steps
        model.exploration_rate = model.exploration_schedule(progress_remaining)
        alpha = float(model.lr_schedule(progress_remaining))
        states = model.encoder.encode(model._last_obs)
        head_actions = epsilon_greedy_actions(model.q_table[states], model.exploration_rate, model._rng)
        actions = head_actions[:, 0] if model.coordinated else head_actions
        new_obs, rewards, dones, infos, keep_going = model._step_env(actions, callback, {})
        # The state an episode really ended in, not the next episode's first one.
        next_obs = np.array(new_obs, copy=True)
        truncated = np.zeros(n_envs, dtype=bool)
        for i in np.flatnonzero(dones):
            next_obs[i] = infos[i]["terminal_observation"]
            truncated[i] = bool(infos[i].get("TimeLimit.truncated", False))
        terminated = dones & ~truncated
        batch = model._transitions.push(
            states, head_actions, rewards, model.encoder.encode(next_obs), terminated, truncated
        )
        td = q_update(model.q_table, *batch, alpha=alpha, gamma=model.gamma)
        if td.size:
            td_errors.append(float(np.mean(np.abs(td))))
            model._n_updates += len(td)
        model._last_obs = new_obs
        model._update_current_progress_remaining(model.num_timesteps, total_timesteps)
        if not keep_going:
            return
        for done in dones:
            if done:
                model._episode_num += 1
                if log_interval is not None and model._episode_num % log_interval == 0:
                    model.logger.record("train/learning_rate", alpha)
                    model.logger.record("train/abs_td_error", safe_mean(td_errors))
                    model.logger.record("train/n_updates", model._n_updates)
                    td_errors = []
                    record_rollout_logs(model, model.exploration_rate)
                    dump_time_logs(model)
