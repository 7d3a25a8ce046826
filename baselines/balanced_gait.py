"""BalancedGait: a SIMBICON-class walking controller (Yin, Loken and van de Panne, SIGGRAPH 2007) that walks
the v1 humanoid with no balance aid, in ``control="pd"``; SB3's ``predict`` interface.

Per leg, a state machine: *swing* (state 0 for ``swing_seconds``, knee lifting; state 1 until the swing
foot touches, knee reaching) then *stance*; the legs swap at the swing foot's contact. Every control step:

- **foot placement**: the swing thigh's world angle is ``theta0 + c_d * d + c_v * (v - v_target)`` in the
  sagittal and the coronal plane, with ``d`` the centre of mass's horizontal offset from the stance ankle
  and ``v`` its velocity, both in the heading frame (the torso's centre of mass stands in for the body's;
  the stance ankle comes from the joint angles by the body's forward kinematics);
- **torso through the stance hip**: the stance hip's targets are its angles now plus the torso's error from
  its target lean (pitch and roll), so the stiff hip servo turns the torso, not the leg; the servo's
  damping of the leg's own swing under the body is cancelled by a torque offset, and the torso is damped
  instead (``kd_torso``);
- **heading through the stance hip's yaw** (hip_z): the same, on the torso's yaw; the swing foot is aimed
  along the heading;
- **speed**: ``target_speed`` (m/s) shifts where the feet land and leans the torso into the walk.

The body's servos run at the physics rate in the env (``control="pd"``); this controller sends targets and
offsets at the control rate. Build the env with :meth:`BalancedGait.env_kwargs` (the servo gains it was
tuned with). A learner can steer it between control steps: ``set_command({"target_speed": v, ...})`` with
the names of :attr:`BalancedGait.command_names` (docs/balanced_gait.md).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from baselines import ground_sensing, stride
from baselines._joint_space import JointSpace, env_reader
from baselines._observations import FixedPolicy
from baselines._settings import check_number
from baselines.balance import Legs, lean_target
from baselines.body_reading import BodyObservation, BodyReading
from baselines.gait_gains import (  # noqa: F401  (the settings' old home: re-exported)
    HUMAN_STRIDE_GAINS,
    ICE_GAINS,
    SERVO_KD,
    SERVO_KP,
    SLIPPERY_GAINS,
    BalancedGaitGains,
)
from baselines.gait_state import (
    GAIT_ROWS,
    SPEED_INTEGRAL,
    STANCE,
    STATE_TIME,
    SWING_STATE,
    T,
    advance,
    stand,
    walking,
    weight_shift,
)
from baselines.kinematics import LEFT, RIGHT, LegChain, heading_frame, wrap_angle
from baselines.push_recovery import PushRecovery, recovery_of
from humanoid_walk_env import pd_servos

#: Rows of the controller's state per env (SB3's ``state``): the gait's (``baselines.gait_state``), then the
#: ground-sensing law's (``baselines.ground_sensing.SENSE_ROWS``, zeros without the law).
STATE_SIZE = GAIT_ROWS + ground_sensing.SENSE_ROWS


class BalancedGait(FixedPolicy):
    """SIMBICON-style balance and walking for ``HumanoidWalk-v1`` in ``control="pd"``, no aid.

    ``predict`` takes one observation or a batch (a VecEnv's) and returns the env's actions (targets, then
    torque offsets) and the next ``state``, an array ``(n_envs, STATE_SIZE)``: seconds since the gait began
    (the episode's start, or the ground-sensing law's restart), the stance leg (0 right, 1 left), seconds since
    the legs last swapped (0 while it stands), the swing state (0 lifting, 1 reaching), the speed error's integral
    (m; 0 unless ``k_speed_integral`` is set), then the law's rows (``baselines.ground_sensing``; zeros without
    it). Where ``episode_start`` is True the state restarts; ``predict(obs)`` without a state keeps its own (a
    plain loop walks; call :meth:`reset` between episodes). With states passed, one controller serves any number
    of envs at once: it keeps nothing of an env between calls.

    :param env: the env it acts in (HumanoidWalkEnv in ``control="pd"`` with the humanoid17_v1 body, wrapped
        or not, or a VecEnv of them)
    :param gains: every setting (:class:`BalancedGaitGains`, or a name of :meth:`BalancedGaitGains.named`);
        None: the defaults
    :param target_speed: forward speed to walk at, m/s (> 0); also settable per step (``set_command``);
        None: the gains' ``default_speed``
    :param heading: direction to walk in, rad (0: +x)
    :param sensing: the ground-sensing law (:class:`baselines.ground_sensing.GroundSensing`, a mapping of its
        settings, or True for its defaults; the default): from ``gains`` it switches to :data:`SLIPPERY_GAINS` (or
        :data:`ICE_GAINS` in mid-walk) when it senses the stance foot slide, and never reads the simulator's
        friction. False or None: no law, the ``gains`` throughout (told the ground). It is on or off whatever
        ``gains`` are, so ``gains=BalancedGaitGains()`` is the default controller.
    :param recovery: push recovery (:class:`~baselines.push_recovery.PushRecovery`, a mapping of its settings,
        True for its defaults); None or False: none (it acts only outside the unperturbed walk's envelope). Its
        ``com_height`` left None is the body's (``env.com_height``)
    """

    #: What ``set_command`` takes (a learner's actions): m/s, rad, and offsets (rad) added to the
    #: swing thigh's sagittal and coronal placement angles.
    command_names = ("target_speed", "heading", "step_offset", "step_offset_lateral")

    def __init__(
        self,
        env: gym.Env | VecEnv,
        gains: BalancedGaitGains | str | None = None,
        target_speed: float | None = None,
        heading: float = 0.0,
        sensing: ground_sensing.GroundSensing | Mapping[str, Any] | bool | None = True,
        recovery: PushRecovery | Mapping[str, Any] | bool | None = None,
    ) -> None:
        read = env_reader(env)
        self.recovery = recovery_of(recovery)
        if self.recovery is not None:
            self.recovery = self.recovery.for_body(read("com_height"))  # the capture point's pendulum: this body's
        # Nothing of the simulator's ground is read: the law senses it from the observation.
        self.sensing = ground_sensing.GroundSensing.of(sensing)
        self.gains = _gains_of(gains)
        self.slip_gains, self.ice_gains = SLIPPERY_GAINS, ICE_GAINS  # the law's, on a slip in the first step, later
        if read("control") != "pd":
            raise ValueError(
                f"BalancedGait needs an env with control='pd' (joint servos with torque offsets), got "
                f"{read('control')!r}; make it with gym.make('HumanoidWalk-v1', **BalancedGait.env_kwargs())"
            )
        joints = JointSpace.of(env)
        self.joint_names, self.observation_names, self.dt = joints.joint_names, joints.observation_names, joints.dt
        self._n_obs, self._state_shape = len(self.observation_names), (STATE_SIZE,)
        self._body = BodyObservation(joints)
        self.chain = LegChain.of(read("joint_origins"), read("base_inertial_position"))
        self._leg_length = self.chain.leg_length
        kp = pd_servos.joint_gains("gains.kp", self.gains.kp, self.joint_names)
        kd = pd_servos.joint_gains("gains.kd", self.gains.kd, self.joint_names)
        limits = np.asarray(read("torque_limits"), dtype=np.float64)
        self._legs = Legs(self.joint_names, kp, kd, limits, self._body.mid, self._body.half)
        self.target_speed, self.heading, self.step_offset, self.step_offset_lateral = 1.0, 0.0, 0.0, 0.0
        speed = self.gains.default_speed if target_speed is None else target_speed
        self.set_command({"target_speed": speed, "heading": heading})
        if not (np.allclose(read("pd_kp"), kp) and np.allclose(read("pd_kd"), kd)):
            message = "the env's servo gains (pd_kp, pd_kd) differ from the gains' kp, kd, with which the controller"
            warnings.warn(f"{message} was tuned: make the env with BalancedGait.env_kwargs(gains)", stacklevel=2)
        self._own_state: np.ndarray | None = None  # a plain loop's (predict(obs) with no state)
        self._warned = False

    @staticmethod
    def env_kwargs(gains: BalancedGaitGains | None = None) -> dict[str, Any]:
        """The env arguments this controller was tuned with: ``gym.make("HumanoidWalk-v1", **kwargs)``.

        :param gains: the gains whose servo settings to use (default: :class:`BalancedGaitGains`)
        """
        g = gains if gains is not None else BalancedGaitGains()
        return {"control": "pd", "pd_kp": dict(g.kp), "pd_kd": dict(g.kd), "balance_assist": False}

    def set_command(self, command: Mapping[str, float]) -> None:
        """Change what it does from the next control step on (no restart).

        :param command: any of :attr:`command_names`: ``target_speed`` (m/s, in (0, 3]), ``heading`` (rad),
            ``step_offset`` and ``step_offset_lateral`` (rad, |offset| <= 0.5, added to the swing
            thigh's placement angles: negative ``step_offset`` reaches further forward)
        :raises ValueError: an unknown name or a bad value, naming it
        """
        if not isinstance(command, Mapping):
            raise ValueError(f"command must be a mapping name -> value, got {command!r}")
        bounds = {"target_speed": (0.0, 3.0, True), "heading": (None, None, False)}
        for name, value in command.items():
            if name not in self.command_names:
                raise ValueError(f"command: unknown name {name!r}; allowed: {list(self.command_names)}")
            low, high, above = bounds.get(name, (-0.5, 0.5, False))
            check_number(value, f"command {name}", low=low, high=high, above=above)
        for name, value in command.items():
            setattr(self, name, float(value))

    def gains_for(self, mode: float) -> BalancedGaitGains:
        """The settings of a ground-sensing mode: the grip settings (0), the slip settings (1), the ice settings (2)."""
        return (self.gains, self.slip_gains, self.ice_gains)[int(mode)]

    def phase(self, state: np.ndarray) -> float:
        """The gait's phase in [0, 1) for a state ``predict`` returned (first env): 0-0.5 while the right
        leg stands, 0.5-1 while the left does, each half by its time in swing (``max_swing_seconds``)."""
        s = np.asarray(state, dtype=np.float64).reshape(-1, STATE_SIZE)[0]
        g = self.gains_for(s[GAIT_ROWS + ground_sensing.MODE])  # the law's settings of the moment
        half = min(s[STATE_TIME] / g.max_swing_seconds, 0.999) * 0.5
        return (0.5 * s[STANCE] + half) % 1.0

    def reset(self) -> None:
        """Forget the state a plain loop's ``predict(obs)`` kept (call it at each new episode)."""
        self._own_state = None

    def _kept_state(self, n: int, episode_start: np.ndarray | None) -> np.ndarray | None:
        if episode_start is None and self._own_state is not None and self._own_state.shape[0] == n:
            if not self._warned:
                warnings.warn("BalancedGait.predict(obs) without state keeps its own; call reset() at each new "
                              "episode", stacklevel=3)  # fmt: skip
                self._warned = True
            return self._own_state
        return None

    def _keep(self, new_states: np.ndarray, episode_start: np.ndarray | None) -> None:
        if episode_start is None:  # a plain loop: predict(obs)
            self._own_state = new_states.copy()

    def _act_batch(self, batch: np.ndarray, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        actions = np.empty((len(batch), 2 * len(self.joint_names)), dtype=np.float32)
        new_states = np.empty_like(states)
        for i, o in enumerate(batch):
            actions[i], new_states[i] = self._step(self._body.read(o), states[i])
        return actions, new_states

    # ---------------------------------------------------------------- one env, one control step
    def _step(self, body: BodyReading, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sense the ground (if on), then act with the settings and speed of the law's mode."""
        gait, rows = s[:GAIT_ROWS].copy(), s[GAIT_ROWS:].copy()
        gains, speed = self.gains, self.target_speed
        if self.sensing is not None:
            clock = float(gait[T]), int(gait[STANCE]), float(gait[STATE_TIME])
            g = self.gains_for(rows[ground_sensing.MODE])
            if ground_sensing.observe(self.sensing, rows, self.chain, body, clock, g, self.heading, self.dt):
                gait[:] = 0.0  # stand again, both feet down, then the weight shift and the first step
            modes = (self.gains, self.slip_gains, self.ice_gains)
            gains, speed = ground_sensing.settings(self.sensing, rows, modes, speed)
        action, gait_next = self._act(body, gait, gains, speed)
        return action, np.concatenate([gait_next, rows])

    def _act(self, body: BodyReading, s: np.ndarray, g: BalancedGaitGains, speed: float):
        """The action and the gait's next rows for one observation, with settings ``g`` and target ``speed``."""
        s_next = s.copy()
        s_next[T] = s[T] + self.dt
        targets, offsets = self._legs.hold(body.q)
        heading_error = wrap_angle(body.yaw - self.heading)
        lean = lean_target(g, speed)
        if walking(g, s[T]):
            self._walk(body, s, s_next, g, speed, (targets, offsets), lean, heading_error)
        else:  # stand, then shift the weight over the left foot (the first stance) with both feet down
            shift = weight_shift(g, s[T])
            errors = body.roll - shift * g.shift_roll, body.pitch - lean * shift, heading_error
            for side in (RIGHT, LEFT):
                self._legs.stance(targets, offsets, body, side, g, errors, self.heading)
            stand(s_next)
        return self._legs.action(g, targets, offsets), s_next

    def _walk(self, body, s, s_next, g, speed, commands, lean, heading_error) -> None:
        """A walking step: the swing's timing, the stance leg's balance, the swing leg's placement."""
        targets, offsets = commands
        v = heading_frame(self.heading, body.velocity[0], body.velocity[1])
        stance, state_time, integral = int(s[STANCE]), s[STATE_TIME] + self.dt, s[SPEED_INTEGRAL]
        d, adj = self._offset_and_recovery(body, stance, v, speed)
        lift = stride.lift_seconds(g, v[1], speed, self.dt)
        if g.k_speed_integral != 0.0:
            integral = s_next[SPEED_INTEGRAL] = stride.integrate_speed(g, integral, v[0], speed, self.dt)
        if adj is not None:
            lift = max(lift + adj.lift, self.dt)
            if adj.touchdown and state_time >= self.recovery.touchdown_after:
                lift = 0.0  # set the swing foot down now: the other leg steps next
        stance, state_time, swing_state, swapped = advance(g, stance, state_time, s[SWING_STATE], lift, body.contact)
        if swapped:
            d, adj = self._offset_and_recovery(body, stance, v, speed)
        s_next[STANCE], s_next[STATE_TIME], s_next[SWING_STATE] = stance, state_time, swing_state
        swing, k = 1 - stance, int(swing_state)
        gain, lean_back = (1.0, 0.0) if adj is None else (adj.torso_gain, adj.lean)
        errors = gain * body.roll, gain * (body.pitch - lean - lean_back), heading_error
        self._legs.stance(targets, offsets, body, stance, g, errors, self.heading)
        if g.stance_push != 0.0 and state_time >= g.stance_push_after:
            self._legs.push_off(targets, stance, g.stance_push)  # late stance: push off (toe down)
        steer = self.step_offset, self.step_offset_lateral
        angles = stride.placement(g, k, swing, d, v, speed, integral, steer, self._leg_length, adj)
        if state_time < g.double_seconds:  # double support: the trailing leg stays down and pushes off
            self._legs.bear(targets, swing, g, g.push_off)
        else:
            self._legs.swing(targets, body, swing, g, angles, k, heading_error)
        if g.swing_comp > 0.0:
            self._legs.take_back_swing(targets, offsets, body.q, swing, g.swing_comp)

    def _offset_and_recovery(self, body: BodyReading, stance: int, v: tuple, speed: float):
        """The centre of mass's offset (ahead, left) from the stance ankle in the heading frame, and the push
        recovery's adjustment (None inside the unperturbed walk's envelope, or without recovery)."""
        ankle = self.chain.ankle_from_com(body.rotation, body.joints, stance)  # stance ankle minus COM, world
        ahead, left = heading_frame(self.heading, ankle[0], ankle[1])
        d = -ahead, -left
        if self.recovery is None:
            return d, None
        return d, self.recovery.assess(v[0] - speed, v[1], d[1], stance == LEFT)


def _gains_of(gains: BalancedGaitGains | str | None) -> BalancedGaitGains:
    """The ``gains`` argument made settings: a name of :meth:`BalancedGaitGains.named`, an instance, or None."""
    g = BalancedGaitGains.named(gains) if isinstance(gains, str) else gains
    g = BalancedGaitGains() if g is None else g
    if not isinstance(g, BalancedGaitGains):
        raise ValueError(f"gains must be a BalancedGaitGains or a name, got {type(g).__name__}")
    return g
