"""Counts the control steps a VecEnv simulates, reports them to a progress bar (or to the parent
process of a ``compare`` worker), and stops a run when asked to (Ctrl-C in ``compare``)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper


class StopRequested(Exception):
    """Raised inside a run when its stop flag is set; the run saves what it has and returns."""


class ProgressVecEnv(VecEnvWrapper):
    """A transparent VecEnvWrapper around the training env: every step adds the control steps it
    simulated (``info["control_steps"]``, 1 without an action-repeat wrapper) to ``control_steps``.

    Wrapping the VecEnv rather than using an SB3 callback covers every agent alike, the fixed
    policies (run by ``run_policy``) and the agents' own inner phases included.

    :param venv: the VecEnv
    :param report: called with each step's new control steps (a tqdm bar's ``update``), or None
    :param should_stop: polled after each step; True raises :class:`StopRequested`
    :param report_every: control steps gathered before ``report`` is called (a queue put is not free)
    """

    def __init__(
        self,
        venv: VecEnv,
        report: Callable[[int], Any] | None = None,
        should_stop: Callable[[], bool] | None = None,
        report_every: int = 200,
    ) -> None:
        super().__init__(venv)
        self.report = report
        self.should_stop = should_stop
        self.report_every = max(1, int(report_every))
        self.control_steps = 0
        self._unreported = 0

    def reset(self) -> np.ndarray:
        return self.venv.reset()

    def step_wait(self) -> Any:
        obs, rewards, dones, infos = self.venv.step_wait()
        steps = sum(int(info.get("control_steps", 1)) for info in infos)
        self.control_steps += steps
        self._unreported += steps
        if self.report is not None and self._unreported >= self.report_every:
            self.flush()
        if self.should_stop is not None and self.should_stop():
            raise StopRequested
        return obs, rewards, dones, infos

    def flush(self) -> None:
        """Report the steps not reported yet."""
        if self.report is not None and self._unreported:
            self.report(self._unreported)
        self._unreported = 0
