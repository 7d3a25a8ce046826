"""HumanoidWalkEnv: a 17-DoF PyBullet humanoid that should move forward along +x, fast."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from humanoid_walk_env.actuators import ACTUATORS, CONTROL_MODES, make_actuator  # noqa: F401  (CONTROL_MODES: here too)
from humanoid_walk_env.arenas import Arena, RandomArena
from humanoid_walk_env.arguments import (
    PHYSICS_DEFAULTS,
    RENDER_MODES,
    SENSOR_DEFAULTS,
    SERVO_DEFAULTS,
    assist_settings,
    check_arguments,
    check_hooks,
    merged,
    split_flat,
)
from humanoid_walk_env.arguments import render_size as render_size_of
from humanoid_walk_env.balance_assist import BalanceAssist
from humanoid_walk_env.body import BodyState, Humanoid, euler_from_quaternion
from humanoid_walk_env.checks import is_number
from humanoid_walk_env.foot_contacts import FootContactCounter
from humanoid_walk_env.pd_servos import DEFAULT_KP, joint_gains
from humanoid_walk_env.replay import MAX_REPLAY_STEPS, EpisodeRecord, pickled_state
from humanoid_walk_env.sensors import ActionDelay, SensorNoise, check_control_delay
from humanoid_walk_env.sim import Simulation
from humanoid_walk_env.substeps import AssistHook, ContactHook, PowerHook, SubstepLoop
from humanoid_walk_env.tasks import Task, make_task

GRAVITY = 9.81  # m/s^2, as Simulation sets it

#: Ground friction of the registered ids. Bullet combines the ground's and the foot's (1.0)
#: coefficients to about their product, so these are the contact's friction coefficients.
HIGH_FRICTION = 1.0
LOW_FRICTION = 0.1

_TORSO_NAMES = (
    "torso_z",
    "torso_roll",
    "torso_pitch",
    "torso_yaw",
    "torso_vx",
    "torso_vy",
    "torso_vz",
    "torso_wx",
    "torso_wy",
    "torso_wz",
)
_TAIL_NAMES = ("left_foot_contact", "right_foot_contact", "head_forward", "head_lateral")
# Joint velocities are scaled into roughly [-1, 1] for learners; the scale is part of the contract.
JOINT_VELOCITY_SCALE = 0.1
# A torso faster than this (m/s) means the solver blew up: no humanoid runs or falls this fast.
_MAX_SPEED = 50.0
#: ``ndarray.sum``'s own reduction, called directly on the hot path (the same float, one Python frame less).
_add_reduce = np.add.reduce


class HumanoidWalkEnv(gym.Env):
    """
    ## Description
    A humanoid of 17 actuated hinges (the count of *Two Approaches for Learning Humanoid Walking*)
    stands on a flat plane in the Bullet physics engine and is rewarded for walking forward along +x.
    Start from ``gymnasium.make("HumanoidWalk-v2")``: v1's body, pd servos and a walking reward that
    does not pay for falling forward; v0 and v1 are kept frozen for their published numbers.
    Each leg has a hip (``hip_x``: abduction, ``hip_y``: flexion), a knee and an ankle
    (``ankle_y``: toe up/down, ``ankle_x``: roll); the waist bends forward (``abdomen_y``) and each
    arm has two shoulder hinges and an elbow. ``model=`` also selects pybullet_data's 21-hinge
    ``humanoid.xml`` (floor removed) or its 17-hinge ``humanoid_symmetric.xml``, which has no ankles.
    Two grounds are registered: ``HumanoidWalk-v0`` (friction 1.0) and ``HumanoidWalkSlippery-v0``
    (friction 0.1: the feet slide). ``HumanoidWalk-v1`` and ``HumanoidWalkSlippery-v1`` use the body
    ``humanoid17_v1``, built to balance without the aid; ``HumanoidWalk-v2`` and ``HumanoidWalkSlippery-v2``
    give that body the defaults below (see Version History). The physics runs at
    240 Hz and the controller at 60 Hz.

    Joint signs: negative ``hip_y`` swings the foot forward; the knee's range is about -160 to -2
    degrees, negative is flexion; positive ``ankle_y`` points the toe down; ``ankle_y = knee - hip_y``
    keeps the foot flat.

    ## Action Space
    ``Box(-1, 1, (n_joints,), float32)``, one entry per hinge, in the order of ``action_names``.
    For ``humanoid17``:

    | index | joint | range (deg) | torque limit (N m) |
    |---|---|---|---|
    | 0 | abdomen_y | -75 .. 30 | 150 |
    | 1, 6 | right_hip_x, left_hip_x | -25 .. 5 | 200 |
    | 2, 7 | right_hip_y, left_hip_y | -110 .. 20 | 300 |
    | 3, 8 | right_knee, left_knee | -160 .. -2 | 250 |
    | 4, 9 | right_ankle_y, left_ankle_y | -50 .. 50 | 120 |
    | 5, 10 | right_ankle_x, left_ankle_x | -50 .. 50 | 80 |
    | 11, 14 | right_shoulder1, left_shoulder1 | -85 .. 60, -60 .. 85 | 60 |
    | 12, 15 | right_shoulder2, left_shoulder2 | -85 .. 60, -60 .. 85 | 60 |
    | 13, 16 | right_elbow, left_elbow | -90 .. 50 | 40 |

    With ``control="position"`` (v0's and v1's default) an action is the joint targets normalised over each
    joint's range, ``target = low + (a + 1) / 2 * (high - low)``, tracked by position motors whose
    force is bounded by the torque limit. With ``control="torque"`` an action is the joint torque
    as a fraction of its limit. With ``control="pd"`` (v2's default) an action has ``2 * n_joints`` entries: the
    normalised targets as in position control, then a torque offset per joint as a fraction of its
    limit (``action_names`` ``<joint>_offset``), added to joint PD servos of stiffness ``pd_kp`` and
    damping ``pd_kd`` that are recomputed at every physics step and solved implicitly, so stiff gains
    do not chatter (``pd_servos.py``); servo and offset together stay within the torque limit.
    Finite actions outside [-1, 1] are clipped; an action of the wrong shape, or holding NaN or inf,
    raises ``ValueError``.

    ## Observation Space
    ``Box(-inf, inf, (10 + 2 * n_joints + 4,), float32)``; ``observation_names`` names every index.
    For ``humanoid17`` (48 values):

    | index | name | unit |
    |---|---|---|
    | 0 | torso_z: height of the torso's origin | m |
    | 1-3 | torso_roll, torso_pitch, torso_yaw | rad |
    | 4-6 | torso_vx, torso_vy, torso_vz: linear velocity, world frame | m/s |
    | 7-9 | torso_wx, torso_wy, torso_wz: angular velocity, world frame | rad/s |
    | 10-26 | ``<joint>_pos`` for each joint in action order, normalised to [-1, 1] over its range | - |
    | 27-43 | ``<joint>_vel`` for each joint in action order, times 0.1 | rad/s / 10 |
    | 44, 45 | left_foot_contact, right_foot_contact: 1.0 when the foot presses on the ground | - |
    | 46, 47 | head_forward, head_lateral: the head minus the centroid of the two feet, along +x, +y | m |

    The x and y position of the torso are left out (the task is the same anywhere on the plane);
    they are in ``info``.

    ## Rewards
    The task (``tasks/``) decides reward and termination; ``info`` holds its every term.

    **v2: the walking task** (``task="walking"``, ``tasks.WalkingTask``), in ``Humanoid-v5``'s manner:
    ``reward = reward_tracking + reward_healthy - reward_energy - reward_fall`` where
    - *reward_tracking*: ``speed_weight * (1 - |v - target_speed| / target_speed)``, v = dx/dt of the torso
      (m/s). Below the target (1.0 m/s) it is forward progress, ``v / target_speed``; above it it falls off,
      so a lunge earns no more than walking at the target. ``target_speed=None``: ``speed_weight * v``.
    - *reward_healthy*: ``healthy_reward`` (1.0) for every step with the torso inside ``healthy_z_range``:
      standing is worth as much as walking at the target's tracking, so walking doubles it.
    - *reward_energy*: ``energy_weight * mechanical_power / (m g)`` (0.02; ``physics_rate_power=True``, so the
      power is the mean over the physics steps, W over N: m/s). BalancedGait's walk (685 W) pays 0.03 a step,
      uniform-random actions (the pd servos flailing at about 17 kW) about 0.9.
    - *reward_fall*: ``fall_penalty`` (100) once, on the step the torso leaves ``healthy_z_range``: more than a
      lunge earns (a fall of about 1 s earns at most 60 steps of tracking beyond standing).

    With these defaults standing still for an episode returns about 1,000 and BalancedGait's walk 1,774
    (17.0 m in 16.7 s, seed 0).

    **v0, v1: the forward task** (the default ``task="forward"``, ``tasks.ForwardTask``, frozen):
    ``reward = forward_reward - ctrl_cost + healthy_reward - fall_penalty`` where
    - *forward_reward*: ``forward_reward_weight * dx / dt``, the torso's forward velocity along +x (m/s);
    - *ctrl_cost*: ``ctrl_cost_weight * sum(action ** 2)`` (0 by default);
    - *healthy_reward*: ``healthy_reward`` for every step with the torso inside ``healthy_z_range`` (0 by default);
    - *fall_penalty*: ``fall_penalty`` once, on the step the torso leaves ``healthy_z_range`` (a fall; 0 by
      default). With the defaults the reward pays for falling forward (a final lunge earns its dx/dt and
      costs nothing): v2's walking task is the fix.

    ``info`` of every step and reset holds each term beside ``x_position``, ``y_position``,
    ``x_velocity``, ``torso_z``, ``left_foot_contact``, ``right_foot_contact``, ``mechanical_power``
    (sum over joints of ``|tau * omega|``, W: by default one sample at the step's end, the last physics step's
    torques times the joint speeds then, which undercounts the energy, 0.62-0.74 of it on the measured gaits;
    with ``physics_rate_power=True`` its mean over the physics steps) and ``physics_error``; and the
    balance aid's account (zeros without the aid): ``assist_torque`` (its torque on the torso, world
    frame x, y, z, mean over the step's physics steps, N m), ``assist_power`` (mean of ``tau . omega``
    over those steps, W; negative when it brakes), ``assist_positive_power`` (the mean of its positive
    part, W) and ``assist_kp`` (its roll/pitch stiffness now, N m). ``env.toppling_stiffness`` is
    gravity's toppling stiffness m g h of the loaded body (N m/rad; h: the start pose's centre of mass),
    the yardstick of ``docs/balance_aid.md``'s aid reliance.
    ``info["foot_contacts"]`` (``foot_contacts.FootContacts``) counts, since the reset and at the physics
    rate, the steps each foot presses on the ground, double support and flight, and holds the latest
    debounced heel strikes and toe-offs: the gait metrics' input (``docs/gait_lab.md``).

    ## Starting State
    The body stands at the origin facing +x with its lowest point on the ground, every joint at 0
    (clipped into its range: the knees at -2 degrees), plus uniform noise in
    ``[-reset_noise_scale, reset_noise_scale]`` on each joint's angle (rad) and velocity (rad/s).
    The physics state is restored from a snapshot at each reset, so ``reset(seed=s)`` followed by
    the same actions gives bit-identical observations.

    ## Episode End
    - Termination: the torso's height leaves ``healthy_z_range`` (the humanoid has fallen), when
      ``terminate_when_unhealthy``; or the physics blew up (a non-finite or absurd state), which
      sets ``info["physics_error"]`` and returns the last finite observation instead of NaNs.
    - Truncation: ``max_episode_steps`` of the registration (1000 control steps, 16.7 s).

    ## Arguments
    ``gymnasium.make("HumanoidWalk-v1", **kwargs)``. The env composes a body (``model``), an actuator
    (``control``, ``servos``), an arena (``arena``: the ground and what the world does to the body) and a task
    (``task``: reward and termination); the constructor takes them as a few groups, and every flat keyword of
    v0/v1 still works and lands in its group (where both set a value, the group wins: ``arguments.py``):

    | argument | default | meaning (flat keywords) |
    |---|---|---|
    | model | "humanoid17" (v1: "humanoid17_v1") | "humanoid17", "humanoid17_v1", "humanoid21" or "humanoid17_noankle" |
    | control | "position" | "position" (joint targets), "torque" or "pd" (servos + torque offsets) |
    | task | None: "forward" | a ``tasks.Task``, "forward" (dx/dt), "walking" or ``{"kind": name, **arguments}`` |
    | arena | None: level, 1.0 | an ``arenas.Arena`` or a mapping of its arguments (below) |
    | physics | below | ``{"frame_skip": 4, "physics_hz": 240, ...}`` (the flat keywords below) |
    | servos | DEFAULT_KP, kp / 10 | pd gains ``{"kp": ..., "kd": ...}`` (``pd_kp``, ``pd_kd``), each as below |
    | assist | None: off | True (default gains) or ``{"kp": 1500, "kd": 150, "kp_yaw": 300, "kd_yaw": 30}`` |
    | reset_noise_scale | 0.01 | scale of the noise on the initial joint state |
    | render_mode | None | "rgb_array" (headless, TinyRenderer) or "human" (PyBullet's GUI) |
    | render_size | (320, 240) | size of rgb_array frames (``width``, ``height``) |
    | substep_hooks | () | extra hooks around every physics step, after the aid and the contacts (``substeps.py``) |
    | sensors | None: exact | ``{"noise", "bias", "delay"}`` (``sensor_noise``, ``sensor_bias``, ``control_delay``) |

    The aid's flat keywords: ``balance_assist``, ``assist_kp``, ``assist_kd``, ``assist_kp_yaw``, ``assist_kd_yaw``.
    The physics': ``frame_skip`` 4, ``physics_hz`` 240, ``physics_rate_contacts`` True, ``physics_rate_power``
    False, ``foot_friction`` 1.0. The servo gains: a number, one per joint or ``{name part: gain}``. The
    forward task's flat keywords (``tasks/forward.py``): ``forward_reward_weight`` 1.0, ``ctrl_cost_weight`` 0.0,
    ``healthy_reward`` 0.0, ``fall_penalty`` 0.0, ``healthy_z_range`` (0.8, 2.0), ``terminate_when_unhealthy`` True.
    The arena's (``arenas/``): ``ground_friction`` (1.0; 0.1 for Slippery: the plane's lateral friction, about
    the contact's), ``pushes`` (``[[time_s, fx, fy, fz, duration_s], ...]``: world-frame N at the whole
    body's centre of mass), ``ground_slope`` (degrees, +x uphill), ``friction_schedule`` (``[[time_s, friction],
    ...]``: the ground's friction from that time on, unannounced); their defaults change nothing. On a slope
    ``x_position`` stays horizontal and ``torso_z`` (observation, ``info``, healthy range) is the torso's height
    above the ground under it. ``info["push_force"]`` is the mean push force over the step's physics steps (N,
    world frame, zeros without a push). ``physics_rate_contacts`` counts foot contacts after every physics step
    (False: once per control step); ``physics_rate_power`` gives ``mechanical_power`` averaged over the physics
    steps (False: sampled at the end).

    The sensors (``sensors/``): ``sensor_noise`` (``{channel: std}`` or ``"imu"``) and ``sensor_bias``
    (``{channel: offset}``) put Gaussian noise and a constant offset on what the agent observes, in physical units
    (m, rad, m/s, rad/s; a channel is an observation name or a group: ``torso_velocity``, ``torso_rates``,
    ``torso_angles``, ``joint_positions``, ``joint_velocities``, ``head``); the noise is seeded from the reset's
    ``np_random``, so a seed replays it. ``control_delay`` (0-2) acts each action that many control steps later,
    the body held in its start pose meanwhile. Reward, termination and ``info`` stay exact; the defaults build
    nothing (v0 and v1 unchanged).

    ``env.set_assist(kp, kd)`` changes the aid between episodes (a curriculum lowers it this way;
    ``docs/balance_aid.md``).

    ## Version History
    - v2: v1's body and physics, unchanged, with defaults a learner can use. ``control="pd"`` with the servo
      gains tuned together with BalancedGait (``pd_servos.TUNED_KP``, ``TUNED_KD``): position control's stiff
      motors threw the body when stepping started, and pd's torque offsets let a learner push off; the
      walking task in place of dx/dt, which paid for falling forward (a learner from scratch learned to lunge);
      ``physics_rate_power=True``, since the task's energy cost needs the power over the whole step (the
      end-of-step sample undercounts it by a third). Everything else as v1, so ``balance_assist=False``: no
      aid. Termination as v1. ``HumanoidWalkPerturbed-v2`` is v2 on ``arenas.RandomArena``: each episode a
      friction in 0.1-1.0, a slope within +-5 degrees, a patch of ice one episode in four and two pushes of up
      to 60 N s in any direction, drawn from ``reset(seed)`` (it replays, also after a pickle), for training
      under perturbation. Also new, and the same on every version: the constructor's grouped arguments
      (``task``, ``arena``, ...), with every flat keyword kept.
    - v1: the body ``humanoid17_v1`` (``assets/humanoid17_v1.xml``), still 17 hinges: flat box feet
      0.25 x 0.09 x 0.05 m with the ankle over the rear third; hip_x -25..+15 degrees (v0: +5);
      ankle_x about (1, 0, 0) (v0's oblique axis also yawed the foot); hip_z (yaw, +-30 degrees) in
      place of shoulder2, so ``action_names`` differ from v0's; explicit ``<inertial>`` elements, so
      the torso's centre of mass (the base position, ``torso_z``) is the geoms' own, 0.155 m above
      v0's, and the head features measure the head from it; the position motors' force is capped at
      the torque limits with or without the aid (v0 unaided: 4x). Every reset also drops Bullet's cached
      contact manifolds (in all versions), so torque-mode episodes no longer depend on the episode
      before; v0's first-episode numbers are unchanged. ``control="pd"`` (physics-rate servos with torque
      offsets) is new in this version and works on every body. With the aid in ``control="torque"``, a
      v1 body's commanded torque acts once per physics step (v0 sends it twice on a control step's first
      physics step, where Bullet adds the two up: frozen). Measurements: ``docs/humanoid_walk_v1.md``.
      A later fix that moves no default result: with ``physics_rate_contacts=False`` (one ``stepSimulation``
      call per control step) v1's position motors had ``frame_skip`` times their cap; they are now capped
      at the torque limits on both stepping paths, which give the same joint angles.
    - v0: initial version. Without the aid, v0 took a control step's physics steps in one ``stepSimulation``
      call (``numSubSteps``), where Bullet caps a position motor's impulse per physics step at its force
      times the whole control step: the motors' effective force cap is ``frame_skip`` times the torque
      limit (4x; with the aid, stepped one physics step per call, it is 1x). Counting contacts at the
      physics rate steps one physics step per call; v0 keeps its numbers by scaling the cap to match
      (bit-identical, ``tests/test_foot_contacts.py``).
      Later fixes that move no observation, reward or episode end:
      ``info["mechanical_power"]`` in ``control="torque"`` is computed from the commanded torques
      (PyBullet reports none under TORQUE_CONTROL, so it was always 0); ``pickle`` and
      ``copy.deepcopy`` give an env in the same world (the copy replays the episode in its own client).
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 60}

    def __init__(
        self,
        model: str = "humanoid17",
        control: str = "position",
        task: Task | str | Mapping[str, Any] | None = None,
        arena: Arena | str | Mapping[str, Any] | None = None,
        physics: Mapping[str, Any] | None = None,
        servos: Mapping[str, Any] | None = None,
        assist: bool | Mapping[str, float] | None = None,
        reset_noise_scale: float = 0.01,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (320, 240),
        substep_hooks: Sequence[Any] = (),
        sensors: Mapping[str, Any] | None = None,
        **flat: Any,
    ) -> None:
        # Every constructor argument, first thing (so arguments added later are kept too): a pickled
        # or deep-copied env is rebuilt from them, then its world is restored (``__setstate__``).
        self._init_kwargs = {k: v for k, v in locals().items() if k not in ("self", "__class__", "flat")}
        self._init_kwargs.update(flat)
        # 1. Arguments sorted into their groups (flat keywords of v0/v1 included) and checked.
        groups = split_flat(flat)
        physics_ = merged("physics", physics, groups.get("physics", {}), PHYSICS_DEFAULTS)
        servos_ = merged("servos", servos, groups.get("servos", {}), SERVO_DEFAULTS)
        assist_ = assist_settings(assist, groups.get("assist", {}))
        sensors_ = merged("sensors", sensors, groups.get("sensors", {}), SENSOR_DEFAULTS)
        #: Control steps between an action and its effect (``sensors/delay.py``; 0 by default).
        self.control_delay = check_control_delay(sensors_["delay"])
        check_arguments(model, control, physics_, reset_noise_scale, render_mode)
        self.width, self.height = render_size_of(render_size, groups.get("render_size", {}))
        extra_hooks = check_hooks(substep_hooks)
        self.arena = _arena_of(arena, groups.get("arena", {}))
        #: The task: reward, termination and the reward terms in ``info`` (``tasks/``).
        self.task = make_task(task, groups.get("task", {}))
        self.model = model
        self.control = control
        self.ground_friction = self.arena.ground_friction
        self.balance_assist = assist_ is not None
        self.physics_rate_contacts = bool(physics_["physics_rate_contacts"])
        self.physics_rate_power = bool(physics_["physics_rate_power"])
        self._reset_noise_scale = float(reset_noise_scale)
        self.render_mode = render_mode
        self._mean_power = 0.0  # physics_rate_power: the last control step's mean mechanical power (W)
        # 2. Parts built: the world (arena and body), the actuator, what runs at the physics rate.
        frame_skip, physics_hz = int(physics_["frame_skip"]), float(physics_["physics_hz"])
        self._build_world(frame_skip, physics_hz, physics_["foot_friction"], extra_hooks)
        self._build_actuator(servos_["kp"], servos_["kd"])
        self._build_substeps(assist_, extra_hooks)
        self.task.bind(self)
        # Observation and action hooks, empty here: a sensor model (noise, bias) maps the observation the agent
        # sees, ``observe(obs) -> obs``; a control delay maps the agent's action before the actuator,
        # ``act(action) -> action``; each also gets ``reset(env)`` at every reset, after the body's reset.
        # The body's true state (reward, termination, info) is never filtered; the episode record keeps the
        # agent's actions, so a pickled copy replays through the same hooks.
        self._observation_hooks: list[Any] = []
        self._action_hooks: list[Any] = []
        # 3. Spaces declared; the sensors (noise, bias, delay) hooked in by name (none by default).
        self._declare_spaces()
        self._build_sensors(sensors_)
        # 4. The start pose, kept as a physics snapshot that every reset restores.
        self._take_start_snapshot()

    def _build_sensors(self, sensors: Mapping[str, Any]) -> None:
        n = self.body.n_joints
        units = np.ones(len(self.observation_names))  # observation units per physical unit, by index
        units[10 : 10 + n] = 1.0 / self._joint_half  # rad -> the normalised joint positions
        units[10 + n : 10 + 2 * n] = JOINT_VELOCITY_SCALE  # rad/s -> the scaled joint velocities
        try:
            noise = SensorNoise(sensors["noise"], sensors["bias"], self.observation_names, units)
        except ValueError:
            self._sim.close()
            raise
        #: The observation's noise and bias per index (``sensors.SensorNoise``: ``std``, ``bias`` in observation
        #: units), None without them.
        self.sensor_noise: SensorNoise | None = noise if noise.active else None
        if noise.active:
            self._observation_hooks.append(noise)
        if self.control_delay:
            self._action_hooks.append(ActionDelay(self.control_delay))

    def hold_action(self, joint_positions: np.ndarray) -> np.ndarray:
        """The action that holds ``joint_positions`` (rad): their normalised targets, and in ``control="pd"`` no
        torque offsets; in ``control="torque"`` no torque. A ``control_delay`` starts each episode with it."""
        if self.control == "torque":
            return np.zeros(self._action_shape)
        targets = np.clip(self.target_to_action(joint_positions), -1.0, 1.0)
        if self.control == "pd":
            return np.concatenate([targets, np.zeros(self.body.n_joints)])
        return targets

    def _build_world(self, frame_skip: int, physics_hz: float, foot_friction: float, extra_hooks: list) -> None:
        # Whatever runs at the physics rate (the aid, the contact counter, the pd servos, a hook) needs one
        # physics step per stepSimulation call; otherwise v0's stepping: one call per control step.
        self._one_call = not (
            self.balance_assist or self.physics_rate_contacts or ACTUATORS[self.control].needs_substeps or extra_hooks
            or self.arena.needs_substeps or self.physics_rate_power
        )
        gui = self.render_mode == "human"
        self._sim = Simulation(physics_hz, frame_skip, manual_substeps=not self._one_call, gui=gui)
        ground = self._sim.add_ground(self.ground_friction, self.arena.ground_orientation)
        self.body = Humanoid(self._sim.client, self.model, ground, foot_friction)
        #: The arena in this env's world: pushes, slope and friction changes (``arenas/``); inert by default.
        self.ground_slope = self.arena.ground_slope
        self._world = self.arena.build(self._sim.client, self.body, ground, physics_hz)
        self.dt = self._sim.dt
        #: Seconds per physics step.
        self.physics_dt = 1.0 / physics_hz
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.dt)}
        self.joint_names: tuple[str, ...] = self.body.joint_names
        #: The body's geometry for controllers (a VecEnv's ``get_attr`` reads them): each hinge's position in
        #: the torso's frame with every joint at 0 (m), and the torso's inertial frame (the observed base) there.
        self.joint_origins: dict[str, np.ndarray] = self.body.joint_origins
        self.base_inertial_position: np.ndarray = self.body.base_inertial_position
        self.joint_lower = self.body.joint_lower.copy()
        self.joint_upper = self.body.joint_upper.copy()
        self._joint_mid = 0.5 * (self.joint_upper + self.joint_lower)
        self._joint_half = 0.5 * (self.joint_upper - self.joint_lower)
        self.total_mass = self.body.total_mass
        #: Torque limit per joint in action order (N*m): torque actions and pd offsets are fractions of it.
        self.torque_limits = self.body.torque_limits.copy()

    def _build_actuator(self, pd_kp, pd_kd) -> None:
        # Gains by joint name need the body's joints: checked here, closing the client if they are bad.
        try:
            kp = joint_gains("pd_kp", DEFAULT_KP if pd_kp is None else pd_kp, self.body.joint_names)
            kd = joint_gains("pd_kd", kp / 10.0 if pd_kd is None else pd_kd, self.body.joint_names)
        except ValueError:
            self._sim.close()
            raise
        #: The pd servos' gains per joint (N*m/rad, N*m*s/rad); they act only with control="pd".
        self.pd_kp, self.pd_kd = kp, kd
        self._actuator = make_actuator(
            self.control, self.body, self._joint_mid, self._joint_half, frame_skip=self._sim.frame_skip,
            physics_dt=self.physics_dt, one_call=self._one_call, aided=self.balance_assist, pd_kp=kp, pd_kd=kd,
        )  # fmt: skip

    def _build_substeps(self, assist_gains: Mapping[str, float] | None, extra_hooks: list) -> None:
        hooks: list = []
        self._assist: BalanceAssist | None = None
        self._assist_gains: tuple[float, float] | None = None  # set by set_assist
        if assist_gains is not None:
            g = assist_gains
            self._assist = BalanceAssist(g["kp"], g["kd"], g["kp_yaw"], g["kd_yaw"])
            hooks.append(AssistHook(self._assist, self._sim.client, self.body.body_id))
        # Read once per physics step for both feet; at the control rate (one call) once per control step.
        feet = (self.body.left_foot, self.body.right_foot)
        sample_steps = self._sim.frame_skip if self._one_call else 1
        self._contacts = FootContactCounter(
            self._sim.client, self.body.body_id, self._sim.ground_id, feet, self.physics_dt, sample_steps
        )
        hooks.append(ContactHook(self._contacts))
        self._power: PowerHook | None = None
        if self.physics_rate_power:
            self._power = PowerHook(self._actuator, self._sim.client, self.body.body_id, self.body.joint_ids)
            hooks.append(self._power)
        hooks.extend(self._world.hooks)  # the arena's pushes, friction changes (none by default)
        hooks.extend(extra_hooks)  # the caller's, after the env's own
        # A caller's hook could move the body after the power hook's reading: then nothing reuses it.
        self._power_reading_is_last = not extra_hooks
        if self._power is not None and extra_hooks:
            self._power._servos = None
        self._substeps = SubstepLoop(self._sim, self._actuator, hooks)

    def _declare_spaces(self) -> None:
        self.action_names: tuple[str, ...] = self._actuator.action_names(self.joint_names)
        self.observation_names: tuple[str, ...] = (
            _TORSO_NAMES
            + tuple(f"{j}_pos" for j in self.joint_names)
            + tuple(f"{j}_vel" for j in self.joint_names)
            + _TAIL_NAMES
        )
        self._action_shape = (len(self.action_names),)
        self.action_space = spaces.Box(-1.0, 1.0, self._action_shape, dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (len(self.observation_names),), dtype=np.float32)

    def _take_start_snapshot(self) -> None:
        n = self.body.n_joints
        self._initial_q = np.clip(np.zeros(n), self.joint_lower, self.joint_upper)
        self.body.reset(self._initial_q, np.zeros(n))
        #: Height of the centre of mass in the start pose (m), from the loaded links' masses and frames.
        self.com_height = float(self.body.centre_of_mass()[2])
        #: Gravity's toppling stiffness m*g*h (N*m per rad of tilt): the yardstick of the aid's reliance.
        self.toppling_stiffness = self.total_mass * GRAVITY * self.com_height
        self._snapshot = self._sim.save_state()
        self._record = EpisodeRecord(MAX_REPLAY_STEPS)  # the episode so far, for pickling by replay
        self._state: BodyState = self.body.read()
        self._obs = self._observation(self._state)
        self._x_velocity = 0.0
        self.task.reset(self._world.height(self._state.position))
        self._assist_torque: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._assist_power = self._assist_positive_power = 0.0
        self._push_force: tuple[float, float, float] = (0.0, 0.0, 0.0)

    # ------------------------------------------------------------------ the balance aid
    @property
    def assist_kp(self) -> float:
        """The aid's roll/pitch stiffness now (N*m; 0 without the aid). Change it with ``set_assist``."""
        return self._assist.kp if self._assist is not None else 0.0

    @property
    def assist_kd(self) -> float:
        """The aid's roll/pitch damping now (N*m*s/rad; 0 without the aid)."""
        return self._assist.kd if self._assist is not None else 0.0

    def set_assist(self, assist_kp: float, assist_kd: float | None = None) -> None:
        """Change the balance aid; it takes effect at the next physics step (call it between episodes).

        The yaw gains follow at the defaults' ratio (``balance_assist.YAW_RATIO``, 0.2), so the whole aid
        scales and ``set_assist(0)`` switches it off completely. The env keeps stepping physics step by
        step at kp 0 (as built with the aid). Through wrappers and VecEnvs:
        ``env.get_wrapper_attr("set_assist")(600)`` or ``vec_env.env_method("set_assist", 600, 60)``.

        :param assist_kp: roll/pitch stiffness, N*m, >= 0
        :param assist_kd: roll/pitch damping, N*m*s/rad, >= 0; None: ``assist_kp / 10``
        :raises ValueError: a negative or non-finite gain (naming it), or an aid > 0 for an env built
            without ``balance_assist`` (its physics steps are not taken one by one)
        """
        if assist_kd is None:
            assist_kd = assist_kp / 10.0 if is_number(assist_kp) else assist_kp  # a bad kp is named below
        if self._assist is None:
            for name, value in (("assist_kp", assist_kp), ("assist_kd", assist_kd)):
                if not (is_number(value) and value == 0.0):
                    raise ValueError(
                        f"{name}: this env was built with balance_assist=False, so only 0 is allowed, got {value!r}; "
                        "build it with balance_assist=True to change the aid"
                    )
            return
        self._assist.set_gains(assist_kp, assist_kd)
        self._assist_gains = (self._assist.kp, self._assist.kd)  # for a pickled copy

    # ------------------------------------------------------------------ conversions
    def action_to_target(self, action: np.ndarray) -> np.ndarray:
        """Joint targets in radians for normalised actions in [-1, 1] (vectorised over leading axes)."""
        return self._joint_mid + np.asarray(action, dtype=np.float64) * self._joint_half

    def target_to_action(self, target: np.ndarray) -> np.ndarray:
        """Normalised actions for joint targets in radians; the inverse of ``action_to_target``."""
        return (np.asarray(target, dtype=np.float64) - self._joint_mid) / self._joint_half

    def joint_positions(self) -> np.ndarray:
        """The joint angles of the last step, radians, in action order."""
        return self._state.joint_positions.copy()

    # ------------------------------------------------------------------ the task's view of the body
    @property
    def is_healthy(self) -> bool:
        """Whether the torso stands inside the task's ``healthy_z_range`` now."""
        return self.task.is_healthy(self._world.height(self._state.position))

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self._record.start(self.np_random)  # the random state this reset draws from, for pickling
        self._sim.restore_state(self._snapshot)
        self._world.start_episode(self.np_random)  # a randomising arena draws this episode's ground here
        n = self.body.n_joints
        s = self._reset_noise_scale
        q = np.clip(self._initial_q + self.np_random.uniform(-s, s, n), self.joint_lower, self.joint_upper)
        dq = self.np_random.uniform(-s, s, n)
        self.body.reset(q, dq)
        # Contact points are cached from the last physics step, which may be the previous
        # episode's: recompute them for the new pose so the first observation depends on the seed only.
        self._sim.client.performCollisionDetection()
        self._substeps.reset(self)  # the hooks: the aid's sums, the contact counter
        self._actuator.reset(q)  # hold the start pose (no torque in torque control) until the first action
        self._state = self.body.read(self._contacts.pressing)
        self._obs = self._observation(self._state)
        self._x_velocity = 0.0
        self.task.reset(self._world.height(self._state.position))
        self._mean_power = 0.0
        self._assist_torque = (0.0, 0.0, 0.0)
        self._assist_power = self._assist_positive_power = 0.0
        self._push_force = (0.0, 0.0, 0.0)
        for hook in self._action_hooks:
            hook.reset(self)
        obs = self._obs.copy()
        for hook in self._observation_hooks:
            hook.reset(self)
            obs = hook.observe(obs)
        if self.render_mode == "human":
            self.render()
        return obs, self._info(False, self._mechanical_power(self._state))

    def step(self, action):
        action = self._checked_action(action)
        self._record.add(action)
        for hook in self._action_hooks:
            action = hook.act(action)
        x_before = self._state.position[0]
        self._actuator.command(action)
        self._substeps.run(self)
        if self._power is not None:
            self._mean_power = self._power.pop_mean()
        if self._assist is not None:
            self._assist_torque, self._assist_power, self._assist_positive_power = self._assist.pop_means()
        self._push_force = self._world.push_force()
        # The counter read the last physics step's contacts; the power hook (if any) its joints.
        state = self.body.read(self._contacts.pressing, self._power_states())
        obs = self._observation(state)

        if not _finite_state(state, obs):
            # Keep the last good state and observation; end the episode instead of returning NaNs (no reward,
            # the task's terms of the last good step).
            return self._seen(self._obs), 0.0, True, False, self._info(True, self._mechanical_power(self._state))

        self._state = state
        self._x_velocity = (state.position[0] - x_before) / self.dt
        self._obs = obs
        power = self._mechanical_power(state)
        # Reward and termination: the task's, in one place.
        reward, terminated = self.task.step(action, self._x_velocity, self._world.height(state.position), power)
        if self.render_mode == "human":
            self.render()
        return self._seen(obs), reward, terminated, False, self._info(False, power)

    def render(self):
        if self.render_mode is None:
            gym.logger.warn("render() was called without a render_mode; pass render_mode='rgb_array' to make().")
            return None
        c = self._sim.client
        target = self._state.position
        if self.render_mode == "human":
            c.resetDebugVisualizerCamera(2.5, 60.0, -15.0, target)
            return None
        view = c.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=target, distance=3.0, yaw=60.0, pitch=-15.0, roll=0.0, upAxisIndex=2
        )
        proj = c.computeProjectionMatrixFOV(fov=60.0, aspect=self.width / self.height, nearVal=0.1, farVal=50.0)
        _, _, rgba, _, _ = c.getCameraImage(
            self.width, self.height, view, proj, renderer=c.ER_TINY_RENDERER, flags=c.ER_NO_SEGMENTATION_MASK
        )
        return np.asarray(rgba, dtype=np.uint8).reshape(self.height, self.width, 4)[:, :, :3].copy()

    def close(self) -> None:
        self._sim.close()

    # ------------------------------------------------------------------ pickling and deepcopy (replay.py)
    def __getstate__(self) -> dict[str, Any]:
        """The constructor's arguments, the episode so far and the Python-side state (``replay.py``)."""
        if self._sim.client is None:
            raise ValueError("cannot pickle a closed HumanoidWalkEnv; pickle it before close()")
        self._record.check_copyable()
        return pickled_state(self, self._init_kwargs, _REBUILT_ON_UNPICKLE)

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Rebuild the env from its arguments and replay the episode; then restore the Python-side state
        (the random generator's current state too)."""
        self.__init__(**state["init_kwargs"])
        python_state = state["python_state"]
        if python_state.get("_assist_gains") is not None:
            self.set_assist(*python_state["_assist_gains"])  # the aid is a hook of the new client: set it anew
        python_state["_record"].replay(self)
        self.__dict__.update(python_state)

    # ------------------------------------------------------------------ internals
    def _checked_action(self, action) -> np.ndarray:
        a = np.array(action, dtype=np.float64)  # a copy, so the clipping below may work in place
        if a.shape != self._action_shape:
            raise ValueError(f"action must have shape {self._action_shape}, got {a.shape}")
        # One reduction on the hot path; the full check only when the sum is not finite (NaN, inf,
        # or an overflow of huge but finite values, which are clipped like any other).
        # (np.add.reduce is what ndarray.sum calls, less its Python wrapper.)
        if not math.isfinite(_add_reduce(a)) and not np.isfinite(a).all():
            raise ValueError(f"action must be finite, got {a.tolist()}")
        # The ufuncs directly, in place: np.clip's argument handling costs more than the clipping here.
        np.maximum(a, -1.0, out=a)
        return np.minimum(a, 1.0, out=a)

    def _observation(self, s: BodyState) -> np.ndarray:
        n = self.body.n_joints
        out = np.empty(10 + 2 * n + 4, dtype=np.float32)
        roll, pitch, yaw = euler_from_quaternion(s.orientation)
        (vx, vy, vz), (wx, wy, wz) = s.linear_velocity, s.angular_velocity
        height = self._world.height(s.position)  # z on the level plane
        out[:10] = (height, roll, pitch, yaw, vx, vy, vz, wx, wy, wz)  # one conversion for the torso's ten
        out[10 : 10 + n] = (s.joint_positions - self._joint_mid) / self._joint_half
        out[10 + n : 10 + 2 * n] = s.joint_velocities * JOINT_VELOCITY_SCALE
        out[10 + 2 * n :] = (float(s.left_contact), float(s.right_contact), s.head_forward, s.head_lateral)
        return out

    def _mechanical_power(self, s: BodyState) -> float:
        """``sum |tau * omega|`` (W): the mean over the control step's physics steps with ``physics_rate_power``;
        by default one sample at the step's end (the last physics step's torques times the joint speeds)."""
        if self._power is not None:
            return self._mean_power
        p = self._actuator.applied_torques(s) * s.joint_velocities
        return float(_add_reduce(np.abs(p, out=p)))  # in place: the same floats, one array fewer

    def _power_states(self) -> tuple | None:
        """The joint states the physics-rate power hook read after the last physics step, when nothing after it
        (a caller's substep hook) may have moved the body; None: the state read asks for them."""
        return self._power.last_states if self._power is not None and self._power_reading_is_last else None

    def _seen(self, obs: np.ndarray) -> np.ndarray:
        """The observation the agent gets: a copy, through the observation hooks (none by default)."""
        obs = obs.copy()
        for hook in self._observation_hooks:
            obs = hook.observe(obs)
        return obs

    def _info(self, physics_error: bool, power: float) -> dict[str, Any]:
        s = self._state
        return {
            "x_position": s.position[0],
            "y_position": s.position[1],
            "x_velocity": self._x_velocity,
            "torso_z": self._world.height(s.position),
            **self.task.terms,
            "left_foot_contact": s.left_contact,
            "right_foot_contact": s.right_contact,
            "mechanical_power": power,
            "foot_contacts": self._contacts.totals(),
            "assist_torque": self._assist_torque,
            "assist_power": self._assist_power,
            "assist_positive_power": self._assist_positive_power,
            "assist_kp": self.assist_kp,
            "push_force": self._push_force,
            "physics_error": physics_error,
        }


#: What belongs to the env's own PyBullet client and is built anew when a pickled env is restored.
_REBUILT_ON_UNPICKLE = frozenset(
    {"_sim", "body", "_actuator", "_contacts", "_substeps", "_snapshot", "_init_kwargs", "_assist",
     "_world", "_power", "arena"}
)


def _arena_of(value: Arena | str | Mapping[str, Any] | None, flat: Mapping[str, Any]) -> Arena:
    """The env's arena from its ``arena`` argument and the flat keywords (``ground_friction=...``): an Arena or a
    mapping overrides the flat keywords of the same settings (an id registers ``ground_friction`` flat).
    ``"random"`` or ``{"kind": "random", ...}``: a ``RandomArena`` (its own options; no flat keywords)."""
    if isinstance(value, Arena):
        return value
    if value == "random" or (isinstance(value, Mapping) and value.get("kind") == "random"):
        options = {k: v for k, v in value.items() if k != "kind"} if isinstance(value, Mapping) else {}
        if flat:
            raise ValueError(f"{sorted(flat)}: a random arena draws the ground itself; set its options in arena=")
        return RandomArena.of(options)
    if isinstance(value, Mapping) and value.get("kind", "fixed") == "fixed":
        value = {k: v for k, v in value.items() if k != "kind"}
    if value is not None and not isinstance(value, Mapping):
        raise ValueError(f"arena must be an Arena, a mapping of {list(Arena.options)} or None, got {value!r}")
    return Arena.of({**flat, **(value or {})})


def _finite_state(s: BodyState, obs: np.ndarray) -> bool:
    """True unless the solver blew up. The observation holds every read value but x and y."""
    # A sum is finite only if every term is (and float32 overflow shows up here as inf too).
    if not (math.isfinite(float(_add_reduce(obs))) and math.isfinite(s.position[0] + s.position[1])):
        return False
    vx, vy, vz = s.linear_velocity
    return abs(vx) < _MAX_SPEED and abs(vy) < _MAX_SPEED and abs(vz) < _MAX_SPEED
