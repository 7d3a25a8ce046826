"""Substep hooks (substeps.py): what they are called with, that they act in the physics step they run
before, that they survive a copy, and that a bad one is named."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_env.substeps import SubstepHook


class Recorder(SubstepHook):
    """Records every call (a module-level class, so that an env holding it pickles)."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, int]] = []

    def reset(self, env) -> None:
        self.calls = [("reset", -1)]

    def before_substep(self, env, k: int) -> None:
        self.calls.append(("before", k))

    def after_substep(self, env, k: int) -> None:
        self.calls.append(("after", k))


class SidePush(SubstepHook):
    """200 N along +y at the torso for the first 0.1 s after every reset."""

    def before_substep(self, env, k: int) -> None:
        if k < round(0.1 / env.physics_dt):
            c = env.body.client
            c.applyExternalForce(env.body.body_id, -1, (0.0, 200.0, 0.0), (0.0, 0.0, 0.0), c.LINK_FRAME)


def test_a_hook_runs_around_every_physics_step_even_on_one_call_stepping():
    hook = Recorder()
    # physics_rate_contacts=False would step a control step in one call: a hook makes it one call per physics step.
    env = gym.make("HumanoidWalk-v1", frame_skip=3, physics_rate_contacts=False, substep_hooks=[hook])
    env.reset(seed=0)
    for _ in range(2):
        env.step(np.zeros(17, dtype=np.float32))
    expected = [("reset", -1)] + [(kind, k) for k in range(6) for kind in ("before", "after")]
    assert hook.calls == expected
    env.reset(seed=1)
    assert hook.calls == [("reset", -1)]
    env.close()


def test_a_push_hook_moves_the_body_and_a_copy_keeps_it():
    def y_after(env) -> float:
        env.reset(seed=0)
        for _ in range(12):
            _, _, _, _, info = env.step(np.zeros(17, dtype=np.float32))
        return info["y_position"]

    plain = gym.make("HumanoidWalk-v1", balance_assist=True)
    pushed = gym.make("HumanoidWalk-v1", balance_assist=True, substep_hooks=[SidePush()])
    assert y_after(pushed) - y_after(plain) > 0.01  # a 200 N x 0.1 s push on a ~70 kg body: ~0.3 m/s sideways
    pushed.reset(seed=2)
    pushed.step(np.zeros(17, dtype=np.float32))
    twin = pickle.loads(pickle.dumps(pushed))
    for _ in range(10):
        o1, *_ = pushed.step(np.full(17, 0.1, dtype=np.float32))
        o2, *_ = twin.step(np.full(17, 0.1, dtype=np.float32))
    np.testing.assert_array_equal(o1, o2)
    for env in (plain, pushed, twin):
        env.close()


@pytest.mark.parametrize("hooks", [3, [object()], ["push"]])
def test_bad_hooks_raise_naming_the_argument(hooks):
    with pytest.raises(ValueError, match="substep_hooks"):
        gym.make("HumanoidWalk-v1", substep_hooks=hooks)
