"""What runs at the physics rate: the actuator's command, then a list of substep hooks (the balance aid, the
foot-contact counter, perturbations such as pushes), around every physics step of a control step.

A hook is any object with these methods (subclass :class:`SubstepHook` and override what you need):

- ``reset(env)``: at every ``env.reset()``, after the reset pose's contacts are computed (clear counters);
- ``before_substep(env, k)``: before physics step ``k`` (0 is the first physics step after the reset):
  apply forces or torques, change dynamics;
- ``after_substep(env, k)``: after physics step ``k``: read what it did.

``env`` is the ``HumanoidWalkEnv`` (``env.body``: the humanoid; ``env.body.client``: its PyBullet client;
``env.physics_dt``: seconds per physics step). Hooks run in list order, after the actuator. An env with a
hook steps the physics one step per ``stepSimulation`` call; the one exception is the contact counter at
the control rate (``physics_rate_contacts=False``, no aid, not pd), whose ``after_substep`` then runs once
after the control step's single call, with ``k`` its last physics step. docs/environment.md shows how to
add a hook.
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING, Any

import pybullet

from humanoid_walk_env.actuators import Actuator
from humanoid_walk_env.balance_assist import BalanceAssist
from humanoid_walk_env.float_sums import numpy_sum
from humanoid_walk_env.foot_contacts import FootContactCounter
from humanoid_walk_env.sim import Simulation

if TYPE_CHECKING:  # annotations only: the env imports this module
    from humanoid_walk_env.walk_env import HumanoidWalkEnv


class SubstepHook:
    """A hook's three methods, each doing nothing: override the ones a hook needs (the loop calls only those)."""

    def reset(self, env: HumanoidWalkEnv) -> None:
        """At every env reset, after the reset pose's contacts are computed."""

    def before_substep(self, env: HumanoidWalkEnv, k: int) -> None:
        """Before physics step ``k`` since the reset (0-based)."""

    def after_substep(self, env: HumanoidWalkEnv, k: int) -> None:
        """After physics step ``k`` since the reset (0-based)."""


def overrides(hook: Any, name: str) -> bool:
    """Whether ``hook`` has a method ``name`` that does something (not ``SubstepHook``'s no-op)."""
    method = getattr(type(hook), name, None)
    return method is not None and method is not getattr(SubstepHook, name)


class AssistHook(SubstepHook):
    """The balance aid: its torque on the torso, recomputed before every physics step, and its account.

    :param assist: the aid (gains and sums)
    :param client: the body's PyBullet client
    :param body_id: the body
    """

    def __init__(self, assist: BalanceAssist, client, body_id: int) -> None:
        self.assist = assist
        self._apply = assist.hook(client, body_id)
        self.before_substep = self._apply  # bound here: one Python call per physics step instead of two

    def reset(self, env: HumanoidWalkEnv) -> None:
        self.assist.clear()

    def before_substep(self, env: HumanoidWalkEnv, k: int) -> None:  # replaced per instance by the aid's hook
        self._apply()


class ContactHook(SubstepHook):
    """The foot-contact counter: one contact reading for both feet after every physics step.

    :param counter: the counter (``foot_contacts.FootContactCounter``)
    """

    def __init__(self, counter: FootContactCounter) -> None:
        self.counter = counter
        # The counter's own method, bound here: one Python call per physics step instead of two.
        self.after_substep = counter.sample

    def reset(self, env: HumanoidWalkEnv) -> None:
        self.counter.reset()

    def after_substep(self, env: HumanoidWalkEnv, k: int) -> None:  # replaced per instance by counter.sample
        self.counter.sample()


