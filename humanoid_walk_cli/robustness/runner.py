"""Runs the protocol's episodes for one agent: the agent is built once per seed on the unperturbed env (so
nothing it reads at construction tells it the perturbation), then acts in a fresh env per perturbed episode.

A learner is handed each fresh env with ``set_env`` before it acts there, as ``train``'s evaluation, the ladder
and ``compare`` do (SB3's way to point a model at an env; no learner here writes anything into it)."""

from __future__ import annotations

import math
import multiprocessing as mp
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from humanoid_walk_cli.robustness.protocol import Protocol, Trial, ground_trials, nominal_trial, push_trials

#: The speed at the end of an episode is measured over its last seconds.
FINAL_SPEED_SECONDS = 3.0


@dataclass(frozen=True)
class TrialResult:
    """One episode's outcome.

    :param algo: the agent
    :param env_id: the env id
    :param trial: what was done to it
    :param fell: it fell (or the physics failed) before the trial's end
    :param seconds: simulated seconds it ran
    :param distance: forward distance of the torso, m (horizontal)
    :param final_speed: forward speed over the last ``FINAL_SPEED_SECONDS``, m/s (NaN after a fall)
    :param left_strikes: the left foot's heel strike times, s (kept for the nominal run only)
    """

    algo: str
    env_id: str
    trial: Trial
    fell: bool
    seconds: float
    distance: float
    final_speed: float
    left_strikes: tuple[float, ...] = field(default=(), repr=False)

    @property
    def survived(self) -> bool:
        """No fall until the trial's end."""
        return not self.fell

    @property
    def velocity(self) -> float:
        """Distance over duration, m/s."""
        return self.distance / self.seconds if self.seconds > 0 else math.nan

    def row(self) -> dict[str, Any]:
        """A flat row for ``robustness.csv``."""
        trial = asdict(self.trial)
        trial.pop("env_kwargs")
        trial["limit_s"] = trial.pop("seconds")
        return {
            "algo": self.algo,
            "env_id": self.env_id,
            **trial,
            "fell": self.fell,
            "survived": self.survived,
            "seconds": round(self.seconds, 4),
            "distance": round(self.distance, 4),
            "velocity": round(self.velocity, 4),
            "final_speed": round(self.final_speed, 4),
        }


def run_episode(agent: Any, env: Any, seed: int, seconds: float) -> tuple[bool, float, float, float, list[float]]:
    """One deterministic episode of at most ``seconds`` (and the env's own time limit).

    :param agent: anything with SB3's ``predict``
    :param env: a gymnasium env (wrapped or not)
    :param seed: the reset seed
    :param seconds: simulated seconds to run at most
    :return: fell, seconds run, distance, final speed, the left foot's heel strike times
    """
    from humanoid_walk_env.foot_contacts import HEEL_STRIKE

    obs, info = env.reset(seed=seed)
    x0 = info["x_position"]
    trace = [(0.0, x0)]
    strikes: dict[int, float] = {}
    state, start, fell, t = None, True, False, 0.0
    while True:
        action, state = agent.predict(obs, state=state, episode_start=np.array([start]), deterministic=True)
        start = False
        obs, _, terminated, truncated, info = env.step(action)
        contacts = info["foot_contacts"]
        t = contacts.physics_steps * contacts.step_seconds
        for event in contacts.events:
            if event.kind == HEEL_STRIKE and event.foot == 0:
                strikes[event.index] = event.step * contacts.step_seconds
        trace.append((t, info["x_position"]))
        if terminated:
            fell = True
            break
        if truncated or t >= seconds - 1e-9:
            break
    x = trace[-1][1]
    final = math.nan
    if not fell and t >= FINAL_SPEED_SECONDS:
        earlier = next(xv for tv, xv in reversed(trace) if tv <= t - FINAL_SPEED_SECONDS + 1e-9)
        final = (x - earlier) / FINAL_SPEED_SECONDS
    return fell, t, x - x0, final, [strikes[i] for i in sorted(strikes)]


@dataclass(frozen=True)
class AgentSpec:
    """What a worker process needs to rebuild an agent (picklable).

    :param algo: the algo name
    :param env_id: the env id
    :param folder: ``train``'s log folder (learners)
    :param exp_id: the run number (0: the latest)
    :param overrides: env kwargs over the run's (``balance_assist`` False unless they say otherwise)
    :param agent_seed: seed of a fixed policy that draws random numbers
    :param hyperparams: a fixed policy's settings over its YAML entry (e.g. BalancedGait's ``recovery``)
    """

    algo: str
    env_id: str
    folder: str = "logs"
    exp_id: int = 0
    overrides: Mapping[str, Any] = field(default_factory=dict)
    agent_seed: int = 0
    hyperparams: Mapping[str, Any] = field(default_factory=dict)


def seed_results(spec: AgentSpec, protocol: Protocol, seed: int) -> list[TrialResult]:
    """Every episode of one reset seed: the nominal run, its pushes, then the grounds.

    :param spec: the agent
    :param protocol: the protocol
    :param seed: the reset seed
    """
    from humanoid_walk_cli.envs import make_env
    from humanoid_walk_cli.ladder.command import agent_source

    overrides = {"balance_assist": False, **spec.overrides}  # the lab measures the agent alone, unless told
    source = agent_source(
        spec.algo, spec.env_id, spec.folder, spec.exp_id, overrides, spec.agent_seed, None, dict(spec.hyperparams)
    )
    nominal_env = source.play_env(make_env(spec.env_id, source.env_kwargs, source.env_wrapper))
    try:
        agent = source.build(nominal_env)
        nominal_friction = float(nominal_env.unwrapped.ground_friction)
        trial = nominal_trial(protocol, seed)
        fell, t, d, v, strikes = run_episode(agent, nominal_env, seed, trial.seconds)
        out = [TrialResult(spec.algo, spec.env_id, trial, fell, t, d, v, tuple(strikes))]
    finally:
        nominal_env.close()
    for trial in push_trials(protocol, seed, strikes) + ground_trials(protocol, seed, nominal_friction):
        env = source.play_env(make_env(spec.env_id, {**source.env_kwargs, **trial.env_kwargs}, source.env_wrapper))
        try:
            if source.learner:
                agent.set_env(env)
            fell, t, d, v, _ = run_episode(agent, env, seed, trial.seconds)
        finally:
            env.close()
        out.append(TrialResult(spec.algo, spec.env_id, trial, fell, t, d, v))
    return out


def run_protocol(
    spec: AgentSpec, protocol: Protocol, jobs: int = 1, report: Callable[[int], None] | None = None
) -> list[TrialResult]:
    """Every seed's episodes, in ``jobs`` processes (one seed per task).

    :param spec: the agent
    :param protocol: the protocol
    :param jobs: worker processes (1: this process)
    :param report: called with the number of seeds done so far
    """
    results: list[TrialResult] = []
    if jobs <= 1:
        for k, seed in enumerate(protocol.seeds):
            results += seed_results(spec, protocol, seed)
            if report is not None:
                report(k + 1)
        return results
    ctx = mp.get_context("spawn")
    with ProcessPoolExecutor(min(jobs, len(protocol.seeds)), mp_context=ctx) as pool:
        futures = [pool.submit(seed_results, spec, protocol, seed) for seed in protocol.seeds]
        for k, future in enumerate(futures):
            results += future.result()
            if report is not None:
                report(k + 1)
    return results


def by_test(results: Sequence[TrialResult], test: str) -> list[TrialResult]:
    """The results of one test (``"push"``, ...)."""
    return [r for r in results if r.trial.test == test]
