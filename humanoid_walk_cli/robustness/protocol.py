"""The robustness protocol: which perturbed episodes every agent runs (issue 19, ``docs/robustness.md``).

Per reset seed: one unperturbed episode (the *nominal* run), then
- **pushes**: 4 directions x impulses (N*s) applied over ``push_seconds`` at the whole body's centre of mass,
  at several phases of the gait: phase p of the stride that begins at the first left heel strike after
  ``push_after_s`` in the nominal run of the same seed (the episode is deterministic, so until the push the
  perturbed run is the nominal one); an agent without two such strikes is pushed at ``push_after_s + p`` s.
  A push is survived when the body has not fallen ``recovery_s`` after the push ends;
- **friction**: the ground's friction from the first physics step (``friction_schedule [[0, f]]``: the env's
  ``ground_friction`` still says the nominal value, so nothing that reads it is told);
- **slopes**: the ground tilted (degrees, positive: walking uphill);
- **ice**: the friction drops to ``ice_friction`` at ``ice_on_s`` and comes back at ``ice_off_s``, unannounced;
- **sensors** (none unless asked for: ``sensors``): the level nominal ground seen through a robot's sensors and
  driven through its latency, :data:`SENSOR_CONDITIONS` (the env's ``sensor_noise``, ``sensor_bias`` and
  ``control_delay``; ``humanoid_walk_env/sensors/``).
Friction, slope, ice and sensor episodes last the whole episode (``episode_s``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import Any

from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_env.seeds import held_out_seeds

#: Direction name -> unit vector (world frame; +x is forward, +y left).
DIRECTIONS: dict[str, tuple[float, float]] = {
    "forward": (1.0, 0.0),
    "backward": (-1.0, 0.0),
    "left": (0.0, 1.0),
    "right": (0.0, -1.0),
}


#: Sensor conditions by name: the env's sensor options (physical units; ``sensor_noise="imu"`` is
#: ``humanoid_walk_env.sensors.IMU_NOISE``: base velocity 0.05 m/s, rates 0.01 rad/s, encoders 0.002 rad, ...).
SENSOR_CONDITIONS: dict[str, dict[str, Any]] = {
    "imu": {"sensor_noise": "imu"},
    "imu_delay1": {"sensor_noise": "imu", "control_delay": 1},
    "delay1": {"control_delay": 1},
    "delay2": {"control_delay": 2},
    "velocity_noise_0.1": {"sensor_noise": {"torso_velocity": 0.1}},
    "vy_bias_0.05": {"sensor_bias": {"torso_vy": 0.05}},
}


@dataclass(frozen=True)
class Protocol:
    """Every setting of the protocol (seconds, N*s, degrees).

    :param seeds: reset seeds (one nominal episode each, and every perturbation on each)
    :param directions: push directions (names of ``DIRECTIONS``)
    :param impulses: push impulses, N*s
    :param push_seconds: how long each push lasts
    :param phases: gait phases in [0, 1) to push at
    :param push_after_s: pushes come in the first stride after this time (steady walking)
    :param recovery_s: a push is survived if the body is up this long after it ends
    :param frictions: ground frictions from the start, unannounced
    :param slopes: ground slopes, degrees (0 is the nominal run, not repeated)
    :param ice_friction: the ice's friction (None: no ice episode)
    :param ice_on_s: when the ice begins
    :param ice_off_s: when it ends
    :param episode_s: length of the nominal, friction, slope and ice episodes (the registered 16.7 s)
    :param sensors: names of :data:`SENSOR_CONDITIONS` to run on the nominal ground (none by default)
    """

    seeds: tuple[int, ...] = tuple(held_out_seeds(5))
    directions: tuple[str, ...] = tuple(DIRECTIONS)
    impulses: tuple[float, ...] = (10.0, 20.0, 40.0, 60.0)
    push_seconds: float = 0.2
    phases: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75)
    push_after_s: float = 5.0
    recovery_s: float = 5.0
    frictions: tuple[float, ...] = (1.0, 0.7, 0.5, 0.3, 0.2, 0.1, 0.05)
    slopes: tuple[float, ...] = (-8.0, -5.0, -3.0, 3.0, 5.0, 8.0)
    ice_friction: float | None = 0.1
    ice_on_s: float = 5.0
    ice_off_s: float = 10.0
    episode_s: float = 1000 / 60.0
    sensors: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        check_protocol(self)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (``robustness.json``)."""
        return asdict(self)




