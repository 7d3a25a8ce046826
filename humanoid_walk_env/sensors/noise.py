"""Gaussian noise and a constant bias per observation channel, as a robot's sensors give them.

The simulator's observation is exact; a robot's is not. An IMU's attitude filter is off by a fraction of a degree,
its gyro adds white noise to the rates, a base-velocity estimate is off by centimetres per second, encoders are
quantised. ``sensor_noise`` gives a standard deviation and ``sensor_bias`` a constant offset per channel, both in
physical units (m, rad, m/s, rad/s; joint positions in rad and joint velocities in rad/s, converted here to the
observation's normalised units). A channel is an observation name (``torso_vy``) or a group of them
(:data:`CHANNEL_GROUPS`: ``torso_velocity`` is ``torso_vx``, ``torso_vy``, ``torso_vz``).

The noise is drawn from its own generator, seeded from the env's ``np_random`` at each reset (after the start
pose's noise, so a seed gives the same start with or without sensor noise): an episode replays bit for bit from
its seed, and a pickled or deep-copied env goes on with the same draws. The env's own state, its reward and its
``info`` stay exact: only what the agent observes is changed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from humanoid_walk_env.checks import is_number
from humanoid_walk_env.suggest import did_you_mean

#: Channel groups by the observation names they cover (``*`` ends: every joint's).
CHANNEL_GROUPS: dict[str, tuple[str, ...]] = {
    "torso_angles": ("torso_roll", "torso_pitch", "torso_yaw"),
    "torso_velocity": ("torso_vx", "torso_vy", "torso_vz"),
    "torso_rates": ("torso_wx", "torso_wy", "torso_wz"),
    "joint_positions": ("*_pos",),
    "joint_velocities": ("*_vel",),
    "head": ("head_forward", "head_lateral"),
}

#: ``sensor_noise="imu"``: standard deviations of a small legged robot's sensors (physical units). Attitude from an
#: IMU's filter 0.01 rad (0.6 deg); rates 0.01 rad/s (a MEMS gyro's white noise over a 30 Hz band is below 0.005);
#: base velocity 0.05 m/s (an estimate from leg kinematics and the IMU, the low end of the 0.05-0.1 m/s that
#: estimators reach); height 0.01 m; joint angles 0.002 rad (a 12-bit encoder's step is 0.0015 rad); joint speeds
#: 0.05 rad/s (such angles differenced at 60 Hz and filtered); the head's offset 0.005 m. Foot contacts: none.
IMU_NOISE: dict[str, float] = {
    "torso_z": 0.01,
    "torso_angles": 0.01,
    "torso_velocity": 0.05,
    "torso_rates": 0.01,
    "joint_positions": 0.002,
    "joint_velocities": 0.05,
    "head": 0.005,
}
NOISE_PRESETS: dict[str, dict[str, float]] = {"imu": IMU_NOISE}


def noise_seed(np_random: np.random.Generator) -> int:
    """The seed of an episode's noise generator, drawn from the env's ``np_random`` at its reset."""
    return int(np_random.integers(0, 2**63 - 1))


def _channels(option: str, key: Any, names: Sequence[str]) -> list[int]:
    """The observation indices a channel key covers."""
    if not isinstance(key, str):
        raise ValueError(f"{option}: a channel must be an observation name or a group name, got {key!r}")
    if key in CHANNEL_GROUPS:
        out = []
        for member in CHANNEL_GROUPS[key]:
            if member.startswith("*"):
                out += [i for i, n in enumerate(names) if n.endswith(member[1:])]
            elif member in names:
                out.append(names.index(member))
        return out
    if key in names:
        return [list(names).index(key)]
    allowed = list(CHANNEL_GROUPS) + list(names)
    raise ValueError(
        f"{option}: unknown channel {key!r}{did_you_mean(key, allowed)} (allowed: the groups "
        f"{', '.join(CHANNEL_GROUPS)}, or an observation name such as torso_vy)"
    )


def _per_channel(option: str, value: Any, names: Sequence[str], nonnegative: bool) -> np.ndarray:
    """A mapping channel -> number as one value per observation index (physical units)."""
    out = np.zeros(len(names))
    if value is None:
        return out
    if isinstance(value, str):
        if value not in NOISE_PRESETS or not nonnegative:
            presets = f" or one of {sorted(NOISE_PRESETS)}" if nonnegative else ""
            raise ValueError(f"{option} must be a mapping channel -> number{presets}, got {value!r}")
        value = NOISE_PRESETS[value]
    if not isinstance(value, Mapping):
        raise ValueError(f"{option} must be a mapping channel -> number (e.g. {{'torso_vy': 0.05}}), got {value!r}")
    given = np.zeros(len(names), dtype=bool)
    for key, number in value.items():
        idx = _channels(option, key, names)
        if not (is_number(number) and math.isfinite(number)) or (nonnegative and number < 0):
            kind = "a finite number >= 0" if nonnegative else "a finite number"
            raise ValueError(f"{option}[{key!r}] must be {kind}, got {number!r}")
        if given[idx].any():
            raise ValueError(f"{option}: {key!r} names a channel given twice (by its name and its group)")
        given[idx] = True
        out[idx] = float(number)
    return out


class SensorNoise:
    """Per-channel noise and bias for an observation of the given names: one of the env's observation hooks
    (``reset(env)`` at every reset, ``observe(obs)`` on every observation the agent gets).

    :param noise: channel -> standard deviation in physical units, or ``"imu"`` (:data:`IMU_NOISE`); None: none
    :param bias: channel -> constant offset in physical units; None: none
    :param names: the observation's names, in order
    :param units: per observation index, the observation's units per physical unit (joint positions
        ``1 / half range``, joint velocities ``JOINT_VELOCITY_SCALE``, others 1)
    :raises ValueError: a bad mapping, an unknown channel (with the nearest name) or a bad number, naming
        ``sensor_noise`` or ``sensor_bias``
    """

    def __init__(self, noise: Any, bias: Any, names: Sequence[str], units: np.ndarray) -> None:
        units = np.asarray(units, dtype=np.float64)
        self.std = _per_channel("sensor_noise", noise, names, nonnegative=True) * units
        self.bias = _per_channel("sensor_bias", bias, names, nonnegative=False) * units
        self._noisy = np.flatnonzero(self.std)
        self._std = self.std[self._noisy]
        self._rng: np.random.Generator | None = None

    def reset(self, env: Any) -> None:
        """A new episode: seed its noise from ``env.np_random`` (after the start pose's draws)."""
        self._rng = np.random.default_rng(noise_seed(env.np_random))

    def observe(self, obs: np.ndarray) -> np.ndarray:
        """The observation as the sensors give it (the env's hook call).

        :raises RuntimeError: before the first reset
        """
        if self._rng is None:
            raise RuntimeError("SensorNoise.observe before reset(env): the episode's noise is seeded at the reset")
        return self.apply(obs, self._rng)

    @property
    def active(self) -> bool:
        """Whether it changes anything (False: the defaults, and the env skips it)."""
        return bool(self._noisy.size or self.bias.any())

    def apply(self, obs: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The observation as the sensors give it (a new float32 array; ``obs`` is left as it is).

        :param obs: the exact observation
        :param rng: the episode's noise generator (one normal drawn per noisy channel)
        """
        out = obs.astype(np.float64) + self.bias
        if self._noisy.size:
            out[self._noisy] += self._std * rng.standard_normal(self._noisy.size)
        return out.astype(np.float32)
