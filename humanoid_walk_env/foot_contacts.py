"""Foot contacts counted at the physics rate, and the gait events (heel strike, toe-off) they imply.

Read once per control step, the contacts alias badly: the position motors take a new target every
control step, and the stance foot's contact drops out for one physics step in four, always the last one,
which is the one a control-rate reading sees (the hand-coded gait then shows 57% flight instead of 35%).
So the env calls :meth:`FootContactCounter.sample` after every physics step (a substep hook,
``substeps.ContactHook``). The work per physics step is one ``getContactPoints`` call for both feet and a
few integer updates; the env's state takes the last physics step's contacts from ``pressing`` instead of
asking again; a foot's position is read only at a heel strike.

Events are debounced: a contact gap shorter than ``min_swing_seconds`` (contact chatter, a scuff) does
not end a stance. A *heel strike* is the first contact after at least that long off the ground; a
*toe-off* is the last contact before such a gap, declared once the gap has lasted that long.
"""

from __future__ import annotations

import functools
from typing import NamedTuple

import pybullet
from pybullet_utils.bullet_client import BulletClient

HEEL_STRIKE = "heel_strike"
TOE_OFF = "toe_off"
#: Foot order of every pair below.
FEET = ("left", "right")
#: Shortest time off the ground that ends a stance (s). The contact chatter of the registered bodies
#: lasts 1-3 physics steps (4-13 ms); a human swing lasts about 0.4 s, a hop's flight about 0.1 s.
MIN_SWING_SECONDS = 0.05
#: How many of the latest events ``FootContacts.events`` keeps: enough for any decision interval a
#: wrapper holds (a foot has at most one strike and one toe-off per 2 * MIN_SWING_SECONDS).
RECENT_EVENTS = 8


class FootEvent(NamedTuple):
    """One gait event.

    :param index: the event's number since the reset (0, 1, ...): a consumer that skips steps sees
        which events it already has
    :param step: physics step since the reset (1 is the first step's physics step, 0 the reset pose):
        for a heel strike the first contact, for a toe-off the last contact
    :param foot: 0 left, 1 right (``FEET``)
    :param kind: ``HEEL_STRIKE`` or ``TOE_OFF``
    :param x: world x of the foot's link at a heel strike (m); the toe-off's is not read (0.0)
    :param y: world y likewise (m)
    """

    index: int
    step: int
    foot: int
    kind: str
    x: float
    y: float


class FootContacts(NamedTuple):
    """The counts since the reset, in ``info["foot_contacts"]``; cumulative, so a wrapper that returns
    only the last step's info loses nothing but events older than the last ``RECENT_EVENTS``.

    :param physics_steps: physics steps since the reset
    :param contact_steps: physics steps with (left, right) foot pressing on the ground (normal force > 0)
    :param double_steps: physics steps with both feet pressing
    :param flight_steps: physics steps with neither foot pressing
    :param stance: (left, right) in a debounced stance phase now (True at a reset pose standing on it)
    :param events: the latest ``RECENT_EVENTS`` events, oldest first
    :param step_seconds: seconds per physics step (1 / physics_hz)
    :param min_swing_steps: the debounce, in physics steps
    :param sample_steps: physics steps per contact reading: 1 at the physics rate, ``frame_skip`` when
        the env reads them once per control step (``physics_rate_contacts=False``)
    """

    physics_steps: int
    contact_steps: tuple[int, int]
    double_steps: int
    flight_steps: int
    stance: tuple[bool, bool]
    events: tuple[FootEvent, ...]
    step_seconds: float
    min_swing_steps: int
    sample_steps: int


