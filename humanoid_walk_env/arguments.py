"""The env constructor's arguments: the groups, the flat keywords of v0/v1 that map into them, and the checks.

``HumanoidWalkEnv`` takes a few grouped arguments (``task``, ``arena``, ``physics``, ``servos``, ``assist``) and
still accepts every flat keyword it took before the groups existed (``ground_friction=0.1``, ``pd_kp=...``,
``fall_penalty=...``), so ``gymnasium.make(id, **kwargs)`` and ``--env-kwargs`` keep working. Where a group's
mapping and a flat keyword set the same value, the mapping wins: the flat keywords also carry an id's registered
settings (a Slippery id's ``ground_friction``), which a group passed to ``gymnasium.make`` overrides. Each bad
argument raises ValueError naming it and what is allowed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from humanoid_walk_env.actuators import CONTROL_MODES
from humanoid_walk_env.arenas import Arena
from humanoid_walk_env.body import MODELS
from humanoid_walk_env.checks import check_int, check_number
from humanoid_walk_env.suggest import did_you_mean
from humanoid_walk_env.tasks import TASKS

RENDER_MODES = ("human", "rgb_array")

#: The ``physics`` group's keys and defaults.
PHYSICS_DEFAULTS: dict[str, Any] = {
    "frame_skip": 4, "physics_hz": 240.0, "physics_rate_contacts": True, "physics_rate_power": False,
    "foot_friction": 1.0,
}  # fmt: skip
#: The ``servos`` group (``control="pd"``): stiffness and damping (None: ``pd_servos.DEFAULT_KP``, kp / 10).
SERVO_DEFAULTS: dict[str, Any] = {"kp": None, "kd": None}
#: The ``assist`` group (the torso's balance aid, when on): roll/pitch and yaw stiffness and damping.
ASSIST_DEFAULTS: dict[str, float] = {"kp": 1500.0, "kd": 150.0, "kp_yaw": 300.0, "kd_yaw": 30.0}

#: The ``sensors`` group (``sensors/``): noise and bias on the observation, a control delay; none by default.
SENSOR_DEFAULTS: dict[str, Any] = {"noise": None, "bias": None, "delay": 0}

_TASK_OPTIONS = tuple(dict.fromkeys(o for cls in TASKS.values() for o in cls.options))
#: Flat keyword -> (group, key in that group).
FLAT_KEYWORDS: dict[str, tuple[str, str]] = {
    **{k: ("physics", k) for k in PHYSICS_DEFAULTS},
    "pd_kp": ("servos", "kp"),
    "pd_kd": ("servos", "kd"),
    "balance_assist": ("assist", "on"),
    "assist_kp": ("assist", "kp"),
    "assist_kd": ("assist", "kd"),
    "assist_kp_yaw": ("assist", "kp_yaw"),
    "assist_kd_yaw": ("assist", "kd_yaw"),
    **{k: ("arena", k) for k in Arena.options},
    **{k: ("task", k) for k in _TASK_OPTIONS},
    "sensor_noise": ("sensors", "noise"),
    "sensor_bias": ("sensors", "bias"),
    "control_delay": ("sensors", "delay"),
    "width": ("render_size", "width"),
    "height": ("render_size", "height"),
}

#: The constructor's own parameters (the groups and the few ungrouped ones).
GROUPED_ARGUMENTS = (
    "model", "control", "task", "arena", "physics", "servos", "assist", "reset_noise_scale", "render_mode",
    "render_size", "substep_hooks", "sensors",
)  # fmt: skip
#: Every keyword ``HumanoidWalkEnv`` takes: its parameters, then the flat keywords.
ARGUMENT_NAMES = GROUPED_ARGUMENTS + tuple(FLAT_KEYWORDS)


def split_flat(flat: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """The flat keywords, sorted into their groups.

    :raises ValueError: a keyword the env does not take, listing those it does
    """
    groups: dict[str, dict[str, Any]] = {}
    for name, value in flat.items():
        if name not in FLAT_KEYWORDS:
            raise ValueError(
                f"HumanoidWalkEnv got an unknown argument {name!r}{did_you_mean(name, ARGUMENT_NAMES)} (it takes "
                f"{', '.join(GROUPED_ARGUMENTS)} and the flat keywords {', '.join(FLAT_KEYWORDS)})"
            )
        group, key = FLAT_KEYWORDS[name]
        groups.setdefault(group, {})[key] = value
    return groups


def merged(name: str, value: Any, flat: Mapping[str, Any], defaults: Mapping[str, Any]) -> dict[str, Any]:
    """A group's settings: its defaults, updated by the flat keywords, then by the group's mapping ``value``.

    :raises ValueError: not a mapping, or an unknown key
    """
    if value is None:
        value = {}
    if not isinstance(value, Mapping):
        raise ValueError(f"{name} must be a mapping of {sorted(defaults)} or None, got {value!r}")
    unknown = sorted(set(value) - set(defaults))
    if unknown:
        raise ValueError(f"{name}: unknown key(s) {unknown}; allowed: {sorted(defaults)}")
    return {**defaults, **flat, **value}


def assist_settings(value: Any, flat: Mapping[str, Any]) -> dict[str, float] | None:
    """The aid's gains, or None when it is off.

    :param value: None or False (off, unless ``balance_assist=True``), True (the default gains) or a mapping of
        gains (on)
    :param flat: ``{"on": balance_assist, "kp": assist_kp, ...}`` as given
    """
    on = bool(flat.get("on", False))
    gains = {k: v for k, v in flat.items() if k != "on"}
    if value is True or value is False or value is None:
        return merged("assist", None, gains, ASSIST_DEFAULTS) if (on or value is True) else None
    return merged("assist", value, gains, ASSIST_DEFAULTS)


def render_size(value: Any, flat: Mapping[str, Any]) -> tuple[int, int]:
    """``(width, height)`` of rgb_array frames. :raises ValueError: naming ``render_size``/``width``/``height``"""
    try:
        width, height = value
    except (TypeError, ValueError):
        raise ValueError(f"render_size must be a pair (width, height), got {value!r}") from None
    width, height = flat.get("width", width), flat.get("height", height)
    return check_int("width", width, 1), check_int("height", height, 1)


def check_arguments(model, control, physics: Mapping[str, Any], reset_noise_scale, render_mode) -> None:
    """Raise ValueError naming the first bad constructor argument and what is allowed."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {sorted(MODELS)}, got {model!r}")
    if control not in CONTROL_MODES:
        raise ValueError(f"control must be one of {list(CONTROL_MODES)}, got {control!r}")
    check_number("foot_friction", physics["foot_friction"], 0.0)
    check_int("frame_skip", physics["frame_skip"], 1)
    check_number("physics_hz", physics["physics_hz"], 0.0, strict=True)
    check_number("reset_noise_scale", reset_noise_scale, 0.0)
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"render_mode must be None or one of {list(RENDER_MODES)}, got {render_mode!r}")


def check_hooks(substep_hooks) -> list:
    """The extra substep hooks as a list.

    :raises ValueError: not a sequence, or an entry with none of the hook methods
    """
    try:
        hooks = list(substep_hooks)
    except TypeError:
        raise ValueError(f"substep_hooks must be a sequence of hooks, got {substep_hooks!r}") from None
    for hook in hooks:
        if not any(callable(getattr(hook, m, None)) for m in ("reset", "before_substep", "after_substep")):
            raise ValueError(
                f"substep_hooks: {hook!r} has none of reset(env), before_substep(env, k), after_substep(env, k)"
            )
    return hooks
