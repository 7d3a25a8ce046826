"""BalancedGait on real PyBullet: it walks HumanoidWalk-v1 with no aid, in a plain loop and through SB3's
state convention; bad settings and commands raise naming themselves."""

from __future__ import annotations

import pathlib

import gymnasium as gym
import numpy as np
import pytest
import yaml
from stable_baselines3.common.env_util import make_vec_env

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait, BalancedGaitGains
from baselines.balanced_gait import STATE_SIZE


def walk_eight_seconds(seed: int, **gait_kwargs) -> dict:
    """BalancedGait on v1 with no aid for 480 control steps (8 s): the last info; a fall fails the test."""
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    assert not env.unwrapped.balance_assist
    gait = BalancedGait(env, **gait_kwargs)
    obs, info = env.reset(seed=seed)
    state, start = None, np.array([True])
    for _ in range(480):
        action, state = gait.predict(obs, state, episode_start=start)
        start = np.array([False])
        obs, _, terminated, truncated, info = env.step(action)
        assert not terminated, f"fell at ({info['x_position']:.2f}, {info['y_position']:.2f}) m"
    env.close()
    return info


def test_walks_five_metres_with_no_aid_on_v1():
    info = walk_eight_seconds(seed=0)
    assert info["x_position"] >= 5.0
    assert abs(info["y_position"]) < 1.0
    # Pinned: the default behaviour on v1 (heading 0, default gains and speed) must not change bit for bit;
    # learned walkers are trained over it.
    assert round(info["x_position"], 4) == 7.5155


def test_walks_at_a_heading_of_ninety_degrees():
    """At heading pi/2 the torso's roll and pitch errors are in the heading frame; damping them with the
    world-frame rates swapped roll and pitch damping, and it fell within 5-6.5 s (seeds 0, 1)."""
    info = walk_eight_seconds(seed=1, heading=np.pi / 2)
    assert info["y_position"] >= 5.0
    assert abs(info["x_position"]) < 1.5


def test_plain_loop_and_vec_env_batch_give_the_same_actions():
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    gait = BalancedGait(env)
    obs, _ = env.reset(seed=1)
    gait.reset()
    plain = []
    with pytest.warns(UserWarning, match="reset"):
        for _ in range(40):
            action, _ = gait.predict(obs)
            plain.append(action)
            obs, *_ = env.step(action)
    venv = make_vec_env("HumanoidWalk-v1", n_envs=2, env_kwargs=BalancedGait.env_kwargs(), seed=1)
    batch_gait = BalancedGait(venv)
    obs = venv.reset()
    state, start = None, np.ones(2, dtype=bool)
    batch = []
    for _ in range(40):
        actions, state = batch_gait.predict(obs, state, episode_start=start)
        assert actions.shape == (2, 34) and state.shape == (2, STATE_SIZE)
        batch.append(actions[0])
        start = np.zeros(2, dtype=bool)
        obs, *_ = venv.step(actions)
    assert np.all(np.isfinite(plain)) and np.all(np.abs(plain) <= 1.0)
    # make_vec_env seeds its first env with the same seed: the batch's first row is the plain loop, exactly.
    np.testing.assert_array_equal(np.array(batch), np.array(plain))
    env.close()
    venv.close()


def test_yaml_env_kwargs_are_the_controllers():
    path = pathlib.Path(__file__).parent.parent / "baselines" / "hyperparams" / "balanced_gait.yml"
    entries = yaml.safe_load(path.read_text())
    for env_id in ("HumanoidWalk-v1", "HumanoidWalkSlippery-v1"):
        assert entries[env_id]["env_kwargs"] == BalancedGait.env_kwargs()


def test_needs_pd_control_and_the_v1_body():
    with pytest.raises(ValueError, match="control='pd'"):
        BalancedGait(gym.make("HumanoidWalk-v1"))
    with pytest.raises(ValueError, match="humanoid17_v1"):
        BalancedGait(gym.make("HumanoidWalk-v0", control="pd"))


@pytest.mark.parametrize(
    "field, value",
    [("swing_seconds", 0.0), ("c_d", float("nan")), ("swing_comp", 2.0), ("kp", {"hip": -1.0}), ("lean", True)],
)
def test_bad_gains_raise_naming_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        BalancedGaitGains(**{field: value})


def test_commands_steer_it_and_bad_ones_raise():
    gait = BalancedGait(gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs()), target_speed=0.8)
    assert gait.target_speed == 0.8
    gait.set_command({"target_speed": 1.2, "heading": 0.1, "step_offset": -0.05})
    assert (gait.target_speed, gait.heading, gait.step_offset) == (1.2, 0.1, -0.05)
    for bad, name in (
        ({"target_speed": 0.0}, "target_speed"),
        ({"speed": 1.0}, "speed"),
        ({"step_offset": 1.0}, "step_offset"),
    ):
        with pytest.raises(ValueError, match=name):
            gait.set_command(bad)


