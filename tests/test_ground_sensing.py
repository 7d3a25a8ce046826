"""BalancedGait senses the ground (issue 19 item 3): it never reads the simulator's friction, its law fires on a
slippery ground within the first step and not on the nominal one, and bad settings are refused by name."""

from __future__ import annotations

import pathlib

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait, BalancedGaitGains
from baselines import ground_sensing as gs
from baselines.balanced_gait import ICE_GAINS, SLIPPERY_GAINS, STATE_SIZE
from baselines.gait_state import GAIT_ROWS

#: What tells the simulator's friction: the env's attributes, its arena (friction and its schedule) and the
#: arena's hooks in the world. Read while the controller is built or acts, each raises.
FRICTION = ("ground_friction", "foot_friction", "arena", "_world")
#: ... and, while it acts, the simulator itself (a controller could ask PyBullet for the ground's dynamics).
SIMULATOR = ("body", "_sim")


class SimulatorRead(RuntimeError):
    """The controller read what no robot can read."""


class _Trap:
    """An attribute of the env that raises while the trap is armed for it, and behaves normally otherwise (the env
    itself reads its arena and world when it steps)."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        if self.name in obj.__dict__.get("_armed", ()):
            raise SimulatorRead(f"the controller read env.{self.name}: the simulator's, no robot reads it")
        try:
            return obj.__dict__["_trapped_" + self.name]
        except KeyError:
            raise AttributeError(self.name) from None

    def __set__(self, obj, value) -> None:
        obj.__dict__["_trapped_" + self.name] = value


def _trapped_env(**env_kwargs) -> gym.Env:
    """HumanoidWalk-v1 whose friction (and simulator) attributes raise when read while armed."""
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs(), **env_kwargs)
    base = env.unwrapped
    names = (*FRICTION, *SIMULATOR)
    kept = {n: base.__dict__.pop(n) for n in names if n in base.__dict__}
    base.__class__ = type("Trapped" + type(base).__name__, (type(base),), {n: _Trap(n) for n in names})
    for name, value in kept.items():
        setattr(base, name, value)
    return env


class _Armed:
    """Arms the env's traps for these names while the controller runs."""

    def __init__(self, env: gym.Env, names) -> None:
        self.base, self.names = env.unwrapped, tuple(names)

    def __enter__(self):
        self.base.__dict__["_armed"] = self.names

    def __exit__(self, *exc):
        self.base.__dict__["_armed"] = ()


def _run(env_kwargs: dict, seconds: float, **gait_kwargs) -> tuple[np.ndarray, list[np.ndarray]]:
    env = _trapped_env(**env_kwargs)
    with _Armed(env, FRICTION):
        gait = BalancedGait(env, **gait_kwargs)
    obs, _ = env.reset(seed=0)
    state, start, actions = None, np.array([True]), []
    for _ in range(round(seconds / gait.dt)):
        with _Armed(env, (*FRICTION, *SIMULATOR)):
            action, state = gait.predict(obs, state, episode_start=start)
        start = np.array([False])
        actions.append(action)
        obs, _, terminated, _, _ = env.step(action)
        assert not terminated
    env.close()
    return state, actions


def test_the_trap_catches_a_friction_read_and_leaves_the_env_working():
    env = _trapped_env(friction_schedule=[[0.0, 0.1]])
    with _Armed(env, FRICTION), pytest.raises(SimulatorRead, match="ground_friction"):
        _ = env.get_wrapper_attr("ground_friction")
    with _Armed(env, FRICTION), pytest.raises(SimulatorRead, match="arena"):
        _ = env.unwrapped.arena.ground_friction
    with _Armed(env, SIMULATOR), pytest.raises(SimulatorRead, match="_sim"):
        _ = env.unwrapped._sim

    class Peeking(BalancedGait):
        """A controller that is told the ground: what the trap is for."""

        def predict(self, observation, state=None, episode_start=None, deterministic=True):
            _ = self.env_friction()
            return super().predict(observation, state, episode_start, deterministic)

    peeking = Peeking(env)
    peeking.env_friction = lambda: env.unwrapped.ground_friction
    obs, _ = env.reset(seed=0)
    with _Armed(env, (*FRICTION, *SIMULATOR)), pytest.raises(SimulatorRead):
        peeking.predict(obs)
    assert env.unwrapped.ground_friction == 1.0  # disarmed, the env reads its own arena as before
    env.step(peeking.predict(obs)[0])
    env.close()


