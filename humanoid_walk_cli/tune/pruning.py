"""The SB3 callback that evaluates the agent at fixed points of training, reports each evaluation to
its Optuna trial and stops training when the trial's pruner says it is not worth finishing (as
rl-baselines3-zoo's ``TrialEvalCallback`` does)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import optuna
from stable_baselines3.common.callbacks import BaseCallback


class TrialEvalCallback(BaseCallback):
    """Every ``eval_every`` agent steps: ``value = evaluate(model)``, ``trial.report(value, step)``,
    and stop if ``trial.should_prune()``.

    :param trial: the Optuna trial
    :param evaluate: scores the model (higher is better), e.g. forward velocity of a greedy run
    :param eval_every: agent steps (summed over envs) between two evaluations
    :param max_evaluations: evaluations during training at most: an algorithm that overshoots its
        budget (PPO finishes its rollout of ``n_steps``) is not evaluated again and again past it
    :param verbose: 1 prints each evaluation
    """

    def __init__(
        self,
        trial: optuna.Trial,
        evaluate: Callable[[Any], float],
        eval_every: int,
        max_evaluations: int | None = None,
        verbose: int = 0,
    ) -> None:
        super().__init__(verbose=verbose)
        if eval_every < 1:
            raise ValueError(f"eval_every must be >= 1 agent step, got {eval_every}")
        self.trial = trial
        self.evaluate = evaluate
        self.eval_every = int(eval_every)
        self.max_evaluations = max_evaluations
        self.next_eval = self.eval_every
        self.evaluations: list[tuple[int, float]] = []
        self.pruned = False

    def evaluate_now(self) -> float:
        """Evaluate, record and report at the current step (also used once after training)."""
        value = float(self.evaluate(self.model))
        step = int(self.num_timesteps)
        self.evaluations.append((step, value))
        self.trial.report(value, step)
        if self.verbose:
            print(f"trial {self.trial.number}: step {step}: {value:.3f}")
        return value

    def _on_step(self) -> bool:
        if self.num_timesteps < self.next_eval:
            return True
        if self.max_evaluations is not None and len(self.evaluations) >= self.max_evaluations:
            return True
        while self.next_eval <= self.num_timesteps:
            self.next_eval += self.eval_every
        self.evaluate_now()
        if self.trial.should_prune():
            self.pruned = True
            return False  # SB3 (and this project's agents) stop learn() when a callback says False
        return True

    def last_step(self) -> int:
        """The step of the last evaluation (-1 before any)."""
        return self.evaluations[-1][0] if self.evaluations else -1
