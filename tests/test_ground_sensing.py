"""BalancedGait senses the ground (issue 19 item 3): it never reads the simulator's friction, its law fires on a
slippery ground within the first step and not on the nominal one, and bad settings are refused by name."""

from __future__ import annotations

import ast
import pathlib

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait, BalancedGaitGains
from baselines import ground_sensing as gs
from baselines.balanced_gait import ICE_GAINS, SLIPPERY_GAINS, STATE_SIZE
from baselines.gait_state import GAIT_ROWS

HIDDEN = ("ground_friction", "foot_friction")


class NoGroundReadings(gym.Wrapper):
    """What a robot can read: reading the simulator's friction through this wrapper raises."""

    @property
    def ground_friction(self):
        raise RuntimeError("ground_friction is the simulator's: no robot reads it")

    @property
    def foot_friction(self):
        raise RuntimeError("foot_friction is the simulator's: no robot reads it")


def _run(env_kwargs: dict, seconds: float, **gait_kwargs) -> tuple[np.ndarray, list[np.ndarray]]:
    env = NoGroundReadings(gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs(), **env_kwargs))
    gait = BalancedGait(env, **gait_kwargs)
    obs, _ = env.reset(seed=0)
    state, start, actions = None, np.array([True]), []
    for _ in range(round(seconds / gait.dt)):
        action, state = gait.predict(obs, state, episode_start=start)
        start = np.array([False])
        actions.append(action)
        obs, _, terminated, _, _ = env.step(action)
        assert not terminated
    env.close()
    return state, actions


def test_it_builds_and_acts_where_the_friction_cannot_be_read():
    with pytest.raises(RuntimeError, match="no robot"):
        NoGroundReadings(gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())).get_wrapper_attr("ground_friction")
    state, actions = _run({}, 0.2)
    assert state.shape == (1, STATE_SIZE) and len(actions) == 12
    # Told gains act the same behind the wrapper (gains given: no law, the law's rows stay zero).
    told_state, _ = _run({}, 0.2, gains=SLIPPERY_GAINS)
    assert not told_state[0, GAIT_ROWS:].any()


def test_its_source_reads_no_friction_of_the_simulator():
    """No string constant naming the friction and no attribute read of it in BalancedGait or its law."""
    for module in ("balanced_gait.py", "ground_sensing.py"):
        tree = ast.parse((pathlib.Path(gs.__file__).parent / module).read_text())
        for node in ast.walk(tree):
            assert not (isinstance(node, ast.Constant) and node.value in HIDDEN), (module, node.lineno)
            assert not (isinstance(node, ast.Attribute) and node.attr in HIDDEN), (module, node.lineno)


def test_the_law_fires_in_the_first_step_on_ice_and_not_on_the_nominal_ground():
    slip_state, _ = _run({"friction_schedule": [[0.0, 0.1]]}, 1.0)
    rows = slip_state[0, GAIT_ROWS:]
    assert rows[gs.MODE] == 1.0 and rows[gs.FIRES] == 1.0
    assert slip_state[0, 0] < 0.5  # it restarted the gait from standing (the first step ends about 0.58 s in)
    grip_state, grip_actions = _run({}, 1.0)
    assert not grip_state[0, GAIT_ROWS:].any()
    _, told_actions = _run({}, 1.0, gains=BalancedGaitGains())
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
