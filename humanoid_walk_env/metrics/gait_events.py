"""Gait events per env, from the ``info["foot_contacts"]`` the env counts at the physics rate, turned
into :class:`GaitTally` windows (intervals, episodes) for :mod:`gait_parameters`.

The hot path (:meth:`GaitEvents.update`, once per VecEnv step) only appends the env's new heel strikes
and toe-offs and the torso's displacement; stance phases, steps and strides are worked out when a window
closes (:func:`window_tally`), from the episode's event list.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from humanoid_walk_env.foot_contacts import HEEL_STRIKE, FootContacts, FootEvent
from humanoid_walk_env.metrics.gait_parameters import GaitTally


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

    :param events: the episode's events, in order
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
    for event in events:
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
    """One env's episode so far."""

    def __init__(self, start: FootContacts | None, x: float | None, y: float | None) -> None:
        self.events: list[FootEvent] = []
        self.next_index = 0
        self.missed = 0
        self.first = start  # counts at the reset (None: not given; then zeros)
        self.latest = start
        self.window_start = start  # counts at the open interval's start
        self.window_missed = 0
        self.xy = (x, y)
        self.episode_dxy = [0.0, 0.0]
        self.window_dxy = [0.0, 0.0]

    def take(self, contacts: FootContacts) -> None:
        for event in contacts.events:
            if event.index < self.next_index:
                continue
            if event.index > self.next_index:
                self.missed += event.index - self.next_index
                self.window_missed += event.index - self.next_index
            self.events.append(event)
            self.next_index = event.index + 1
        self.latest = contacts

    def tally(self, since: FootContacts | None, missed: int, dxy: list[float]) -> GaitTally | None:
        now = self.latest
        if now is None:
            return None
        first = self.first
        initial = first.stance if first is not None else (False, False)
        start = since.physics_steps if since is not None else 0
        tally = window_tally(self.events, start, now.physics_steps, now.min_swing_steps, now.step_seconds, initial)
        tally.sample_steps = now.sample_steps
        before = since if since is not None else None
        for k in (0, 1):
            tally.contact_steps[k] = now.contact_steps[k] - (before.contact_steps[k] if before else 0)
        tally.contact_double_steps = now.double_steps - (before.double_steps if before else 0)
        tally.contact_flight_steps = now.flight_steps - (before.flight_steps if before else 0)
        tally.dx, tally.dy = dxy
        tally.missed_events = missed
        return tally


class GaitEvents:
    """Collects the gait events of ``n_envs`` envs and closes them into interval and episode tallies.

    Envs whose info has no ``foot_contacts`` (not a HumanoidWalkEnv) are skipped: their tallies stay empty
    and the parameters say "n/a".

    :param n_envs: number of parallel envs
    """

    def __init__(self, n_envs: int = 1) -> None:
        self.n_envs = int(n_envs)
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
        """Take env ``i``'s step (hot path: new events and the displacement only).

        :param i: the env's index
        :param info: its step's info
        """
        contacts = info.get("foot_contacts")
        if contacts is None:
            return
        state = self._envs[i]
        state.take(contacts)
        x, y = info.get("x_position"), info.get("y_position")
        if x is None or y is None:
            return
        px, py = state.xy
        if px is not None and py is not None:
            dx, dy = float(x) - px, float(y) - py
            state.episode_dxy[0] += dx
            state.episode_dxy[1] += dy
            state.window_dxy[0] += dx
            state.window_dxy[1] += dy
        state.xy = (float(x), float(y))

    def end_episode(self, i: int, reset_infos: Sequence[Mapping[str, Any]] | None) -> GaitTally:
        """Close env ``i``'s episode (its last step was already given to :meth:`update`).

        :param i: the env's index
        :param reset_infos: the VecEnv's reset infos after the step (the next episode's start), or None
        :return: the episode's tally (empty if the env reports no foot contacts)
        """
        state = self._envs[i]
        episode = state.tally(state.first, state.missed, state.episode_dxy) or GaitTally()
        window = state.tally(state.window_start, state.window_missed, state.window_dxy)
        if window is not None:
            self._interval.add(window)
        self._total.add(episode)
        self._envs[i] = _new_state(reset_infos, i)
        return episode

    def close_interval(self) -> GaitTally:
        """The tally of the interval that ends now, pooled over envs; the next one starts empty."""
        for state in self._envs:
            window = state.tally(state.window_start, state.window_missed, state.window_dxy)
            if window is not None:
                self._interval.add(window)
            state.window_start = state.latest
            state.window_missed = 0
            state.window_dxy = [0.0, 0.0]
        tally, self._interval = self._interval, GaitTally()
        return tally

    def total(self) -> GaitTally:
        """Everything so far: the finished episodes and the running ones up to now."""
        total = GaitTally()
        total.add(self._total)
        for state in self._envs:
            running = state.tally(state.first, state.missed, state.episode_dxy)
            if running is not None:
                total.add(running)
        return total


def _new_state(reset_infos: Sequence[Mapping[str, Any]] | None, i: int) -> _EnvState:
    info = reset_infos[i] if reset_infos is not None and i < len(reset_infos) else {}
    contacts = info.get("foot_contacts")
    x, y = info.get("x_position"), info.get("y_position")
    return _EnvState(contacts, None if x is None else float(x), None if y is None else float(y))