def test_it_builds_and_acts_where_the_friction_cannot_be_read():
    """Built and run with the env's friction, arena, world and simulator trapped: it senses, it is never told."""
    state, actions = _run({"friction_schedule": [[0.0, 0.1]]}, 1.0)
    assert state.shape == (1, STATE_SIZE) and len(actions) == 60
    assert state[0, GAIT_ROWS + gs.FIRES] == 1.0  # and it found the ice anyway
    # Told gains act the same behind the traps (sensing=False: no law, the law's rows stay zero).
    told_state, _ = _run({}, 0.2, gains=SLIPPERY_GAINS, sensing=False)
    assert not told_state[0, GAIT_ROWS:].any()


def test_the_law_fires_in_the_first_step_on_ice_and_not_on_the_nominal_ground():
    slip_state, _ = _run({"friction_schedule": [[0.0, 0.1]]}, 1.0)
    rows = slip_state[0, GAIT_ROWS:]
    assert rows[gs.MODE] == 1.0 and rows[gs.FIRES] == 1.0
    assert slip_state[0, 0] < 0.5  # it restarted the gait from standing (the first step ends about 0.58 s in)
    grip_state, grip_actions = _run({}, 1.0)
    assert not grip_state[0, GAIT_ROWS:].any()
    _, told_actions = _run({}, 1.0, gains=BalancedGaitGains(), sensing=False)
    assert np.array_equal(np.array(grip_actions), np.array(told_actions))  # never fired: the default actions


def test_a_slide_in_mid_walk_takes_the_ice_settings_without_a_restart():
    state, _ = _run({"friction_schedule": [[2.5, 0.1]]}, 3.0)  # ice from 2.5 s, walking at about 1 m/s
    rows = state[0, GAIT_ROWS:]
    assert rows[gs.MODE] == 2.0 and rows[gs.FIRES] == 1.0 and 0.0 < rows[gs.SINCE] < 0.5
    assert state[0, 0] == pytest.approx(3.0)  # no restart: the gait's clock runs on
    assert BalancedGait(gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())).gains_for(2.0) is ICE_GAINS


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"sensing": {"slip_speed": -1.0}}, "slip_speed"),
        ({"sensing": {"probe_window": float("nan")}}, "probe_window"),
        ({"sensing": {"slip_samples": 0}}, "slip_samples"),
        ({"sensing": {"slow_down": 0.0}}, "slow_down"),
        ({"sensing": {"restart": 1}}, "restart"),
        ({"sensing": {"bogus": 1.0}}, "sensing"),
        ({"sensing": "on"}, "sensing"),
        ({"gains": "icy"}, "gains"),
    ],
)
def test_bad_settings_raise_naming_the_argument(kwargs, name):
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    with pytest.raises(ValueError, match=name):
        BalancedGait(env, **kwargs)


def test_passing_the_default_gains_changes_nothing_sensing_is_its_own_argument():
    """On ice from the start the law fires and restarts the gait: ``gains=BalancedGaitGains()`` (or the name
    "default") is the default controller, sensing included; only ``sensing=False`` tells it the ground."""
    ice = {"friction_schedule": [[0.0, 0.1]]}
    state, default_actions = _run(ice, 1.0)
    assert state[0, GAIT_ROWS + gs.MODE] == 1.0
    for gains in (BalancedGaitGains(), "default"):
        _, actions = _run(ice, 1.0, gains=gains)
        np.testing.assert_array_equal(np.array(actions), np.array(default_actions))
    told_state, told_actions = _run(ice, 1.0, gains=BalancedGaitGains(), sensing=False)
    assert not told_state[0, GAIT_ROWS:].any() and not np.array_equal(np.array(told_actions), np.array(default_actions))


def test_the_mid_walk_test_is_on_the_soles_forward_speed_as_documented():
    """A sole sliding forward (along the heading) past ``slip_speed`` for ``slip_samples`` samples is a slip; one
    sliding backward as fast is not: the setting's doc says forward, and the comment its default (0.2 m/s)."""
    law = gs.GroundSensing()
    doc = gs.GroundSensing.__doc__.split(":param slip_speed:")[1].split(":param")[0]
    assert "forward" in doc and "backward" not in doc
    source = pathlib.Path(gs.__file__).read_text()
    assert law.slip_speed == 0.2 and "passes 0.2 m/s" in source and "passes 0.3 m/s" not in source

    def fired(sole_forward: float) -> bool:
        rows = np.zeros(gs.SENSE_ROWS)
        reading = gs.FootReading(0.0, 0.0, sole_forward, 0.0, 0.0, True)
        return any(gs.sense(law, rows, reading, 2.0, False, 0.1, 1 / 60) for _ in range(law.slip_samples))

    assert fired(law.slip_speed + 0.05) and not fired(-(law.slip_speed + 0.05)) and not fired(law.slip_speed - 0.05)
