"""The bare PyBullet loop: this engine's speed limit for the task, and the yardstick a wall time is scaled by.

It loads the same MJCF and plane as the env, steps with the same frame skip, sends the same motor command and
reads the same state (base pose and velocity, joint states, foot contacts, foot links) with raw pybullet calls,
and does nothing else. ``benchmarks/env_speed.py`` compares the env with it; ``humanoid-walk compare --demo``
prints it beside its wall time, so that a time measured on one machine can be scaled to another's speed.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import gymnasium as gym
import pybullet
import pybullet_data

from humanoid_walk_env.body import MODELS, POSITION_GAIN, VELOCITY_GAIN, torque_limit
from humanoid_walk_env.checks import check_int

#: The controls the bare loop can send.
CONTROLS = ("position", "torque")


def bare_loop_rate(
    control: str,
    steps: int,
    frame_skip: int = 4,
    physics_hz: float = 240.0,
    env_id: str = "HumanoidWalk-v0",
    physics_rate_contacts: bool = False,
    clock: Callable[[], float] = time.perf_counter,
) -> float:
    """Control steps per second of the bare loop of one control mode.

    :param control: ``"position"`` (the zero action's mid-range targets) or ``"torque"`` (zero torques)
    :param steps: control steps to time, >= 1
    :param frame_skip: physics steps per control step
    :param physics_hz: physics steps per simulated second
    :param env_id: the registered id whose body (``model``) and start height are loaded
    :param physics_rate_contacts: the same work as the env's default, which counts the foot contacts after every
        physics step: one ``stepSimulation`` per physics step, each followed by one ``getContactPoints`` (a torque
        command resent before each, since it lasts one call); otherwise one call of ``frame_skip`` sub-steps and
        one contact read per control step (the env's ``physics_rate_contacts=False``)
    :param clock: what the loop is timed by (``time.process_time``: this process's CPU time, which leaves out
        the time it waited for a core on a shared machine)
    :raises ValueError: an unknown ``control`` or ``steps`` < 1
    """
    if control not in CONTROLS:
        raise ValueError(f"control must be one of {list(CONTROLS)}, got {control!r}")
    steps = check_int("steps", steps, 1)
    model = gym.spec(env_id).kwargs.get("model", "humanoid17")
    start_env = gym.make(env_id)
    start_z = start_env.unwrapped.body.start_position[2]
    start_env.close()
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        return _timed_loop(cid, control, steps, frame_skip, physics_hz, model, start_z, physics_rate_contacts, clock)
    finally:
        pybullet.disconnect(cid)


def _timed_loop(
    cid: int,
    control: str,
    steps: int,
    frame_skip: int,
    physics_hz: float,
    model: str,
    start_z: float,
    physics_rate_contacts: bool,
    clock: Callable[[], float],
) -> float:
    pybullet.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=cid)
    pybullet.setGravity(0, 0, -9.81, physicsClientId=cid)
    calls = frame_skip if physics_rate_contacts else 1
    pybullet.setPhysicsEngineParameter(
        fixedTimeStep=frame_skip / (physics_hz * calls), numSubSteps=frame_skip // calls, physicsClientId=cid
    )
    plane = pybullet.loadURDF("plane.urdf", physicsClientId=cid)
    body = pybullet.loadMJCF(MODELS[model], physicsClientId=cid)[0]
    ids, names, mids = [], [], []
    feet = {}
    for j in range(pybullet.getNumJoints(body, physicsClientId=cid)):
        info = pybullet.getJointInfo(body, j, physicsClientId=cid)
        if info[2] == pybullet.JOINT_REVOLUTE:
            ids.append(j)
            names.append(info[1].decode())
            mids.append(0.5 * (info[8] + info[9]))  # the target of a zero action
        if info[12] in (b"left_foot", b"right_foot"):
            feet[info[12]] = j
    n = len(ids)
    forces = [torque_limit(name) for name in names]
    pybullet.resetBasePositionAndOrientation(body, (0, 0, start_z), (0, 0, 0, 1), physicsClientId=cid)
    pybullet.setJointMotorControlArray(body, ids, pybullet.VELOCITY_CONTROL, forces=[0.0] * n, physicsClientId=cid)
    start = pybullet.saveState(physicsClientId=cid)
    foot_links = [feet[b"left_foot"], feet[b"right_foot"]]
    t0 = clock()
    for i in range(steps):
        if control == "position":
            pybullet.setJointMotorControlArray(
                body, ids, pybullet.POSITION_CONTROL, targetPositions=mids, forces=forces,
                positionGains=[POSITION_GAIN] * n, velocityGains=[VELOCITY_GAIN] * n, physicsClientId=cid,
            )  # fmt: skip
        for k in range(calls):
            if control != "position" and (k == 0 or calls > 1):
                pybullet.setJointMotorControlArray(
                    body, ids, pybullet.TORQUE_CONTROL, forces=[0.0] * n, physicsClientId=cid
                )
            pybullet.stepSimulation(physicsClientId=cid)
            pybullet.getContactPoints(bodyA=body, bodyB=plane, physicsClientId=cid)
        z = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)[0][2]
        pybullet.getBaseVelocity(body, physicsClientId=cid)
        pybullet.getJointStates(body, ids, physicsClientId=cid)
        pybullet.getLinkStates(body, foot_links, physicsClientId=cid)
        if z < 0.8 or i % 1000 == 999:  # the env's episode end: fallen, or the time limit
            pybullet.restoreState(start, physicsClientId=cid)
    return steps / (clock() - t0)


def machine_speed(steps: int = 2000, repeats: int = 3, clock: Callable[[], float] = time.perf_counter) -> float:
    """The yardstick a wall time is scaled by: the best of ``repeats`` runs of the default bare loop (position
    control on v0's body, one ``stepSimulation`` of 4 sub-steps per control step), in control steps per second.
    The best, because a shared machine's other jobs only ever slow a run down.

    :param steps: control steps per run, >= 1
    :param repeats: runs, >= 1
    :param clock: the wall clock, or ``time.process_time`` for a core's own speed (the time spent waiting for a
        core on a busy machine left out)
    :raises ValueError: ``steps`` or ``repeats`` < 1
    """
    repeats = check_int("repeats", repeats, 1)
    return max(bare_loop_rate("position", steps, clock=clock) for _ in range(repeats))