class PowerHook(SubstepHook):
    """The mechanical power ``sum |tau * omega|`` read after every physics step (``physics_rate_power=True``),
    so that ``info["mechanical_power"]`` is its mean over the control step and energy its integral.

    The default instead samples it once, at the control step's end (the last physics step's torque times the
    joint speeds then): measured against this hook over 1,000 control steps (seeds 0, 1), the sample gives
    0.62 of the energy for BalancedGait on v1 (pd, no aid) and 0.74 for the hand-coded gait on v0 (aid).

    :param actuator: the control mode's actuator (its ``applied_torques`` turns motor torques into applied ones)
    :param client: the body's PyBullet client
    :param body_id: the body
    :param joint_ids: the actuated joints, in action order
    """

    def __init__(self, actuator: Actuator, client, body_id: int, joint_ids) -> None:
        self._powers = actuator.joint_powers  # |tau * omega| per joint, plain floats
        cid = client._client
        self._read = functools.partial(pybullet.getJointStates, body_id, list(joint_ids), physicsClientId=cid)
        self._sum = 0.0
        self._steps = 0
        #: The joint states read after the last physics step (None after a reset, until the first): the state
        #: read at the control step's end and the pd servos' next command reuse them instead of asking again.
        self.last_states: tuple | None = None
        # The pd servos read the joints before every physics step: the same reading as this one after the step
        # before (nothing moves the body between the two), so they take it from here.
        self._servos = getattr(actuator, "servos", None)

    def reset(self, env: HumanoidWalkEnv) -> None:
        self._sum, self._steps = 0.0, 0
        self.last_states = None  # the reset moved the body
        if self._servos is not None:
            self._servos.next_states = None

    def after_substep(self, env: HumanoidWalkEnv, k: int) -> None:
        self.last_states = states = self._read()
        if self._servos is not None:
            self._servos.next_states = states
        # numpy's order of additions, so the sum is the one the arrays gave (bit for bit), in a third of the time
        self._sum += numpy_sum(self._powers(states))
        self._steps += 1

    def pop_mean(self) -> float:
        """The mean power over the physics steps since the last call (W; 0 before any)."""
        mean = self._sum / self._steps if self._steps else 0.0
        self._sum, self._steps = 0.0, 0
        return mean


class SubstepLoop:
    """Takes one control step's physics steps with the actuator and the hooks around each.

    :param sim: the simulation; ``sim.manual_substeps`` False means one call per control step
    :param actuator: the control mode's actuator (its ``before_substep`` runs first when ``per_substep``)
    :param hooks: the substep hooks, in call order
    :raises ValueError: a hook with ``before_substep`` on one-call stepping (it could not run per step)
    """

    def __init__(self, sim: Simulation, actuator: Actuator, hooks: list) -> None:
        self.frame_skip = sim.frame_skip
        self.one_call = not sim.manual_substeps
        self.hooks = list(hooks)
        self._call = sim.step_call
        self._actuator = actuator.before_substep if actuator.per_substep and not self.one_call else None
        # Only the methods a hook overrides: a no-op costs a call per physics step for nothing.
        self._before = [h.before_substep for h in self.hooks if overrides(h, "before_substep")]
        self._after = [h.after_substep for h in self.hooks if overrides(h, "after_substep")]
        self._resets = [h.reset for h in self.hooks if overrides(h, "reset")]
        if self.one_call and self._before:
            raise ValueError("a hook with before_substep needs one physics step per stepSimulation call")
        #: Physics steps taken since the reset.
        self.physics_step = 0

    def reset(self, env: HumanoidWalkEnv) -> None:
        """Count physics steps from 0 and reset every hook."""
        self.physics_step = 0
        for reset in self._resets:
            reset(env)

    def run(self, env: HumanoidWalkEnv) -> None:
        """Take one control step's physics steps."""
        call, after = self._call, self._after
        first = self.physics_step
        self.physics_step = end = first + self.frame_skip
        if self.one_call:  # v0's stepping: numSubSteps in one call, then what reads the result
            call()
            for f in after:
                f(env, end - 1)
            return
        actuator, before = self._actuator, self._before
        for k in range(first, end):
            if actuator is not None:
                actuator()
            for f in before:
                f(env, k)
            call()
            for f in after:
                f(env, k)