def check_protocol(p: Protocol) -> None:
    """:raises UsageError: a bad setting, naming it"""
    if not p.seeds or any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in p.seeds):
        raise UsageError(f"--seeds: give reset seeds >= 0, got {p.seeds!r}")
    for d in p.directions:
        if d not in DIRECTIONS:
            raise UsageError(f"--directions: unknown direction {d!r}; allowed: {', '.join(DIRECTIONS)}")
    _numbers("--impulses", p.impulses, low=0.0, strict=True)
    _numbers("--phases", p.phases, low=0.0)
    if any(v >= 1.0 for v in p.phases):
        raise UsageError(f"--phases: gait phases must be in [0, 1), got {p.phases!r}")
    _numbers("--frictions", p.frictions, low=0.0)
    _numbers("--slopes", p.slopes, low=-30.0)
    if any(abs(v) > 30.0 for v in p.slopes):
        raise UsageError(f"--slopes: slopes must be within [-30, 30] degrees, got {p.slopes!r}")
    for name in ("push_seconds", "episode_s"):
        _numbers(f"protocol {name}", (getattr(p, name),), low=0.0, strict=True)
    for name in ("push_after_s", "recovery_s", "ice_on_s"):
        _numbers(f"protocol {name}", (getattr(p, name),), low=0.0)
    for name in p.sensors:
        if name not in SENSOR_CONDITIONS:
            raise UsageError(f"--sensors: unknown condition {name!r}; allowed: {', '.join(SENSOR_CONDITIONS)}")
    if p.ice_friction is not None:
        _numbers("--ice-friction", (p.ice_friction,), low=0.0)
        if not p.ice_on_s < p.ice_off_s:
            raise UsageError(f"protocol: the ice must end after it begins, got {p.ice_on_s} .. {p.ice_off_s} s")


def _numbers(name: str, values: Sequence[Any], low: float, strict: bool = False) -> None:
    for v in values:
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        if not ok or v < low or (strict and v == low):
            bound = f"> {low:g}" if strict else f">= {low:g}"
            raise UsageError(f"{name}: values must be finite numbers {bound}, got {v!r}")


#: The full protocol: the first 5 held-out reset seeds (``humanoid_walk_env.seeds``: no search, tuning or
#: model selection uses them; compare variants while developing on other ``--seeds``), 4 x 4 x 4 pushes each.
FULL = Protocol()
#: A shorter run: 2 held-out seeds, 2 phases, the impulses of the goals and the extreme grounds.
QUICK = Protocol(
    seeds=tuple(held_out_seeds(2)), impulses=(20.0, 40.0, 60.0), phases=(0.0, 0.5), frictions=(0.3, 0.1, 0.05),
    slopes=(-8.0, -5.0, 5.0, 8.0),
)  # fmt: skip
#: For tests: one seed, one push, one of each ground, short episodes.
TINY = Protocol(
    seeds=(0,), directions=("left",), impulses=(20.0,), phases=(0.0,), push_after_s=1.0, recovery_s=0.5,
    frictions=(0.1,), slopes=(5.0,), ice_on_s=0.5, ice_off_s=1.0, episode_s=2.0,
)  # fmt: skip
PRESETS = {"full": FULL, "quick": QUICK, "tiny": TINY}


