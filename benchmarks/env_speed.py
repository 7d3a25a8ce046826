"""env.step() per second of HumanoidWalkEnv beside a bare PyBullet loop on the same body.

The bare loop is this engine's speed limit for the task (``humanoid_walk_env.bare_loop``, which ``compare
--demo`` also times): it loads the same MJCF and plane, steps with the same frame skip (one stepSimulation
of ``frame_skip`` sub-steps), sends the same motor command and reads the same state (base pose and
velocity, joint states, foot contacts, foot links) with raw pybullet calls, and does nothing else.
Peers, when installed, run in the same process: PyBullet's HumanoidBulletEnv-v0 (pybullet_envs) and
Gymnasium's MuJoCo Humanoid-v5 (``pip install -e ".[bench]"`` brings mujoco).
Rates are compared as ratios measured in one run, since the machines are shared and noisy. ``--clock process``
times each loop by this process's CPU time instead of the wall clock: on a machine whose cores other jobs
share, the wall clock also counts the time the process waited for a core (under a load of 15 on 2 cores
the wall-clock ratios swung from 0.56 to 1.95 between rows of one run).

Each env row is compared with a bare loop of the same PyBullet work: the env's default counts the foot contacts
after every physics step, so its bare loop steps one physics step per call and reads the contacts after each;
with ``physics_rate_contacts=False`` both take a control step in one call and read the contacts once.

    python benchmarks/env_speed.py [--steps 3000] [--repeats 3] [--clock wall|process] [--env HumanoidWalk-v1]
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
import pybullet
import pybullet_data

import humanoid_walk_env  # noqa: F401  (registers the env ids)
from humanoid_walk_env.bare_loop import bare_loop_rate
from humanoid_walk_env.body import MODELS

#: The clock every loop is timed by (``--clock``).
_clock = time.perf_counter


def record_pd_commands(
    steps: int, env_id: str = "HumanoidWalk-v1", **kwargs
) -> tuple[list[list[float]], list[float], list[bool]]:
    """Run ``env_id`` in ``control="pd"`` with the zero action and record what its servos sent
    Bullet (the force bounds of every physics step, the position gains) and where its episodes ended,
    so the bare loop can send the same commands and meet the same physics."""
    env = gym.make(env_id, **{"control": "pd", **kwargs}).unwrapped
    sent: list[list[float]] = []
    servos = env._actuator.servos
    send = servos._motors

    def record(**kwargs):
        sent.append(kwargs["forces"])
        send(**kwargs)

    servos._motors = record
    env.reset(seed=0)
    ends = []
    action = np.zeros(env.action_space.shape, dtype=np.float32)
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(action)
        ends.append(terminated or truncated)
        if ends[-1]:
            env.reset()
    gains = list(servos._position_gains)
    env.close()
    return sent, gains, ends


def bare_pd_loop_rate(
    steps: int, frame_skip: int = 4, physics_hz: float = 240.0, env_id: str = "HumanoidWalk-v1"
) -> float:
    """The engine's limit for physics-rate servos on v1's body: the commands the env's servos sent in a
    recorded run, sent by raw pybullet calls before every physics step (beside reading the joints, as the
    servos must), the foot contacts read after each (the env counts them at the physics rate), and the
    state the env reads once per control step. The env's own cost is everything else: the PD arithmetic,
    the contact counting, the observation."""
    sent, gains, ends = record_pd_commands(steps, env_id)
    cid = pybullet.connect(pybullet.DIRECT)
    pybullet.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=cid)
    pybullet.setGravity(0, 0, -9.81, physicsClientId=cid)
    pybullet.setPhysicsEngineParameter(fixedTimeStep=1.0 / physics_hz, numSubSteps=1, physicsClientId=cid)
    plane = pybullet.loadURDF("plane.urdf", physicsClientId=cid)
    body = pybullet.loadMJCF(MODELS["humanoid17_v1"], physicsClientId=cid)[0]
    ids, mids = [], []
    for j in range(pybullet.getNumJoints(body, physicsClientId=cid)):
        info = pybullet.getJointInfo(body, j, physicsClientId=cid)
        if info[2] == pybullet.JOINT_REVOLUTE:
            ids.append(j)
            mids.append(0.5 * (info[8] + info[9]))
        if info[12] == b"left_foot":
            left = j
        if info[12] == b"right_foot":
            right = j
    n = len(ids)
    start_z = gym.make("HumanoidWalk-v1").unwrapped.body.start_position[2]
    pybullet.resetBasePositionAndOrientation(body, (0, 0, start_z), (0, 0, 0, 1), physicsClientId=cid)
    pybullet.setJointMotorControlArray(body, ids, pybullet.VELOCITY_CONTROL, forces=[0.0] * n, physicsClientId=cid)
    start = pybullet.saveState(physicsClientId=cid)
    ones = [1.0] * n
    k = 0
    t0 = _clock()
    for i in range(steps):
        for _ in range(frame_skip):
            pybullet.getJointStates(body, ids, physicsClientId=cid)
            pybullet.setJointMotorControlArray(
                body, ids, pybullet.POSITION_CONTROL, targetPositions=mids, forces=sent[k],
                positionGains=gains, velocityGains=ones, physicsClientId=cid,
            )  # fmt: skip
            k += 1
            pybullet.stepSimulation(physicsClientId=cid)
            pybullet.getContactPoints(bodyA=body, bodyB=plane, physicsClientId=cid)
        pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
        pybullet.getBaseVelocity(body, physicsClientId=cid)
        pybullet.getJointStates(body, ids, physicsClientId=cid)
        pybullet.getLinkStates(body, [left, right], physicsClientId=cid)
        if ends[i]:
            pybullet.restoreState(start, physicsClientId=cid)
    rate = steps / (_clock() - t0)
    pybullet.disconnect(cid)
    return rate


def env_rate(env: gym.Env, steps: int, action: np.ndarray | None = None) -> float:
    env.reset(seed=0)
    a = np.zeros(env.action_space.shape, dtype=np.float32) if action is None else action
    t0 = _clock()
    for _ in range(steps):
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    rate = steps / (_clock() - t0)
    env.close()
    return rate


class _OldGymStep:
    """Adapts an old-gym env (step returns 4 values) to ``env_rate``'s 5-value loop."""

    def __init__(self, env) -> None:
        self.env, self.action_space = env, env.action_space

    def reset(self, seed=None):
        return self.env.reset(), {}

    def step(self, action):
        obs, reward, done, info = self.env.step(action)
        return obs, reward, done, False, info

    def close(self) -> None:
        self.env.close()


