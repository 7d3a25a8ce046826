"""Walking metrics accumulated from the env's per-step ``info``: the paper's forward velocity per fixed
interval of simulated time, distance per episode, falls per minute and the mechanical cost of transport.

The accumulator is pure bookkeeping (no SB3, no tensorboard), so the SB3 callback, the plain policy
runner and the tests all compute the same numbers from the same code.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from humanoid_walk_env.metrics.assist_tally import AssistTally
from humanoid_walk_env.metrics.gait_events import FALL_SECONDS, GaitEvents
from humanoid_walk_env.metrics.gait_parameters import GaitParameters, gait_parameters

GRAVITY = 9.81

# The same keys for every agent, so tensorboard overlays random, hand-coded, DQN, PPO and the tree agent.
KEY_FORWARD_VELOCITY = "walk/forward_velocity"
KEY_FALLS_PER_MIN = "walk/falls_per_min"
KEY_COST_OF_TRANSPORT = "walk/cost_of_transport"
KEY_DISTANCE = "walk/distance"
KEY_DISTANCE_BEFORE_FALL = "walk/distance_before_fall"
KEY_EPISODE_LENGTH = "walk/episode_length"
KEY_ASSIST_KP = "walk/assist_kp"
KEY_ASSIST_TORQUE = "walk/assist_torque"
KEY_ASSIST_RELIANCE = "walk/assist_reliance"
KEY_ASSIST_POSITIVE_WORK = "walk/assist_positive_work"
KEY_ASSIST_NEGATIVE_WORK = "walk/assist_negative_work"
KEY_COST_OF_TRANSPORT_WITH_ASSIST = "walk/assist_cost_of_transport"

_NAN = math.nan


@dataclass(frozen=True)
class IntervalRecord:
    """One fixed interval of simulated time, pooled over the envs of a VecEnv.

    :param control_steps: pooled control steps (all envs) at the end of the interval: the x-axis
    :param sim_time: simulated seconds per env at the end of the interval
    :param forward_velocity: forward progress / simulated time in m/s, fall resets' jumps back included
    :param falls_per_min: falls per minute of simulated time
    :param cost_of_transport: energy / (m g walked distance); NaN if it walked too little to divide by
    :param walked_distance: forward progress in metres without the reset jumps, summed over envs
    :param energy: mechanical energy in J, sum of |tau * omega| * dt, summed over envs
    :param assist_kp: the balance aid's mean roll/pitch stiffness over the interval, N*m (0: no aid)
    :param assist_torque: the aid's mean |roll/pitch torque| per control step, N*m
    :param assist_reliance: ``assist_torque`` / (m g h); NaN if m g h is unknown
    :param assist_positive_work: work the aid did on the torso where it pushed along the motion, J (all envs)
    :param assist_negative_work: work where it braked, J (<= 0, all envs)
    :param cost_of_transport_with_assist: (energy + the aid's positive work) / (m g walked distance)
    :param gait: the interval's gait parameters, pooled over envs (None: not measured)
    """

    control_steps: int
    sim_time: float
    forward_velocity: float
    falls_per_min: float
    cost_of_transport: float
    walked_distance: float
    energy: float
    assist_kp: float = _NAN
    assist_torque: float = _NAN
    assist_reliance: float = _NAN
    assist_positive_work: float = _NAN
    assist_negative_work: float = _NAN
    cost_of_transport_with_assist: float = _NAN
    gait: GaitParameters | None = None


@dataclass(frozen=True)
class EpisodeRecord:
    """One finished episode.

    :param control_steps: pooled control steps (all envs) when the episode ended: the x-axis
    :param distance: torso x at the end minus torso x at the reset, metres (a fall's lunge included)
    :param length: control steps of the episode
    :param fell: True if it terminated (a fall), False if it was truncated (time limit)
    :param energy: mechanical energy in J
    :param cost_of_transport: energy / (m g distance); NaN if the distance is too small to divide by
    :param assist_kp: the balance aid's mean roll/pitch stiffness, N*m (0: no aid)
    :param assist_torque: the aid's mean |roll/pitch torque| per control step, N*m
    :param assist_reliance: ``assist_torque`` / (m g h); NaN if m g h is unknown
    :param assist_positive_work: the aid's positive work, J
    :param assist_negative_work: the aid's negative work, J (<= 0)
    :param cost_of_transport_with_assist: (energy + the aid's positive work) / (m g distance)
    :param gait: the episode's gait parameters (None: not measured)
    :param distance_before_fall: ``distance`` without the fall: the torso's x ``fall_seconds`` (1 s) before a
        fall's end minus its x at the reset (0 for an episode that fell within that second); ``distance``
        when it did not fall. The default reward pays dx/dt, so a final lunge adds to ``distance``.
    """

    control_steps: int
    distance: float
    length: int
    fell: bool
    energy: float
    cost_of_transport: float
    assist_kp: float = _NAN
    assist_torque: float = _NAN
    assist_reliance: float = _NAN
    assist_positive_work: float = _NAN
    assist_negative_work: float = _NAN
    cost_of_transport_with_assist: float = _NAN
    gait: GaitParameters | None = None
    distance_before_fall: float = _NAN


@dataclass(frozen=True)
class WalkingSummary:
    """Totals over everything seen so far, for tables.

    :param sim_time: simulated seconds per env
    :param forward_velocity: total progress (fall resets included) / total simulated time, m/s: a fall's jump back
        to the start counts as negative progress (the paper's measure: falling costs the distance walked)
    :param mean_distance: mean distance of the finished episodes (NaN if none finished)
    :param mean_episode_length: mean control steps of the finished episodes (NaN if none finished)
    :param episodes: number of finished episodes
    :param falls: number of falls
    :param falls_per_min: falls per minute of simulated time
    :param cost_of_transport: total energy / (m g total walked distance); NaN if it walked too little
    :param walked_distance: total forward progress without reset jumps, metres (all envs)
    :param assist_kp: the balance aid's mean roll/pitch stiffness, N*m (0: no aid)
    :param assist_torque: the aid's mean |roll/pitch torque| per control step, N*m
    :param assist_reliance: ``assist_torque`` / (m g h); NaN if m g h is unknown
    :param assist_positive_work: the aid's positive work, J (all envs)
    :param assist_negative_work: the aid's negative work, J (<= 0, all envs)
    :param cost_of_transport_with_assist: (energy + the aid's positive work) / (m g walked distance)
    :param gait: the gait parameters of everything so far, pooled over envs and episodes
    :param mean_distance_before_fall: mean ``EpisodeRecord.distance_before_fall`` of the finished episodes: the
        distance without the falls' last second (NaN if none finished)
    """

    sim_time: float
    forward_velocity: float
    mean_distance: float
    mean_episode_length: float
    episodes: int
    falls: int
    falls_per_min: float
    cost_of_transport: float
    walked_distance: float
    assist_kp: float = _NAN
    assist_torque: float = _NAN
    assist_reliance: float = _NAN
    assist_positive_work: float = _NAN
    assist_negative_work: float = _NAN
    cost_of_transport_with_assist: float = _NAN
    gait: GaitParameters | None = None
    mean_distance_before_fall: float = _NAN
    #: Forward progress without the falls' jumps back / total simulated time, m/s: how fast it walks while up.
    walking_velocity: float = _NAN


def cost_of_transport(energy: float, total_mass: float, distance: float, min_distance: float) -> float:
    """Mechanical cost of transport, energy / (m g d); a walking human is about 0.05 (Collins et al. 2005).

    :param energy: mechanical energy in J
    :param total_mass: body mass in kg
    :param distance: forward distance in metres
    :param min_distance: below this distance the ratio is meaningless (it explodes), so NaN is returned
    :return: dimensionless cost of transport, or NaN
    """
    if distance < min_distance:
        return math.nan
    return energy / (total_mass * GRAVITY * distance)


class WalkingMetrics:
    """Accumulates the walking metrics over the steps of ``n_envs`` parallel envs.

    Feed it what a VecEnv returns (``infos``, ``dones`` and ``reset_infos``). An info may carry
    ``control_steps`` (how many control steps one agent step spanned, set by the action-repeat wrappers;
    1 if absent), with ``mechanical_power``, ``x_velocity`` and the aid's ``assist_*`` as means over those steps.
    The aid's account (``AssistTally``) is kept per interval, per episode and in total.

    Forward velocity follows the paper: the torso's forward progress in each interval divided by its
    duration. After a fall the body is reset to the start, and that jump back counts as (negative)
    progress (``count_fall_resets``), so falling forward earns nothing; a time-limit reset does not count.

    :param dt: simulated seconds per control step (``env.unwrapped.dt``)
    :param total_mass: body mass in kg (``env.unwrapped.total_mass``)
    :param n_envs: number of parallel envs
    :param interval_seconds: length of one velocity interval in simulated seconds per env
    :param count_fall_resets: count the jump back to the start after a fall as progress (the paper's plots)
    :param min_cot_distance: walked distance in metres below which the cost of transport is NaN
    :param toppling_stiffness: the body's m g h in N*m (``env.unwrapped.toppling_stiffness``), the
        denominator of the aid reliance; NaN: reliance not computed
    :param fall_seconds: seconds before a fall's end that belong to the fall (``distance_before_fall`` and the
        gait lab leave them out)
    """

    def __init__(
        self,
        dt: float,
        total_mass: float,
        n_envs: int = 1,
        interval_seconds: float = 10.0,
        count_fall_resets: bool = True,
        min_cot_distance: float = 0.1,
        toppling_stiffness: float = _NAN,
        fall_seconds: float = FALL_SECONDS,
    ) -> None:
        if not dt > 0:
            raise ValueError(f"dt must be > 0 seconds, got {dt}")
        if not total_mass > 0:
            raise ValueError(f"total_mass must be > 0 kg, got {total_mass}")
        if n_envs < 1:
            raise ValueError(f"n_envs must be >= 1, got {n_envs}")
        if not interval_seconds > 0:
            raise ValueError(f"interval_seconds must be > 0, got {interval_seconds}")
        if min_cot_distance < 0:
            raise ValueError(f"min_cot_distance must be >= 0 metres, got {min_cot_distance}")
        if not fall_seconds >= 0:
            raise ValueError(f"fall_seconds must be >= 0 seconds, got {fall_seconds}")
        self.dt = float(dt)
        self.total_mass = float(total_mass)
        self.n_envs = int(n_envs)
        self.count_fall_resets = bool(count_fall_resets)
        self.min_cot_distance = float(min_cot_distance)
        self.toppling_stiffness = float(toppling_stiffness)
        # Counting integer control steps (not summing float seconds) keeps interval boundaries exact.
        self.interval_steps = max(1, round(interval_seconds / self.dt))
        self.intervals: list[IntervalRecord] = []
        self.episodes: list[EpisodeRecord] = []
        self.control_steps = 0  # pooled over envs
        # Per env: the torso x before the next step (NaN: unknown until the next info arrives), the
        # episode's start x, its length and energy, and the terminal x of a fall whose jump is still owed.
        self._x_prev = np.full(self.n_envs, np.nan)
        self._episode_start_x = np.full(self.n_envs, np.nan)
        self._episode_steps = np.zeros(self.n_envs, dtype=np.int64)
        self._episode_energy = np.zeros(self.n_envs)
        self._owed_fall_x = np.full(self.n_envs, np.nan)
        self._episode_assist = [AssistTally() for _ in range(self.n_envs)]
        # Per env, (control steps into the episode, torso x) of its latest steps: where it was a second
        # before a fall. At most one entry per control step, so fall_steps + 1 of them always reach back.
        self.fall_steps = round(fall_seconds / self.dt)
        self._recent_x: list[deque[tuple[int, float]]] = [deque(maxlen=self.fall_steps + 1) for _ in range(self.n_envs)]
        #: The gait events (heel strikes, toe-offs, stance) behind every record's ``gait``.
        self.gait_events = GaitEvents(self.n_envs, fall_seconds)
        self._reset_interval()
        self._total = {"steps": 0, "progress": 0.0, "walked": 0.0, "energy": 0.0, "falls": 0}
        self._total_assist = AssistTally()

    def _reset_interval(self) -> None:
        self._iv_steps = 0
        self._iv_progress = 0.0
        self._iv_walked = 0.0
        self._iv_energy = 0.0
        self._iv_falls = 0
        self._iv_assist = AssistTally()

    def start(self, reset_infos: Sequence[Mapping[str, Any]] | None) -> None:
        """Record where each env starts (the infos ``reset`` returned); missing positions are inferred later.

        Also the call for envs reset by hand mid-way (e.g. a second ``learn()``): the unfinished
        episodes are dropped, neither recorded nor counted as progress or falls; the finished
        records, the current interval and a finished fall's jump back (still owed) stay.

        :param reset_infos: one reset info per env, or None
        """
        for i in range(self.n_envs):
            x = _reset_x(reset_infos, i)
            self._x_prev[i] = x
            self._episode_start_x[i] = x
        self._episode_steps[:] = 0
        self._episode_energy[:] = 0.0
        for recent in self._recent_x:
            recent.clear()
        self.gait_events.start(reset_infos)

    def update(
        self,
        infos: Sequence[Mapping[str, Any]],
        dones: Sequence[bool] | np.ndarray,
        reset_infos: Sequence[Mapping[str, Any]] | None = None,
    ) -> tuple[list[IntervalRecord], list[EpisodeRecord]]:
        """Add one VecEnv step.

        :param infos: the step's info per env (at a done step: the terminal step's info, as VecEnvs give it)
        :param dones: done flag per env; a done is a fall unless ``info["TimeLimit.truncated"]`` is True
        :param reset_infos: the VecEnv's ``reset_infos`` after the step (the new episodes' start), or None
        :return: the intervals and the episodes completed by this step
        """
        if len(infos) != self.n_envs:
            raise ValueError(f"infos must have one dict per env ({self.n_envs}), got {len(infos)}")
        new_episodes: list[EpisodeRecord] = []
        for i, info in enumerate(infos):
            n = int(info.get("control_steps", 1))
            x = float(info["x_position"])
            if math.isnan(self._x_prev[i]):
                # No reset position was given: back out the step's start from its mean velocity.
                self._x_prev[i] = x - float(info.get("x_velocity", 0.0)) * self.dt * n
                if math.isnan(self._episode_start_x[i]):
                    self._episode_start_x[i] = self._x_prev[i]
            if not math.isnan(self._owed_fall_x[i]):
                self._add_progress(self._x_prev[i] - self._owed_fall_x[i], walked=False)
                self._owed_fall_x[i] = np.nan
            energy = float(info.get("mechanical_power", 0.0)) * self.dt * n
            self._add_progress(x - self._x_prev[i], walked=True)
            self._iv_energy += energy
            self._total["energy"] += energy
            self._iv_steps += n
            self._total["steps"] += n
            self.control_steps += n
            self._episode_steps[i] += n
            self._episode_energy[i] += energy
            for tally in (self._iv_assist, self._episode_assist[i], self._total_assist):
                tally.add(info, n, self.dt)
            self._x_prev[i] = x
            self._recent_x[i].append((int(self._episode_steps[i]), x))
            self.gait_events.update(i, info)
            if bool(dones[i]):
                new_episodes.append(self._end_episode(i, x, info, reset_infos))
        self.episodes.extend(new_episodes)
        new_intervals: list[IntervalRecord] = []
        while self._iv_steps >= self.interval_steps * self.n_envs:
            new_intervals.append(self._close_interval())
        return new_intervals, new_episodes

    def _add_progress(self, dx: float, walked: bool) -> None:
        dx = float(dx)  # plain floats in the records, not numpy scalars
        self._iv_progress += dx
        self._total["progress"] += dx
        if walked:
            self._iv_walked += dx
            self._total["walked"] += dx

    def _end_episode(
        self, i: int, x: float, info: Mapping[str, Any], reset_infos: Sequence[Mapping[str, Any]] | None
    ) -> EpisodeRecord:
        fell = not bool(info.get("TimeLimit.truncated", False))
        distance = float(x - self._episode_start_x[i])
        before_fall = distance
        if fell:
            # The torso's x at the last step at least fall_steps before the end (the start if none was).
            cut = int(self._episode_steps[i]) - self.fall_steps
            kept = [xk for steps, xk in self._recent_x[i] if steps <= cut]
            before_fall = float(kept[-1] - self._episode_start_x[i]) if kept and cut > 0 else 0.0
        energy = float(self._episode_energy[i])
        record = EpisodeRecord(
            control_steps=self.control_steps,
            distance=distance,
            length=int(self._episode_steps[i]),
            fell=fell,
            energy=energy,
            cost_of_transport=cost_of_transport(energy, self.total_mass, distance, self.min_cot_distance),
            **self._assist_fields(self._episode_assist[i], energy, distance),
            gait=gait_parameters(self.gait_events.end_episode(i, reset_infos, fell)),
            distance_before_fall=before_fall,
        )
        if fell:
            self._iv_falls += 1
            self._total["falls"] += 1
        new_x = _reset_x(reset_infos, i)
        if fell and self.count_fall_resets:
            if math.isnan(new_x):
                self._owed_fall_x[i] = x  # settled at the next step, once the new start is known
            else:
                self._add_progress(new_x - x, walked=False)
        self._x_prev[i] = new_x
        self._episode_start_x[i] = new_x
        self._episode_steps[i] = 0
        self._episode_energy[i] = 0.0
        self._episode_assist[i] = AssistTally()
        self._recent_x[i].clear()
        return record

    def _close_interval(self) -> IntervalRecord:
        # A multi-step action can overshoot the boundary; the record uses the time actually elapsed.
        seconds = self._iv_steps * self.dt  # pooled over envs
        record = IntervalRecord(
            control_steps=self.control_steps,
            sim_time=self.control_steps * self.dt / self.n_envs,
            forward_velocity=self._iv_progress / seconds,
            falls_per_min=self._iv_falls / (seconds / 60.0),
            cost_of_transport=cost_of_transport(
                self._iv_energy, self.total_mass, self._iv_walked, self.min_cot_distance
            ),
            walked_distance=self._iv_walked,
            energy=self._iv_energy,
            **self._assist_fields(self._iv_assist, self._iv_energy, self._iv_walked),
            gait=gait_parameters(self.gait_events.close_interval()),
        )
        self.intervals.append(record)
        self._reset_interval()
        return record

    def summary(self) -> WalkingSummary:
        """Totals over all steps so far (the open interval included)."""
        seconds = self._total["steps"] * self.dt
        distances = [e.distance for e in self.episodes]
        lengths = [e.length for e in self.episodes]
        return WalkingSummary(
            sim_time=seconds / self.n_envs,
            forward_velocity=self._total["progress"] / seconds if seconds > 0 else math.nan,
            walking_velocity=self._total["walked"] / seconds if seconds > 0 else math.nan,
            mean_distance=float(np.mean(distances)) if distances else math.nan,
            mean_distance_before_fall=float(np.mean([e.distance_before_fall for e in self.episodes]))
            if self.episodes
            else math.nan,
            mean_episode_length=float(np.mean(lengths)) if lengths else math.nan,
            episodes=len(self.episodes),
            falls=int(self._total["falls"]),
            falls_per_min=self._total["falls"] / (seconds / 60.0) if seconds > 0 else math.nan,
            cost_of_transport=cost_of_transport(
                self._total["energy"], self.total_mass, self._total["walked"], self.min_cot_distance
            ),
            walked_distance=float(self._total["walked"]),
            **self._assist_fields(self._total_assist, self._total["energy"], self._total["walked"]),
            gait=gait_parameters(self.gait_events.total()),
        )

    def _assist_fields(self, tally: AssistTally, energy: float, distance: float) -> dict[str, float]:
        """The aid's fields of a record: its account over the record's steps."""
        return {
            "assist_kp": tally.mean_kp(),
            "assist_torque": tally.mean_torque(),
            "assist_reliance": tally.reliance(self.toppling_stiffness),
            "assist_positive_work": tally.positive_work,
            "assist_negative_work": tally.negative_work,
            "cost_of_transport_with_assist": cost_of_transport(
                energy + tally.positive_work, self.total_mass, distance, self.min_cot_distance
            ),
        }


def _reset_x(reset_infos: Sequence[Mapping[str, Any]] | None, i: int) -> float:
    """The start x of env ``i`` from its reset info, NaN when not given."""
    if reset_infos is None or i >= len(reset_infos) or "x_position" not in reset_infos[i]:
        return math.nan
    return float(reset_infos[i]["x_position"])