def with_overrides(base: Protocol, **changes: Any) -> Protocol:
    """``base`` with the given settings replaced (None values are left as they are).

    :param base: a preset
    :param changes: settings of :class:`Protocol`
    """
    given = {k: (tuple(v) if isinstance(v, list) else v) for k, v in changes.items() if v is not None}
    return replace(base, **given)


@dataclass(frozen=True)
class Trial:
    """One perturbed episode.

    :param test: ``"nominal"``, ``"push"``, ``"friction"``, ``"slope"`` or ``"ice"``
    :param seed: the reset seed
    :param env_kwargs: the perturbation's env options
    :param seconds: simulated seconds to run at most
    :param direction: the push's direction ("" otherwise)
    :param impulse: the push's impulse, N*s (0 otherwise)
    :param phase: the gait phase it was aimed at (NaN otherwise)
    :param push_time: when the push begins, s (NaN otherwise)
    :param phase_by_time: the push time comes from ``push_after_s + phase`` (no strides in the nominal run)
    :param friction: the ground's friction (the ice's for an ice episode)
    :param slope: degrees
    :param sensors: the sensor condition's name (:data:`SENSOR_CONDITIONS`; "" otherwise)
    """

    test: str
    seed: int
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    seconds: float = 1000 / 60.0
    direction: str = ""
    impulse: float = 0.0
    phase: float = math.nan
    push_time: float = math.nan
    phase_by_time: bool = False
    friction: float = math.nan
    slope: float = 0.0
    sensors: str = ""


def nominal_trial(p: Protocol, seed: int) -> Trial:
    return Trial("nominal", seed, {}, p.episode_s)


def ground_trials(p: Protocol, seed: int, nominal_friction: float) -> list[Trial]:
    """The friction, slope and ice episodes of one seed.

    :param p: the protocol
    :param seed: the reset seed
    :param nominal_friction: the env's own ground friction, which the ground gets back after the ice
    """
    out = [Trial("friction", seed, {"friction_schedule": [[0.0, f]]}, p.episode_s, friction=f) for f in p.frictions]
    out += [Trial("slope", seed, {"ground_slope": s}, p.episode_s, slope=s) for s in p.slopes if s != 0.0]
    if p.ice_friction is not None:
        ice = {"friction_schedule": [[p.ice_on_s, p.ice_friction], [p.ice_off_s, nominal_friction]]}
        out.append(Trial("ice", seed, ice, p.episode_s, friction=p.ice_friction))
    out += [Trial("sensors", seed, dict(SENSOR_CONDITIONS[s]), p.episode_s, sensors=s) for s in p.sensors]
    return out


def push_times(p: Protocol, left_strikes: Sequence[float]) -> tuple[list[float], bool]:
    """The push start time of each phase, from the nominal run's left heel strikes (s).

    :param p: the protocol
    :param left_strikes: times of the left foot's heel strikes in the nominal run
    :return: one time per phase, and whether they fell back to ``push_after_s + phase`` (no stride found)
    """
    after = [t for t in left_strikes if t >= p.push_after_s]
    if len(after) >= 2:
        start, stride = after[0], after[1] - after[0]
        return [start + phase * stride for phase in p.phases], False
    return [p.push_after_s + phase for phase in p.phases], True


def push_trials(p: Protocol, seed: int, left_strikes: Sequence[float]) -> list[Trial]:
    """The push episodes of one seed, aimed at the gait phases of its nominal run."""
    times, by_time = push_times(p, left_strikes)
    out = []
    for direction in p.directions:
        ux, uy = DIRECTIONS[direction]
        for impulse in p.impulses:
            force = impulse / p.push_seconds
            for phase, t in zip(p.phases, times):
                push = [[round(t, 6), force * ux, force * uy, 0.0, p.push_seconds]]
                seconds = min(p.episode_s, t + p.push_seconds + p.recovery_s)
                out.append(
                    Trial("push", seed, {"pushes": push}, seconds, direction, impulse, phase, t, by_time)
                )
    return out