def _humanoid_bullet_env():
    """PyBullet's own HumanoidBulletEnv-v0, which ships inside the pybullet wheel but is written for
    the old ``gym`` package. It only needs ``gym.Env``/``spaces``/``utils`` and ``pkg_resources``'s
    ``parse_version``: alias them to gymnasium and packaging, and import the module without running
    ``pybullet_envs/__init__.py`` (which registers into old gym's registry)."""
    import os
    import sys
    import types

    import gymnasium.spaces
    import gymnasium.utils
    from packaging.version import parse

    sys.modules.setdefault("gym", gymnasium)
    sys.modules.setdefault("gym.spaces", gymnasium.spaces)
    sys.modules.setdefault("gym.utils", gymnasium.utils)
    sys.modules.setdefault("pkg_resources", types.SimpleNamespace(parse_version=parse))
    package = types.ModuleType("pybullet_envs")
    package.__path__ = [os.path.join(os.path.dirname(pybullet.__file__), "pybullet_envs")]
    sys.modules.setdefault("pybullet_envs", package)
    from pybullet_envs.gym_locomotion_envs import HumanoidBulletEnv

    return _OldGymStep(HumanoidBulletEnv())


def peers(steps: int) -> dict[str, float]:
    out: dict[str, float] = {}
    try:
        out["HumanoidBulletEnv-v0"] = env_rate(_humanoid_bullet_env(), steps)
    except Exception as exc:  # say so instead of failing: the rest of the table still stands
        print(f"  (HumanoidBulletEnv-v0 not measured: {type(exc).__name__}: {exc})")
    try:
        out["MuJoCo Humanoid-v5"] = env_rate(gym.make("Humanoid-v5"), steps)
    except Exception as exc:
        print(f"  (MuJoCo Humanoid-v5 not measured: {type(exc).__name__}: {exc})")
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--clock", choices=("wall", "process"), default="wall", help="wall clock, or this process's CPU time"
    )
    parser.add_argument(
        "--env", default="HumanoidWalk-v0", help="the id of the position and torque rows (v1: its body)"
    )
    args = parser.parse_args()
    global _clock
    _clock = time.process_time if args.clock == "process" else time.perf_counter
    env_id = args.env
    print(
        f"{env_id}: control steps/s, best of {args.repeats} runs of {args.steps} steps (frame skip 4, 240 Hz), "
        f"{args.clock} clock"
    )
    for control in ("position", "torque"):
        # Interleaved rounds, best of each: a load that comes and goes hits all alike. Each env row against the
        # bare loop of the same PyBullet work: the default counts the foot contacts after every physics step
        # (one stepSimulation per physics step); "one call" (physics_rate_contacts=False) steps a control step
        # in one call and reads the contacts once; the aid's torques are extra work against the default's loop.
        bare = bare_one = plain = one_call = aided = 0.0
        for _ in range(args.repeats):
            every_substep = bare_loop_rate(control, args.steps, env_id=env_id, physics_rate_contacts=True, clock=_clock)
            bare = max(bare, every_substep)
            bare_one = max(bare_one, bare_loop_rate(control, args.steps, env_id=env_id, clock=_clock))
            plain = max(plain, env_rate(gym.make(env_id, control=control).unwrapped, args.steps))
            fast_env = gym.make(env_id, control=control, physics_rate_contacts=False).unwrapped
            one_call = max(one_call, env_rate(fast_env, args.steps))
            aided_env = gym.make(env_id, control=control, balance_assist=True).unwrapped
            aided = max(aided, env_rate(aided_env, args.steps))
        print(f"{control:9s} bare loop {bare:7.0f} | env {plain:7.0f} ({plain / bare:.2f} of bare)"
              f" | one call: bare {bare_one:7.0f}, env {one_call:7.0f} ({one_call / bare_one:.2f})"
              f" | env + balance aid {aided:7.0f} ({aided / bare:.2f})")  # fmt: skip
    # control="pd" on v1 (zero action: mid-range targets, no offsets), against its own bare loop.
    bare = pd = pd_aided = 0.0
    for _ in range(args.repeats):
        bare = max(bare, bare_pd_loop_rate(args.steps))
        pd = max(pd, env_rate(gym.make("HumanoidWalk-v1", control="pd").unwrapped, args.steps))
        pd_aided_env = gym.make("HumanoidWalk-v1", control="pd", balance_assist=True).unwrapped
        pd_aided = max(pd_aided, env_rate(pd_aided_env, args.steps))
    print(f"pd (v1)   bare loop {bare:7.0f} | env {pd:7.0f} ({pd / bare:.2f} of bare)"
          f" | env + balance aid {pd_aided:7.0f} ({pd_aided / bare:.2f})")  # fmt: skip
    # HumanoidWalk-v2 as registered (pd with the tuned gains, physics-rate power: one joint read per physics
    # step, which the servos' next command and the state read share), against the pd bare loop of its commands.
    bare = v2 = 0.0
    for _ in range(args.repeats):
        bare = max(bare, bare_pd_loop_rate(args.steps, env_id="HumanoidWalk-v2"))
        v2 = max(v2, env_rate(gym.make("HumanoidWalk-v2").unwrapped, args.steps))
    print(f"v2 (pd)   bare loop {bare:7.0f} | env {v2:7.0f} ({v2 / bare:.2f} of bare)")
    for name, rate in peers(args.steps).items():
        print(f"peer      {name:22s} {rate:7.0f} (zero action, resets on its own episode end)")


if __name__ == "__main__":
    main()