class FootContactCounter:
    """Counts both feet's ground contacts and gait events of one body, one call per physics step.

    :param client: the physics client that owns the body
    :param body_id: the body
    :param ground_id: the ground's body id
    :param feet: the link ids of the (left, right) feet (``Humanoid.left_foot``, ``.right_foot``)
    :param step_seconds: simulated seconds per physics step (1 / physics_hz)
    :param sample_steps: physics steps per :meth:`sample` call (1: the physics rate)
    :param min_swing_seconds: the debounce (``MIN_SWING_SECONDS``)
    """

    def __init__(
        self,
        client: BulletClient,
        body_id: int,
        ground_id: int,
        feet: tuple[int, int],
        step_seconds: float,
        sample_steps: int = 1,
        min_swing_seconds: float = MIN_SWING_SECONDS,
    ) -> None:
        if not step_seconds > 0:
            raise ValueError(f"step_seconds must be > 0, got {step_seconds!r}")
        if not min_swing_seconds > 0:
            raise ValueError(f"min_swing_seconds must be > 0, got {min_swing_seconds!r}")
        self.left_link, self.right_link = int(feet[0]), int(feet[1])
        self.step_seconds = float(step_seconds)
        self.sample_steps = int(sample_steps)
        self.min_swing_steps = max(1, round(min_swing_seconds / self.step_seconds))
        cid = client._client
        # Bound once: BulletClient builds a new partial on every attribute access (hot path).
        self._get_contacts = functools.partial(
            pybullet.getContactPoints, bodyA=body_id, bodyB=ground_id, physicsClientId=cid
        )
        self._get_link = functools.partial(pybullet.getLinkState, body_id, physicsClientId=cid)
        self.reset()

    def reset(self) -> None:
        """Start counting from the current pose (call it after the contacts of the reset pose are computed)."""
        self.step = 0
        self._left_steps = self._right_steps = self._double_steps = self._flight_steps = 0
        self._events: list[FootEvent] = []
        self._recent: tuple[FootEvent, ...] = ()
        left, right = self.pressing = self._pressing()
        # A foot that stands on the ground at the reset is in stance, with no heel strike seen.
        self._stance = [left, right]
        self._last_contact = [0 if left else -1, 0 if right else -1]

    def _pressing(self) -> tuple[bool, bool]:
        left = right = False
        for point in self._get_contacts():
            # Bullet also reports near-contacts with zero force: a foot touches only when pushed.
            if point[9] > 0.0:
                if point[3] == self.left_link:
                    left = True
                elif point[3] == self.right_link:
                    right = True
        return left, right

    def sample(self, env=None, k: int | None = None) -> None:
        """Count the contacts after a physics step (or after ``sample_steps`` of them, read once).

        :param env: unused (the substep hook's signature, so the env's loop calls this directly)
        :param k: unused likewise
        """
        steps = self.sample_steps
        self.step += steps
        # _pressing's loop, inlined: this runs after every physics step.
        left = right = False
        left_link, right_link = self.left_link, self.right_link
        for point in self._get_contacts():
            if point[9] > 0.0:  # a near-contact with zero force does not touch
                if point[3] == left_link:
                    left = True
                elif point[3] == right_link:
                    right = True
        #: (left, right) pressing after the last physics step: the env's state reads it instead of asking again.
        self.pressing = (left, right)
        if left:
            self._left_steps += steps
            if right:
                self._right_steps += steps
                self._double_steps += steps
        elif right:
            self._right_steps += steps
        else:
            self._flight_steps += steps
        # A foot whose stance state does not change costs one comparison (the hot path, every physics step).
        stance = self._stance
        if left:
            self._last_contact[0] = self.step
            if not stance[0]:
                self._update_foot(0, True)
        elif stance[0]:
            self._update_foot(0, False)
        if right:
            self._last_contact[1] = self.step
            if not stance[1]:
                self._update_foot(1, True)
        elif stance[1]:
            self._update_foot(1, False)

    def _update_foot(self, foot: int, pressing: bool) -> None:
        if pressing:
            if not self._stance[foot]:
                self._stance[foot] = True
                x, y, _ = self._get_link(self.left_link if foot == 0 else self.right_link)[0]
                self._add(FootEvent(len(self._events), self.step, foot, HEEL_STRIKE, x, y))
            self._last_contact[foot] = self.step
        elif self._stance[foot] and self.step - self._last_contact[foot] >= self.min_swing_steps:
            self._stance[foot] = False
            self._add(FootEvent(len(self._events), self._last_contact[foot], foot, TOE_OFF, 0.0, 0.0))

    def _add(self, event: FootEvent) -> None:
        self._events.append(event)
        self._recent = tuple(self._events[-RECENT_EVENTS:])

    @property
    def events(self) -> list[FootEvent]:
        """Every event since the reset (a copy)."""
        return list(self._events)

    def totals(self) -> FootContacts:
        """The counts since the reset, for ``info``."""
        return FootContacts(
            self.step,
            (self._left_steps, self._right_steps),
            self._double_steps,
            self._flight_steps,
            (self._stance[0], self._stance[1]),
            self._recent,
            self.step_seconds,
            self.min_swing_steps,
            self.sample_steps,
        )
