"""BalancedGait's push recovery (baselines/push_recovery.py, issue 19 item 4): real PyBullet, no aid."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from baselines import BalancedGait
from baselines.push_recovery import PushRecovery, recovery_of

# A push plain BalancedGait falls from (tuning seed 0, to the right, 40 N s at phase 0.25 of the protocol's stride):
# reset seed, when (s), force (N) over 0.2 s.
FALLING_PUSH = (SEED, PUSH_TIME, FORCE) = (0, 5.259375, (0.0, -200.0))  # right, 40 N s, phase 0.25


def _run(recovery, seed: int, seconds: float, pushes=None) -> tuple[np.ndarray, bool, float]:
    """Actions, whether it fell, and the seconds it ran."""
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs(), **({"pushes": pushes} if pushes else {}))
    gait = BalancedGait(env, recovery=recovery)
    obs, _ = env.reset(seed=seed)
    state, start, actions, t = None, np.array([True]), [], 0.0
    fell = False
    while t < seconds - 1e-9:
        action, state = gait.predict(obs, state, episode_start=start)
        start = np.array([False])
        actions.append(action)
        obs, _, terminated, _, _ = env.step(action)
        t += gait.dt
        if terminated:
            fell = True
            break
    env.close()
    return np.array(actions), fell, t


def test_it_never_acts_on_an_unperturbed_walk():
    # 10 s of seed 0 and the first seconds of seed 3: the same actions bit for bit with the recovery on.
    for seed, seconds in ((0, 10.0), (3, 4.0)):
        plain, fell, _ = _run(None, seed, seconds)
        with_recovery, _, _ = _run(True, seed, seconds)
        assert not fell
        assert plain.tobytes() == with_recovery.tobytes()


def test_a_push_that_threw_it_is_survived():
    pushes = [[PUSH_TIME, FORCE[0], FORCE[1], 0.0, 0.2]]
    seconds = PUSH_TIME + 0.2 + 3.0
    _, fell_plain, t_plain = _run(None, SEED, seconds, pushes)
    _, fell, t = _run(True, SEED, seconds, pushes)
    assert fell_plain and t_plain < seconds  # the plain controller falls within 3 s after the push
    assert not fell and t == pytest.approx(seconds, abs=0.02)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"lateral_above": 0.0}, "lateral_above"),
        ({"forward_above": -1.0}, "forward_above"),
        ({"com_height": float("nan")}, "com_height"),
        ({"torso_gain": 0.5}, "torso_gain"),
        ({"placement_gain": -1.0}, "placement_gain"),
        ({"quick_touchdown": 1}, "quick_touchdown"),
        ({"max_angle": float("inf")}, "max_angle"),
    ],
)
def test_bad_settings_raise_naming_the_setting(kwargs, name):
    with pytest.raises(ValueError, match=name):
        PushRecovery(**kwargs)


def test_the_recovery_argument_is_checked():
    assert recovery_of(None) is None and recovery_of(False) is None
    assert recovery_of(True) == PushRecovery()
    assert recovery_of({"lateral_above": 0.5}).lateral_above == 0.5
    with pytest.raises(ValueError, match="recovery: unknown settings"):
        recovery_of({"lateral": 0.5})
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    with pytest.raises(ValueError, match="recovery must be"):
        BalancedGait(env, recovery="on")
    env.close()


def test_the_robustness_lab_builds_it_from_hyperparams():
    from humanoid_walk_cli.envs import make_env
    from humanoid_walk_cli.ladder.command import agent_source
    from humanoid_walk_cli.parsing import UsageError

    hyperparams = {"recovery": {"lateral_above": 0.9}}  # robustness --hyperparams "recovery:{lateral_above: 0.9}"
    source = agent_source("balanced-gait", "HumanoidWalk-v1", "logs", 0, {}, 0, None, hyperparams)
    env = make_env("HumanoidWalk-v1", source.env_kwargs, source.env_wrapper)
    assert source.build(env).recovery == PushRecovery(lateral_above=0.9).for_body(env.unwrapped.com_height)
    env.close()
    with pytest.raises(UsageError, match="--hyperparams: tree-q is loaded from its run"):
        agent_source("tree-q", "HumanoidWalk-v1", "logs", 0, {}, 0, None, hyperparams)


@pytest.mark.parametrize("seed", [20, 21])
def test_it_acts_on_every_large_sideways_push_and_never_before_it(seed):
    """Beyond the one push above (tuning seed 0): 40 N s to either side on seeds no tuning used. The actions are
    the plain controller's bit for bit until the push, and the recovery takes over within 0.5 s of it (a 40 N s
    push moves the 41 kg body by about 1 m/s sideways, past the 0.8 m/s trigger). Survival is not claimed here:
    on these seeds, at 30-40 N s and phases 0 and 0.5, it survived 8 of 16 pushes against the plain controller's
    9 (docs/robustness.md)."""
    push_time = 5.2
    start = round(push_time / (1 / 60))
    for force in ((0.0, 200.0), (0.0, -200.0)):
        pushes = [[push_time, force[0], force[1], 0.0, 0.2]]
        plain, _, t_plain = _run(None, seed, push_time + 0.5, pushes)
        with_recovery, _, t = _run(True, seed, push_time + 0.5, pushes)
        n = min(len(plain), len(with_recovery))
        assert n > start + 20, (t_plain, t)  # both still up half a second after the push began
        assert plain[:start].tobytes() == with_recovery[:start].tobytes()  # nothing before the push
        assert not np.array_equal(plain[start:n], with_recovery[start:n]), force  # it acts on the push


def test_the_capture_points_pendulum_is_the_bodys_centre_of_mass_height():
    """``com_height`` left None is the env's (``env.com_height``, 0.891 m for humanoid17_v1), not 1 m."""
    env = gym.make("HumanoidWalk-v1", **BalancedGait.env_kwargs())
    body = env.unwrapped.com_height
    assert body == pytest.approx(0.891, abs=0.001)
    recovery = BalancedGait(env, recovery=True).recovery
    assert recovery.com_height == body and recovery.omega == pytest.approx((9.81 / body) ** 0.5)
    assert BalancedGait(env, recovery={"com_height": 1.0}).recovery.com_height == 1.0  # a given height stays
    with pytest.raises(ValueError, match="com_height"):
        _ = PushRecovery().omega  # no body given yet
    env.close()