def test_one_controller_serves_both_grounds_told_or_sensing():
    from baselines.balanced_gait import SLIPPERY_GAINS

    env = gym.make("HumanoidWalkSlippery-v1", **BalancedGait.env_kwargs(SLIPPERY_GAINS))
    told = BalancedGait(env, gains="slippery", sensing=False)
    assert told.gains is SLIPPERY_GAINS and told.target_speed == SLIPPERY_GAINS.default_speed and told.sensing is None
    sensing = BalancedGait(env)  # not told: the defaults until it senses the slip (tests/test_ground_sensing.py)
    assert sensing.gains == BalancedGaitGains() and sensing.slip_gains is SLIPPERY_GAINS and sensing.sensing
    assert BalancedGaitGains.for_friction(0.1) is SLIPPERY_GAINS  # the helper for a user who knows the ground
    with pytest.warns(UserWarning, match="servo gains"):
        BalancedGait(gym.make("HumanoidWalk-v1", control="pd"))  # the env's default servos, not the tuned ones


class _Untouched(BalancedGait):
    """A BalancedGait whose settings may not change once built: ``predict`` must pass them, not swap them."""

    def __setattr__(self, name, value):
        if getattr(self, "_built", False) and name != "_own_state":
            raise AssertionError(f"predict wrote BalancedGait.{name}")
        super().__setattr__(name, value)


def _episode_actions(gait, env, seed: int, steps: int) -> list[np.ndarray]:
    obs, _ = env.reset(seed=seed)
    state, start, out = None, np.array([True]), []
    for _ in range(steps):
        action, state = gait.predict(obs, state, episode_start=start)
        start = np.array([False])
        out.append(action)
        obs, *_ = env.step(action)
    return out


def test_one_controller_serves_two_envs_at_once_and_never_swaps_its_settings():
    """One env slips on ice from the start (the law takes the slip settings and a slower speed), the other walks
    on the nominal ground: stepped interleaved through one controller, each gets the actions it gets alone, and
    ``predict`` writes none of the controller's attributes (the settings of the moment are passed, not swapped)."""
    kwargs = BalancedGait.env_kwargs()
    ice = gym.make("HumanoidWalk-v1", **kwargs, friction_schedule=[[0.0, 0.1]])
    grip = gym.make("HumanoidWalk-v1", **kwargs)
    alone = {"ice": _episode_actions(BalancedGait(ice), ice, 0, 90),
             "grip": _episode_actions(BalancedGait(grip), grip, 0, 90)}  # fmt: skip
    gait = _Untouched(ice)
    gait._built = True
    obs = {"ice": ice.reset(seed=0)[0], "grip": grip.reset(seed=0)[0]}
    state = {"ice": None, "grip": None}
    together = {"ice": [], "grip": []}
    for i in range(90):
        for name, env in (("ice", ice), ("grip", grip)):
            action, state[name] = gait.predict(obs[name], state[name], episode_start=np.array([i == 0]))
            together[name].append(action)
            obs[name] = env.step(action)[0]
    assert state["ice"][0, 5] == 1.0 and state["grip"][0, 5] == 0.0  # the law's mode: one slipped, one did not
    for name in alone:
        np.testing.assert_array_equal(np.array(together[name]), np.array(alone[name]))
    ice.close()
    grip.close()


def test_state_row_2_counts_seconds_since_the_legs_swapped_not_in_the_swing_state():
    """Row 2 runs on through the swing's change from lifting (row 3: 0) to reaching (1) and restarts only when
    the legs swap (row 1 changes); the docs say so."""
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    gait = BalancedGait(env)
    assert "seconds since the legs last swapped" in " ".join(BalancedGait.__doc__.split())
    obs, _ = env.reset(seed=0)
    state, start, rows = None, np.array([True]), []
    for _ in range(120):
        action, state = gait.predict(obs, state, episode_start=start)
        start = np.array([False])
        rows.append(state[0, :4].copy())
        obs, *_ = env.step(action)
    rows = np.array(rows)
    walking = rows[:, 0] > 0.55  # after standing and the weight shift
    lifted = np.flatnonzero(walking[1:] & (rows[1:, 3] == 1.0) & (rows[:-1, 3] == 0.0)) + 1
    assert len(lifted) >= 2
    for i in lifted:  # the swing state changed, the stance did not: the clock ran on
        assert rows[i, 1] == rows[i - 1, 1] and rows[i, 2] == pytest.approx(rows[i - 1, 2] + gait.dt)
    swaps = np.flatnonzero(walking[1:] & (rows[1:, 1] != rows[:-1, 1])) + 1
    assert len(swaps) >= 2 and np.all(rows[swaps, 2] == 0.0)
    env.close()
