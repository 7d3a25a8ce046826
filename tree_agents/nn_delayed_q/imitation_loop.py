"""Phase 1's loop: the teacher drives every env at scale 1.0 while the nets learn to imitate it,
chunk by chunk, until they meet the threshold or the phase's budget is spent.

The chunk logic (scoring, keeping, training) is :class:`ImitationPhase`'s; this module steps the
envs, feeds it, and logs each chunk's held-out error under ``imitation/``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from tree_agents.common import dump_time_logs
from tree_agents.nn_delayed_q.imitation import ImitationPhase
from tree_agents.nn_delayed_q.imitation_trainer import ImitationTrainer

if TYPE_CHECKING:
    from tree_agents.nn_delayed_q.nn_delayed_q import NNDelayedQ


def run_imitation(model: NNDelayedQ, budget_end: int, total_timesteps: int, callback: BaseCallback) -> bool:
    """Phase 1 until converged or ``budget_end`` steps.

    :param model: the algorithm (its env, nets, teacher and settings)
    :param budget_end: the step count at which phase 1 stops, converged or not
    :param total_timesteps: the whole ``learn`` budget (for SB3's progress)
    :param callback: called at every step
    :return: False if a callback stopped training
    """
    assert model.env is not None
    trainer = ImitationTrainer(
        model.policy.nets,
        learning_rate=model.imitation_learning_rate,
        batch_size=model.imitation_batch_size,
        max_examples=model.imitation_max_examples,
        seed=model.seed,
    )
    commanded = model.commands is not None
    model._imitation = ImitationPhase(
        trainer,
        model.teacher,
        model.reader,
        model.joint_index,
        chunk_size=model.imitation_chunk_size,
        gradient_steps=model.imitation_gradient_steps,
        threshold=model.imitation_threshold,
        # A feedback teacher's actions have a range of their own: fit the nets' output to it.
        net_output="target" if commanded else model.net_output,
    )
    n_envs = model.env.num_envs
    unit = np.full((n_envs, *model.action_space.shape), model.unit_action, dtype=np.int64)
    if model.coordinated:
        unit = unit.reshape(n_envs)
    valid = np.ones(n_envs, dtype=bool)
    if commanded:
        # The wrapper reports the teacher's every control step (observation, action) in info.
        model.env.env_method("set_wrapper_attr", "record_controller", True)
    try:
        while model.num_timesteps < budget_end:
            if commanded:
                # Some decisions take another command, so that the nets see how the command moves the teacher.
                actions = unit.copy()
                other = model._rng.random(n_envs) < model.imitation_command_eps
                actions[other] = model._rng.integers(0, model.action_space.n, int(other.sum()))
                new_obs, _, _, infos, keep_going = model._step_env(actions, callback, {})
                chunk_full = False
                for info in infos:
                    seen = info["controller_observations"]
                    labels = info["controller_actions"][:, model.joint_index]
                    chunk_full = model._imitation.add_labelled(model.reader.features(seen), labels)
            else:
                chunk_full = model._imitation.add(model._last_obs, valid)
                new_obs, _, _, _, keep_going = model._step_env(unit, callback, {})
            model._last_obs = new_obs
            model._update_current_progress_remaining(model.num_timesteps, total_timesteps)
            if not keep_going:
                return False
            if chunk_full:
                _finish_chunk(model, trainer)
                if model._imitation.converged:
                    model.imitation_converged = True
                    return True
    finally:
        if commanded:
            model.env.env_method("set_wrapper_attr", "record_controller", False)
    # The budget ran out mid-chunk: train on what is left rather than waste it (with a budget
    # below one chunk this is the only training, and it sets the nets' output range).
    if model._imitation.n_pending > 0:
        _finish_chunk(model, trainer)
        model.imitation_converged = model._imitation.converged
    return True


def _finish_chunk(model: NNDelayedQ, trainer: ImitationTrainer) -> None:
    mse, relative = model._imitation.finish_chunk()
    model.imitation_history.append((model.num_timesteps, mse, relative))
    for name, value, rel in zip(model.joint_names, mse, relative):
        model.logger.record(f"imitation/{name}_mse", float(value))
        model.logger.record(f"imitation/{name}_relative_mse", float(rel))
    model.logger.record("imitation/examples", trainer.n_examples)
    dump_time_logs(model)
