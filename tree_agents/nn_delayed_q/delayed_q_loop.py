"""Phase 2's loop: the nets drive the joints, and a tabular Q-learner picks each joint's scale,
credited with the reward ``delay`` steps later (:class:`DelayedTransitions`, :func:`q_update`).

Epsilon and the learning rate follow phase 2's own progress, so the decay is not spent during
imitation.
"""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.type_aliases import Schedule
from stable_baselines3.common.utils import safe_mean

from tree_agents.common import epsilon_greedy_actions
from tree_agents.nn_delayed_q.delayed_q import DelayedTransitions, q_update
from tree_agents.nn_delayed_q.phase_context import PhaseContext
from tree_agents.nn_delayed_q.q_state import QStateEncoder


def run_delayed_q_learning(
    ctx: PhaseContext,
    q_table: np.ndarray,
    encoder: QStateEncoder,
    *,
    delay: int,
    gamma: float,
    exploration_schedule: Schedule,
    lr_schedule: Schedule,
    coordinated: bool,
    total_timesteps: int,
    log_interval: int | None,
) -> None:
    """Phase 2 until ``total_timesteps`` or a callback stops it.

    :param ctx: the envs, the random generator, the logger and the algorithm's counters
    :param q_table: the Q-table, (states, heads, scales), updated in place
    :param encoder: observation -> Q state
    :param delay: steps between a decision and the reward it is credited with
    :param gamma: the discount factor
    :param exploration_schedule: epsilon over phase 2's remaining progress (1 -> 0), called at every step (pass
        one that looks up the model's current schedule: a callback may replace it)
    :param lr_schedule: the learning rate alpha likewise
    :param coordinated: one head picks the scale of every joint (the actions are its choices)
    :param total_timesteps: the step count at which training ends
    :param log_interval: episodes between two log dumps (None: never)
    """
    n_envs = ctx.env.num_envs
    transitions = DelayedTransitions(n_envs, q_table.shape[1], delay)
    phase_start = ctx.num_timesteps()
    phase_steps = max(total_timesteps - phase_start, 1)
    td_errors: list[float] = []
    while ctx.num_timesteps() < total_timesteps:
        progress_remaining = 1.0 - (ctx.num_timesteps() - phase_start) / phase_steps
        exploration_rate = exploration_schedule(progress_remaining)
        ctx.set_exploration_rate(exploration_rate)
        alpha = float(lr_schedule(progress_remaining))
        states = encoder.encode(ctx.last_obs())
        head_actions = epsilon_greedy_actions(q_table[states], exploration_rate, ctx.rng)
        actions = head_actions[:, 0] if coordinated else head_actions
        new_obs, rewards, dones, infos, keep_going = ctx.step(actions)
        # The state an episode really ended in, not the next episode's first one.
        next_obs = np.array(new_obs, copy=True)
        truncated = np.zeros(n_envs, dtype=bool)
        for i in np.flatnonzero(dones):
            next_obs[i] = infos[i]["terminal_observation"]
            truncated[i] = bool(infos[i].get("TimeLimit.truncated", False))
        terminated = dones & ~truncated
        batch = transitions.push(states, head_actions, rewards, encoder.encode(next_obs), terminated, truncated)
        td = q_update(q_table, *batch, alpha=alpha, gamma=gamma)
        if td.size:
            td_errors.append(float(np.mean(np.abs(td))))
            ctx.add_updates(len(td))
        if not keep_going:
            return
        for done in dones:
            if done:
                episodes = ctx.end_episode()
                if log_interval is not None and episodes % log_interval == 0:
                    ctx.logger.record("train/learning_rate", alpha)
                    ctx.logger.record("train/abs_td_error", safe_mean(td_errors))
                    ctx.logger.record("train/n_updates", ctx.n_updates())
                    td_errors = []
                    ctx.record_rollout(exploration_rate)
                    ctx.dump_logs()
