"""Joint angles over the normalised gait cycle (0-100% of a stride from heel strike), per leg, as
biomechanics papers draw them: record them while an agent runs, then cut them at its heel strikes.

Signs follow the clinical convention, not the joints': hip and knee *flexion* and ankle *dorsiflexion*
are positive (the env's hip_y and knee are negative in flexion, its ankle_y positive toe-down).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from humanoid_walk_env.foot_contacts import FEET, HEEL_STRIKE, TOE_OFF

#: (panel, joint-name suffix, sign that turns the env's angle into the clinical one).
JOINTS = (("hip flexion", "hip_y", -1.0), ("knee flexion", "knee", -1.0), ("ankle dorsiflexion", "ankle_y", -1.0))
#: Samples of the normalised cycle, 0, 1, ..., 100 %.
CYCLE_POINTS = 101


@dataclass
class LegCycles:
    """One leg's strides, resampled on 0-100% of the cycle.

    :param angles: per panel of ``JOINTS``, an array (strides, CYCLE_POINTS) of degrees (missing joint: None)
    :param toe_off: per stride, the toe-off's percent of the cycle (the end of stance)
    """

    angles: dict[str, np.ndarray | None] = field(default_factory=dict)
    toe_off: list[float] = field(default_factory=list)

    @property
    def strides(self) -> int:
        return max((len(a) for a in self.angles.values() if a is not None), default=0)


class GaitCycleRecorder:
    """Collects joint angles and gait events of one env, one call per control step, episode by episode.

    :param joint_names: the env's joint names (``env.unwrapped.joint_names``), to find each leg's hip_y,
        knee and ankle_y by name (a body without ankles leaves that panel empty)
    """

    def __init__(self, joint_names: Sequence[str]) -> None:
        names = list(joint_names)
        self._columns: dict[tuple[int, str], int | None] = {}
        for foot, side in enumerate(FEET):
            for panel, suffix, _ in JOINTS:
                matches = [k for k, n in enumerate(names) if n.startswith(side) and n.endswith(suffix)]
                self._columns[(foot, panel)] = matches[0] if matches else None
        self._episodes: list[tuple[np.ndarray, np.ndarray, list[Any]]] = []
        self._steps: list[int] = []
        self._angles: list[np.ndarray] = []
        self._events: dict[int, Any] = {}

    def record(self, joint_positions: np.ndarray, info: Mapping[str, Any]) -> None:
        """Add a control step: the joint angles after it (radians) and its info (``foot_contacts``).

        :param joint_positions: ``env.unwrapped.joint_positions()``
        :param info: the step's info
        """
        contacts = info.get("foot_contacts")
        if contacts is None:
            return
        self._steps.append(int(contacts.physics_steps))
        self._angles.append(np.asarray(joint_positions, dtype=np.float64).copy())
        for event in contacts.events:
            self._events[event.index] = event

    def end_episode(self) -> None:
        """Close the episode (its strides do not run into the next one's)."""
        if self._steps:
            events = [self._events[k] for k in sorted(self._events)]
            self._episodes.append((np.array(self._steps), np.array(self._angles), events))
        self._steps, self._angles, self._events = [], [], {}

    def cycles(self) -> tuple[LegCycles, LegCycles]:
        """The (left, right) legs' strides so far, resampled on the normalised cycle."""
        self.end_episode()
        legs = (LegCycles(), LegCycles())
        grid = np.linspace(0.0, 1.0, CYCLE_POINTS)
        rows: dict[tuple[int, str], list[np.ndarray]] = {key: [] for key in self._columns}
        for steps, angles, events in self._episodes:
            for foot in (0, 1):
                strikes = [e.step for e in events if e.foot == foot and e.kind == HEEL_STRIKE]
                offs = [e.step for e in events if e.foot == foot and e.kind == TOE_OFF]
                for start, end in itertools.pairwise(strikes):
                    # Only strides whose both ends were sampled: the control steps span them.
                    if start < steps[0] or end > steps[-1]:
                        continue
                    t = (steps - start) / (end - start)
                    for (f, panel), column in self._columns.items():
                        if f == foot and column is not None:
                            sign = next(s for p, _, s in JOINTS if p == panel)
                            rows[(f, panel)].append(np.degrees(sign * np.interp(grid, t, angles[:, column])))
                    off = [o for o in offs if start <= o < end]
                    if off:
                        legs[foot].toe_off.append(100.0 * (off[0] - start) / (end - start))
        for (foot, panel), column in self._columns.items():
            legs[foot].angles[panel] = np.array(rows[(foot, panel)]) if column is not None else None
        return legs
