"""Phase 1's loop: the teacher drives every env at scale 1.0 while the nets learn to imitate it,
chunk by chunk, until they meet the threshold or the phase's budget is spent.

The chunk logic (scoring, keeping, training) is :class:`ImitationPhase`'s; this module steps the
envs, feeds it, and logs each chunk's held-out error under ``imitation/``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from tree_agents.nn_delayed_q.controller import FeatureReader
from tree_agents.nn_delayed_q.imitation import ImitationPhase
from tree_agents.nn_delayed_q.imitation_trainer import ImitationTrainer
from tree_agents.nn_delayed_q.phase_context import PhaseContext


def run_imitation(
    ctx: PhaseContext,
    phase: ImitationPhase,
    trainer: ImitationTrainer,
    history: list[tuple[int, np.ndarray, np.ndarray]],
    *,
    reader: FeatureReader,
    joint_index: np.ndarray,
    joint_names: Sequence[str],
    action_space: spaces.Space,
    unit_action: int,
    coordinated: bool,
    commanded: bool,
    command_eps: float,
    budget_end: int,
    dagger: DaggerRounds | None = None,
) -> tuple[bool, bool | None]:
    """Phase 1 until converged or ``budget_end`` steps (with ``dagger``: every round, converged or not).

    :param ctx: the envs, the random generator, the logger and the algorithm's counters
    :param phase: the chunks' bookkeeping (``ImitationPhase``)
    :param trainer: the nets' trainer (its example count is logged)
    :param history: (steps, mse, relative mse) of every chunk, appended to
    :param reader: the nets' inputs from an observation
    :param joint_index: the joints the nets drive, in action order
    :param joint_names: their names, for the log keys
    :param action_space: the wrapped env's action space
    :param unit_action: the action of scale 1.0 (the teacher unchanged)
    :param coordinated: one head picks every joint's scale (a single discrete action)
    :param commanded: the teacher is a feedback controller steered by commands (labels come from ``info``)
    :param command_eps: with ``commanded``, the share of decisions that take another command
    :param budget_end: the step count at which phase 1 stops, converged or not
    :param dagger: DAgger's rounds (the nets' share of the driving per round, a refit at each round's end);
        None: the paper's imitation (the teacher drives throughout)
    :return: (False if a callback stopped training; whether the nets met the threshold, None if no chunk was
        judged since the last one: the verdict stands as it was)
    """
    n_envs = ctx.env.num_envs
    unit = np.full((n_envs, *action_space.shape), unit_action, dtype=np.int64)
    if coordinated:
        unit = unit.reshape(n_envs)
    valid = np.ones(n_envs, dtype=bool)
    if commanded:
        # The training env reports the teacher's every control step (what the nets saw, its action) in info.
        ctx.env.record = True
    start = ctx.num_timesteps()
    round_index = -1
    try:
        while ctx.num_timesteps() < budget_end:
            if dagger is not None:
                now = dagger.round_at(ctx.num_timesteps() - start, budget_end - start)
                if now != round_index:
                    if round_index >= 0 and phase.n_pending > 0:
                        _finish_chunk(ctx, phase, trainer, history, joint_names)  # refit on the aggregate
                    dagger.end_round(ctx.env)
                    round_index = now
                    # Round i: the nets drive each control step with probability 1 - beta_decay ** i.
                    ctx.env.nets_share = dagger.nets_share(round_index)
                    ctx.logger.record("imitation/nets_share", ctx.env.nets_share)
            if commanded:
                # Some decisions take another command, so that the nets see how the command moves the teacher.
                actions = unit.copy()
                other = ctx.rng.random(n_envs) < command_eps
                actions[other] = ctx.rng.integers(0, action_space.n, int(other.sum()))
                _, _, _, infos, keep_going = ctx.step(actions)
                chunk_full = False
                for info in infos:
                    seen = info["controller_observations"]
                    labels = info["controller_actions"][:, joint_index]
                    chunk_full = phase.add_labelled(reader.features(seen), labels)
            else:
                chunk_full = phase.add(ctx.last_obs(), valid)
                _, _, _, _, keep_going = ctx.step(unit)
            if not keep_going:
                return False, None
            if chunk_full:
                _finish_chunk(ctx, phase, trainer, history, joint_names)
                if phase.converged and dagger is None:
                    return True, True
    finally:
        if commanded:
            ctx.env.record = False
        if dagger is not None:
            dagger.end_round(ctx.env)
            ctx.env.nets_share = 0.0
    # The budget ran out mid-chunk: train on what is left rather than waste it (with a budget
    # below one chunk this is the only training, and it sets the nets' output range).
    if phase.n_pending > 0:
        _finish_chunk(ctx, phase, trainer, history, joint_names)
        return True, phase.converged
    return True, None


class DaggerRounds:
    """DAgger over phase 1's budget: ``rounds`` equal rounds; in round i the nets drive each control step with
    probability 1 - beta_decay ** i (round 0: the teacher alone, the paper's data), the teacher labels every
    state either way, the examples aggregate, and the nets are refit at each round's end (and after each chunk).

    :param rounds: the number of rounds
    :param beta_decay: the teacher's share decays as beta_decay ** i
    """

    def __init__(self, rounds: int, beta_decay: float) -> None:
        self.rounds = int(rounds)
        self.beta_decay = float(beta_decay)
        #: per finished round: (planned nets share, the share of control steps the nets really drove)
        self.shares: list[tuple[float, float]] = []
        self._counted = (0, 0)
        self._planned: float | None = None

    def round_at(self, steps: int, budget: int) -> int:
        """The round of the ``steps``-th step of a ``budget``-step phase."""
        return min(self.rounds - 1, steps * self.rounds // max(budget, 1))

    def nets_share(self, round_index: int) -> float:
        """1 - beta_decay ** round_index."""
        self._planned = 1.0 - self.beta_decay**round_index
        return self._planned

    def end_round(self, env: Any) -> None:
        """Record the round just ended (the training env counts who drove)."""
        counted = (env.nets_steps, env.control_steps)
        if self._planned is not None and counted[1] > self._counted[1]:
            share = (counted[0] - self._counted[0]) / (counted[1] - self._counted[1])
            self.shares.append((self._planned, share))
        self._counted, self._planned = counted, None


def _finish_chunk(
    ctx: PhaseContext,
    phase: ImitationPhase,
    trainer: ImitationTrainer,
    history: list[tuple[int, np.ndarray, np.ndarray]],
    joint_names: Sequence[str],
) -> None:
    mse, relative = phase.finish_chunk()
    history.append((ctx.num_timesteps(), mse, relative))
    for name, value, rel in zip(joint_names, mse, relative):
        ctx.logger.record(f"imitation/{name}_mse", float(value))
        ctx.logger.record(f"imitation/{name}_relative_mse", float(rel))
    ctx.logger.record("imitation/examples", trainer.n_examples)
    ctx.dump_logs()
