"""Gait events per env, from the ``info["foot_contacts"]`` the env counts at the physics rate, turned
into :class:`GaitTally` windows (intervals, episodes) for :mod:`gait_parameters`.

The hot path (:meth:`GaitEvents.update`, once per VecEnv step) only appends the env's new heel strikes
and toe-offs and the torso's displacement; stance phases, steps and strides are worked out when a window
closes (:func:`window_tally`), from the episode's event list.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from humanoid_walk_env.foot_contacts import HEEL_STRIKE, FootContacts, FootEvent
from humanoid_walk_env.metrics.gait_parameters import GaitTally

#: Seconds before a fall that belong to the fall, not to the gait: the humanoid topples in about 1 s.
FALL_SECONDS = 1.0


def window_tally(
    events: Sequence[FootEvent],
    start: int,
    end: int,
    min_swing_steps: int,
    step_seconds: float,
    initial_stance: tuple[bool, bool] = (False, False),
) -> GaitTally:
    """The debounced stance, steps and strides of the physics steps ``start + 1 .. end`` of one episode.

    A stance runs from a heel strike to the next toe-off of that foot (both inclusive); one still open
    runs to ``end``. Double support is the gait cycle's: both feet in stance after one foot landed while
    the other stood (from that heel strike to the other's toe-off); two stances begun by strikes within
    ``min_swing_steps`` of each other (both feet landing at once: a hop, or the start pose) are a joint
    stance, counted in ``joint_stance_steps``, not as double support. A step is a heel strike following
    the other foot's (more than ``min_swing_steps`` later), a stride a heel strike following the same
    foot's; each is counted in the window of its second strike. The raw contact counts and the
    displacement are not filled in here.

    :param events: the episode's events (in any order: they are taken in order of their physics step; the
        env appends a toe-off ``min_swing_steps`` after its step, so it can follow the other foot's strike)
    :param start: physics step before the window (0: the reset)
    :param end: the window's last physics step
    :param min_swing_steps: the env's debounce (``FootContacts.min_swing_steps``)
    :param step_seconds: seconds per physics step
    :param initial_stance: (left, right) in stance at the reset
    """
    tally = GaitTally(physics_steps=max(0, end - start), step_seconds=step_seconds)
    n = tally.physics_steps
    # The physics step at which the stance covering each step began; -1: not in stance.
    began = np.full((2, n), -1, dtype=np.int64)
    opened: list[int | None] = [0 if initial_stance[0] else None, 0 if initial_stance[1] else None]

    def mark(foot: int, first: int, last: int) -> None:
        lo, hi = max(first, start + 1), min(last, end)
        if lo <= hi:
            began[foot, lo - start - 1 : hi - start] = first

    previous: FootEvent | None = None
    last_strike: list[FootEvent | None] = [None, None]
    for event in sorted(events, key=lambda e: e.step):  # stable: same-step events keep their order
        if event.step > end:
            break
        if event.kind == HEEL_STRIKE:
            opened[event.foot] = event.step
            in_window = event.step > start
            if in_window:
                tally.heel_strikes[event.foot] += 1
            same = last_strike[event.foot]
            if same is not None and in_window:
                tally.stride_times.append((event.step - same.step) * step_seconds)
                tally.strides_per_foot[event.foot] += 1
                tally.stride_lengths.append(event.x - same.x)
            if previous is not None and in_window:
                if previous.foot == event.foot:
                    tally.repeats += 1
                elif event.step - previous.step <= min_swing_steps:
                    tally.together += 1
                else:
                    tally.alternations += 1
                    tally.step_times[event.foot].append((event.step - previous.step) * step_seconds)
                    tally.step_lengths[event.foot].append(event.x - previous.x)
                    tally.step_widths.append(abs(event.y - previous.y))
            previous = event
            last_strike[event.foot] = event
        else:
            first = opened[event.foot]
            if first is not None:
                mark(event.foot, first, event.step)
            opened[event.foot] = None
    for foot in (0, 1):
        first = opened[foot]
        if first is not None:
            mark(foot, first, end)
    left, right = began >= 0
    both = left & right
    joint = both & (np.abs(began[0] - began[1]) <= min_swing_steps)
    tally.stance_steps = [int(left.sum()), int(right.sum())]
    tally.double_steps = int(np.count_nonzero(both & ~joint))
    tally.joint_stance_steps = int(np.count_nonzero(joint))
    tally.flight_steps = int(np.count_nonzero(~(left | right)))
    return tally


class _EnvState:
    """One env's episode so far: its events, the latest counts, and the torso's trace."""

    def __init__(self, start: FootContacts | None, x: float | None, y: float | None) -> None:
        self.events: list[FootEvent] = []
        self.next_index = 0
        self.missed = 0
        self.first = start  # counts at the reset (None: not given; then zeros)
        self.latest = start
        # The counts after each step, by physics step: a fall's cut-off part gets its own raw counts.
        self.count_steps: list[int] = [] if start is None else [start.physics_steps]
        self.counts: list[FootContacts] = [] if start is None else [start]
        self.window_start = start  # counts at the open interval's start
        self.window_missed = 0
        # (physics step, torso x, torso y) after each step, from the reset (when its position is known).
        self.trace: list[tuple[int, float, float]] = [] if x is None or y is None else [(0, x, y)]

    def take(self, contacts: FootContacts, x: Any, y: Any) -> None:
        for event in contacts.events:
            if event.index < self.next_index:
                continue
            if event.index > self.next_index:
                self.missed += event.index - self.next_index
                self.window_missed += event.index - self.next_index
            self.events.append(event)
            self.next_index = event.index + 1
        self.latest = contacts
        self.count_steps.append(contacts.physics_steps)
        self.counts.append(contacts)
        if x is not None and y is not None:
            self.trace.append((contacts.physics_steps, float(x), float(y)))

    def _position(self, step: int) -> tuple[float, float] | None:
        # The torso at the last trace entry at or before ``step`` (the first entry if none is).
        if not self.trace:
            return None
        k = bisect.bisect_right(self.trace, (step, math.inf, math.inf)) - 1
        _, x, y = self.trace[max(k, 0)]
        return x, y

    def _counts_at(self, step: int, since: FootContacts | None) -> FootContacts | None:
        """The counts of the last step at or before physics step ``step`` (``since`` if none is after it)."""
        k = bisect.bisect_right(self.count_steps, step) - 1
        start = since.physics_steps if since is not None else 0
        if k < 0 or self.count_steps[k] <= start:
            return since
        return self.counts[k]

    def tallies(self, since: FootContacts | None, missed: int, cut_steps: int = 0) -> list[GaitTally]:
        """The raw tallies from ``since`` to now: one, or two when the last ``cut_steps`` (a fall) are cut
        off into a tally of their own with no strides (pooled as unsteady). The cut falls on a step the
        env reported, so that each part gets the raw contact counts of its own physics steps."""
        now = self.latest
        if now is None:
            return []
        initial = self.first.stance if self.first is not None else (False, False)
        start = since.physics_steps if since is not None else 0
        end = now.physics_steps
        kept = now if cut_steps <= 0 else self._counts_at(end - cut_steps, since)
        kept_end = kept.physics_steps if kept is not None else 0
        kept_end = max(start, kept_end)
        tally = window_tally(self.events, start, kept_end, now.min_swing_steps, now.step_seconds, initial)
        tally.sample_steps = now.sample_steps
        tally.missed_events = missed
        begin, finish = self._position(start), self._position(kept_end)
        if begin is not None and finish is not None:
            tally.dx, tally.dy = finish[0] - begin[0], finish[1] - begin[1]
            tally.displacement_known = True
        fall = GaitTally(physics_steps=end - kept_end, step_seconds=now.step_seconds, sample_steps=now.sample_steps)
        # The raw contact counts of each part: from the counts the env reported at its ends.
        _raw_counts(tally, since, kept)
        _raw_counts(fall, kept, now)
        return [t for t in (tally, fall) if t.physics_steps > 0 or t is tally]


def _raw_counts(tally: GaitTally, first: FootContacts | None, last: FootContacts | None) -> None:
    """Fill ``tally``'s raw contact counts with those between two reports (None: the reset's zeros)."""
    if last is None:
        return
    for k in (0, 1):
        tally.contact_steps[k] = last.contact_steps[k] - (first.contact_steps[k] if first else 0)
    tally.contact_double_steps = last.double_steps - (first.double_steps if first else 0)
    tally.contact_flight_steps = last.flight_steps - (first.flight_steps if first else 0)


class GaitEvents:
    """Collects the gait events of ``n_envs`` envs and closes them into interval and episode tallies.

    Envs whose info has no ``foot_contacts`` (not a HumanoidWalkEnv) are skipped: their tallies stay empty
    and the parameters say "n/a". The last ``fall_seconds`` before a fall are the fall, not the gait: they
    are set aside as unsteady.

    :param n_envs: number of parallel envs
    :param fall_seconds: seconds before a fall that are cut off from the gait
    """

    def __init__(self, n_envs: int = 1, fall_seconds: float = FALL_SECONDS) -> None:
        self.n_envs = int(n_envs)
        self.fall_seconds = float(fall_seconds)
        self._envs = [_EnvState(None, None, None) for _ in range(self.n_envs)]
        self._interval = GaitTally()
        self._total = GaitTally()

    def start(self, reset_infos: Sequence[Mapping[str, Any]] | None) -> None:
        """Begin every env's episode from its reset info (or from nothing).

        :param reset_infos: one reset info per env, or None
        """
        for i in range(self.n_envs):
            self._envs[i] = _new_state(reset_infos, i)

    def update(self, i: int, info: Mapping[str, Any]) -> None:
        """Take env ``i``'s step (hot path: new events and the torso's position only).

        :param i: the env's index
        :param info: its step's info
        """
        contacts = info.get("foot_contacts")
        if contacts is not None:
            self._envs[i].take(contacts, info.get("x_position"), info.get("y_position"))

    def end_episode(self, i: int, reset_infos: Sequence[Mapping[str, Any]] | None, fell: bool = False) -> GaitTally:
        """Close env ``i``'s episode (its last step was already given to :meth:`update`).

        :param i: the env's index
        :param reset_infos: the VecEnv's reset infos after the step (the next episode's start), or None
        :param fell: the episode ended in a fall (its last ``fall_seconds`` are cut off)
        :return: the episode's tally, pooled (empty if the env reports no foot contacts)
        """
        state = self._envs[i]
        cut = 0
        if fell and state.latest is not None:
            cut = round(self.fall_seconds / state.latest.step_seconds)
        episode = GaitTally()
        for tally in state.tallies(state.first, state.missed, cut):
            episode.add(tally)
        for tally in state.tallies(state.window_start, state.window_missed, cut):
            self._interval.add(tally)
        self._total.add(episode)
        self._envs[i] = _new_state(reset_infos, i)
        return episode

    def close_interval(self) -> GaitTally:
        """The tally of the interval that ends now, pooled over envs; the next one starts empty."""
        for state in self._envs:
            for tally in state.tallies(state.window_start, state.window_missed):
                self._interval.add(tally)
            state.window_start = state.latest
            state.window_missed = 0
        tally, self._interval = self._interval, GaitTally()
        return tally

    def total(self) -> GaitTally:
        """Everything so far: the finished episodes and the running ones up to now."""
        total = GaitTally()
        total.add(self._total)
        for state in self._envs:
            for tally in state.tallies(state.first, state.missed):
                total.add(tally)
        return total


def _new_state(reset_infos: Sequence[Mapping[str, Any]] | None, i: int) -> _EnvState:
    info = reset_infos[i] if reset_infos is not None and i < len(reset_infos) else {}
    contacts = info.get("foot_contacts")
    x, y = info.get("x_position"), info.get("y_position")
    return _EnvState(contacts, None if x is None else float(x), None if y is None else float(y))
