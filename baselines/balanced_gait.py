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

import dataclasses
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from baselines import ground_sensing
from baselines._observations import observation_batch
from baselines.push_recovery import PushRecovery, recovery_of
from humanoid_walk_env import pd_servos
from humanoid_walk_env.walk_env import JOINT_VELOCITY_SCALE

#: Rows of the controller's state per env (SB3's ``state``): see :meth:`BalancedGait.predict`; the gait's
#: five, then the ground-sensing law's (``baselines.ground_sensing.SENSE_ROWS``, zeros without the law).
_CORE = 5
STATE_SIZE = _CORE + ground_sensing.SENSE_ROWS
_T, _STANCE, _STATE_TIME, _SWING_STATE, _SPEED_INTEGRAL = range(_CORE)
_RIGHT, _LEFT = 0, 1
_SIDES = ("right", "left")


#: The env's servo gains the controller was tuned with, by joint-name part (N*m/rad, N*m*s/rad): one set,
#: kept in the env's servo module (``humanoid_walk_env.pd_servos.TUNED_KP``, ``TUNED_KD``).
SERVO_KP = pd_servos.TUNED_KP
SERVO_KD = pd_servos.TUNED_KD


@dataclass(frozen=True)
class BalancedGaitGains:
    """Every setting of :class:`BalancedGait` (radians, seconds, metres, N*m unless said otherwise).

    :param default_speed: the target speed (m/s) when ``BalancedGait`` is given none
    :param swing_seconds: duration of swing state 0 (knee lifting)
    :param swing_extend: extra state-0 time per m/s of lateral speed above ``swing_extend_above``, s/(m/s)
    :param swing_extend_above: lateral speed (m/s) from which the swing lengthens
    :param max_swing_seconds: a swing ends by this time even without contact
    :param stand_seconds: standing still at the start before the first step
    :param shift_seconds: then the weight shifts onto the first stance foot (the left) for this long
    :param shift_roll: torso roll during the weight shift (positive leans left)
    :param double_seconds: after each swap the trailing leg stays down this long (double support)
    :param push_off: its extra ankle_y (toe down) meanwhile
    :param swing_hip: sagittal swing-thigh world angle theta0 (negative: forward), states 0 and 1
    :param swing_hip_lateral: coronal swing-thigh world angle outward, states 0 and 1
    :param c_d: sagittal placement gain on the offset, rad/m
    :param c_v: sagittal placement gain on the velocity error, rad/(m/s)
    :param c_d_lateral: coronal placement gain on the offset, rad/m
    :param c_v_lateral: coronal placement gain on the velocity, rad/(m/s)
    :param swing_knee: swing knee targets, states 0 and 1 (negative is flexion)
    :param stance_knee: stance knee target
    :param swing_ankle: swing foot's world pitch, states 0 and 1 (negative: toe up)
    :param stance_ankle: stance ankle_y target relative to the stance knee's (positive: toe down)
    :param lean: torso pitch target at zero speed (positive leans forward)
    :param lean_per_speed: extra torso pitch per m/s of target speed, rad/(m/s)
    :param k_torso: the stance hip's correction per radian of torso error (pitch and roll)
    :param kd_torso: torso damping through the stance hip's offset, N*m*s/rad
    :param hip_damping_cancel: share of the stance hip servo's damping cancelled by its offset (the servo
        damps the leg turning under the body as well as the torso), 0..1
    :param k_heading: the stance hip_z's correction per radian of heading error
    :param kd_heading: heading damping through the stance hip_z's offset, N*m*s/rad
    :param swing_comp: share of the swing hip's servo torque the stance hip takes back (SIMBICON's
        tau_stance = -tau_torso - tau_swing), 0..1
    :param swing_hip_per_speed: the stride law: the swing thigh reaches further forward by this much per m/s
        of target speed (rad/(m/s)), so the step grows with speed
    :param swing_seconds_per_speed: ... and swing state 0 lasts this much longer per m/s of target speed
        (s/(m/s); negative: shorter)
    :param stance_push: late-stance push-off: extra stance ankle_y (toe down, rad) once the stance leg has
        stood ``stance_push_after`` seconds, until it lifts
    :param stance_push_after: seconds into stance at which ``stance_push`` starts
    :param step_width: the swing foot aims this far (m) from the body's midline (half of it outward from the
        hip line): feet on two lines, not one
    :param k_speed_integral: integral speed term: the swing thigh reaches further by this much per metre that
        the walk has run ahead of the target speed (rad/m), so the commanded speed is what it walks
    :param speed_integral_limit: the integral's bound (m, either way), so a fall or a start-up does not wind it up
    :param speed_integral_behind: the share of that bound the integral may reach behind the target (0..1): 0 lets
        it only brake a walk that runs ahead (slow commands), so it never quickens the steps of a fast one
    :param use_hip_yaw: hold the heading with hip_z; False holds hip_z at 0 (the body as if it had no hip
        yaw: what the joint buys is measured this way)
    :param kp: servo stiffness by joint-name part, N*m/rad (``env_kwargs`` gives it to the env)
    :param kd: servo damping by joint-name part, N*m*s/rad
    """

    default_speed: float = 1.0
    swing_seconds: float = 0.103
    swing_extend: float = 0.3
    swing_extend_above: float = 0.3
    max_swing_seconds: float = 0.6
    double_seconds: float = 0.02793
    push_off: float = 0.0
    stand_seconds: float = 0.2
    shift_seconds: float = 0.3
    shift_roll: float = 0.0
    swing_hip: tuple[float, float] = (-0.55, -0.35)
    swing_hip_lateral: tuple[float, float] = (-0.07478, -0.07803)
    c_d: float = 0.1065
    c_v: float = 0.1623
    c_d_lateral: float = 0.5289
    c_v_lateral: float = 0.216
    swing_knee: tuple[float, float] = (-1.1, -0.15)
    stance_knee: float = -0.1373
    swing_ankle: tuple[float, float] = (-0.1385, -0.3294)
    stance_ankle: float = 0.06131
    lean: float = -0.06952
    lean_per_speed: float = 0.05
    k_torso: float = 1.067
    kd_torso: float = 43.44
    hip_damping_cancel: float = 0.4146
    k_heading: float = 1.226
    kd_heading: float = 13.88
    swing_comp: float = 0.0
    swing_hip_per_speed: float = 0.0
    swing_seconds_per_speed: float = 0.0
    stance_push: float = 0.0
    stance_push_after: float = 0.0
    step_width: float = 0.0
    k_speed_integral: float = 0.0
    speed_integral_limit: float = 0.5
    speed_integral_behind: float = 1.0
    use_hip_yaw: bool = True
    kp: Mapping[str, float] = dataclasses.field(default_factory=lambda: dict(SERVO_KP))
    kd: Mapping[str, float] = dataclasses.field(default_factory=lambda: dict(SERVO_KD))

    def __post_init__(self) -> None:
        if not isinstance(self.use_hip_yaw, bool):
            raise ValueError(f"BalancedGaitGains.use_hip_yaw must be True or False, got {self.use_hip_yaw!r}")
        for f in dataclasses.fields(self):
            if f.name == "use_hip_yaw":
                continue
            value = getattr(self, f.name)
            values = value.values() if isinstance(value, Mapping) else (value if isinstance(value, tuple) else (value,))
            for v in values:
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise ValueError(f"BalancedGaitGains.{f.name} must hold finite numbers, got {value!r}")
        for name in ("swing_seconds", "max_swing_seconds", "default_speed"):
            if getattr(self, name) <= 0:
                raise ValueError(f"BalancedGaitGains.{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("stand_seconds", "shift_seconds", "double_seconds", "kd_torso", "kd_heading",
                     "stance_push_after", "step_width", "speed_integral_limit"):  # fmt: skip
            if getattr(self, name) < 0:
                raise ValueError(f"BalancedGaitGains.{name} must be >= 0, got {getattr(self, name)!r}")
        for name in ("swing_comp", "hip_damping_cancel", "speed_integral_behind"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"BalancedGaitGains.{name} must be in [0, 1], got {getattr(self, name)!r}")
        for name in ("kp", "kd"):
            if any(v < 0 for v in getattr(self, name).values()):
                raise ValueError(f"BalancedGaitGains.{name} must be >= 0, got {getattr(self, name)!r}")


    @classmethod
    def human_stride(cls) -> BalancedGaitGains:
        """The human stride (issue 20): longer, slower steps whose length and swing time grow with the target
        speed (default 1.4 m/s), a torso that leans more with speed. Chosen by name only: the defaults stay the
        short quick steps learners were trained over (docs/balanced_gait.md, "The human stride")."""
        return HUMAN_STRIDE_GAINS

    @classmethod
    def for_friction(cls, friction: float) -> BalancedGaitGains:
        """The tuned settings for a ground a user knows: :data:`SLIPPERY_GAINS` below a contact friction of 0.5
        (``HumanoidWalkSlippery-v1``, 0.1), the defaults above it (``HumanoidWalk-v1``, 1.0). A helper for
        being told (``BalancedGait(env, gains=BalancedGaitGains.for_friction(f))``); BalancedGait never calls
        it: with no ``gains`` it senses the ground (``baselines.ground_sensing``).

        :param friction: the ground's friction coefficient (the env's ``ground_friction``)
        """
        return SLIPPERY_GAINS if friction < 0.5 else cls()

    @classmethod
    def named(cls, name: str) -> BalancedGaitGains:
        """A named setting, for configuration files: ``"default"``, ``"slippery"`` (:data:`SLIPPERY_GAINS`) or
        ``"human_stride"``.

        :raises ValueError: another name, naming ``gains``
        """
        named = {"default": cls(), "slippery": SLIPPERY_GAINS, "human_stride": HUMAN_STRIDE_GAINS}
        if name not in named:
            raise ValueError(f"gains: unknown name {name!r}; allowed: {sorted(named)}")
        return named[name]


#: Settings tuned on friction 0.1 (a local search from the defaults, seeds 0-2 of HumanoidWalkSlippery-v1):
#: slower (0.5 m/s), shorter swings, a backward lean, stronger lateral placement. Every field but the servo
#: gains (one set for both grounds) is written out, so a change of the defaults leaves it as measured.
SLIPPERY_GAINS = BalancedGaitGains(
    default_speed=0.5, swing_seconds=0.103, swing_extend=0.0, swing_extend_above=0.3, max_swing_seconds=0.4271,
    double_seconds=0.02793, push_off=0.0,
    stand_seconds=0.2, shift_seconds=0.3, shift_roll=0.0, swing_hip=(-0.55, -0.35),
    swing_hip_lateral=(-0.07478, -0.07803), c_d=0.1065, c_v=0.1312, c_d_lateral=0.6971, c_v_lateral=0.3138,
    swing_knee=(-1.1, -0.15), stance_knee=-0.1373, swing_ankle=(0.002912, -0.503), stance_ankle=0.06131,
    lean=-0.1448, lean_per_speed=0.05, k_torso=1.067, kd_torso=43.44, hip_damping_cancel=0.3514,
    k_heading=1.196, kd_heading=14.51, swing_comp=0.0, use_hip_yaw=True,
    kp=dict(SERVO_KP), kd=dict(SERVO_KD),
)  # fmt: skip


#: For a slip sensed in mid-walk (the ground-sensing law, ``baselines.ground_sensing``): ``SLIPPERY_GAINS`` with
#: longer swings, more placement on the offset and a stiffer, more toe-down stance, for the seconds in which the
#: body still moves at about 1 m/s onto ice; found by a local search on the ice (friction 0.1 from 5 s to 10 s,
#: reset seeds 0-9 of HumanoidWalk-v1). Friction 0.1 from the start keeps ``SLIPPERY_GAINS`` (these fall there).
ICE_GAINS = dataclasses.replace(
    SLIPPERY_GAINS, max_swing_seconds=0.4881, c_d=0.158, stance_knee=-0.1453, stance_ankle=0.1408,
)  # fmt: skip


#: The human stride (:meth:`BalancedGaitGains.human_stride`): swing time and reach grow with the target speed;
#: found by a separable CMA-ES from an earlier local search's result (examples/stride_search.py cmaes,
#: docs/balanced_gait.md), on reset seeds 100-104, which the evaluation leaves out.
HUMAN_STRIDE_GAINS = BalancedGaitGains(
    default_speed=1.4, swing_seconds=0.1288, swing_seconds_per_speed=0.07295, max_swing_seconds=0.6009,
    double_seconds=0.02831, swing_hip=(-0.4784, -0.2265), swing_hip_per_speed=0.1689, c_d=0.2629, c_v=0.2206,
    c_d_lateral=0.461, c_v_lateral=0.2195, swing_knee=(-1.194, -0.15), stance_knee=-0.1358,
    swing_ankle=(-0.3682, -0.1878), stance_ankle=0.03603, lean=-0.06674, lean_per_speed=0.1353, k_torso=1.057,
    kd_torso=41.1, hip_damping_cancel=0.3318,
)  # fmt: skip


# ------------------------------------------------------------------------------------------ kinematics
@dataclass(frozen=True)
class _LegChain:
    """The frames of the forward kinematics, from the env's ``joint_origins`` and ``base_inertial_position``
    (humanoid17_v1: torso origin -> abdomen joint -> hip joint -> knee joint -> ankle_y joint), metres."""

    torso_com: np.ndarray  # the torso's inertial frame (the observed base position), torso frame
    abdomen: np.ndarray  # the abdomen joint, torso frame
    hip: dict[int, np.ndarray]  # the hip joints from the abdomen joint, per side
    knee: dict[int, np.ndarray]  # the knee from the hip
    ankle: np.ndarray  # the ankle_y joint from the knee (the same on both sides)

    @classmethod
    def of(cls, origins: Mapping[str, np.ndarray], torso_com: np.ndarray) -> _LegChain:
        def link(a: str, b: str) -> np.ndarray:
            # Rounded as the origins are (the asset's lengths are given to 0.1 mm): no float-difference bits.
            return np.round(np.asarray(origins[b], dtype=np.float64) - np.asarray(origins[a], dtype=np.float64), 9)

        ankles = {link(f"{side}_knee", f"{side}_ankle_y").tobytes() for side in _SIDES}
        if len(ankles) != 1:
            raise ValueError("BalancedGait needs a body whose shins are alike (joint_origins of the knees and ankles)")
        return cls(
            torso_com=np.asarray(torso_com, dtype=np.float64),
            abdomen=np.asarray(origins["abdomen_y"], dtype=np.float64),
            hip={side: link("abdomen_y", f"{name}_hip_x") for side, name in enumerate(_SIDES)},
            knee={side: link(f"{name}_hip_x", f"{name}_knee") for side, name in enumerate(_SIDES)},
            ankle=link("right_knee", "right_ankle_y"),
        )


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _ankle_from_com(chain: _LegChain, torso_rotation: np.ndarray, q: Mapping[str, float], side: int) -> np.ndarray:
    """The ankle minus the torso's centre of mass, world frame (m), from the joint angles."""
    name = _SIDES[side]
    mirror = 1.0 if side == _RIGHT else -1.0  # the left hip_x and hip_z axes point the other way
    r = torso_rotation
    p = r @ (chain.abdomen - chain.torso_com)
    r = r @ _ry(q["abdomen_y"])
    p = p + r @ chain.hip[side]
    r = r @ _rx(mirror * q[f"{name}_hip_x"]) @ _rz(mirror * q[f"{name}_hip_z"]) @ _ry(q[f"{name}_hip_y"])
    p = p + r @ chain.knee[side]
    r = r @ _ry(-q[f"{name}_knee"])
    return p + r @ chain.ankle


def _rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    return _rz(yaw) @ _ry(pitch) @ _rx(roll)


# ------------------------------------------------------------------------------------------ controller
_NEEDED_OBS = (
    "torso_roll", "torso_pitch", "torso_yaw", "torso_vx", "torso_vy", "torso_wx", "torso_wy", "torso_wz",
    "left_foot_contact", "right_foot_contact",
)  # fmt: skip
_LEG = ("hip_x", "hip_z", "hip_y", "knee", "ankle_y", "ankle_x")


class BalancedGait:
    """SIMBICON-style balance and walking for ``HumanoidWalk-v1`` in ``control="pd"``, no aid.

    ``predict`` takes one observation or a batch (a VecEnv's) and returns the env's actions (targets, then
    torque offsets) and the next ``state``, an array ``(n_envs, STATE_SIZE)``: seconds since the gait began
    (the episode's start, or the ground-sensing law's restart), the stance leg (0 right, 1 left), seconds in the
    current swing state, the swing state (0, 1), the speed error's integral (m; 0 unless ``k_speed_integral``
    is set), then the law's rows (``baselines.ground_sensing``; zeros without it). Where
    ``episode_start`` is True the state restarts; ``predict(obs)`` without a state keeps its own (a plain
    loop walks; call :meth:`reset` between episodes).

    :param env: the env it acts in (HumanoidWalkEnv in ``control="pd"`` with the humanoid17_v1 body, wrapped
        or not, or a VecEnv of them)
    :param gains: every setting (:class:`BalancedGaitGains`, or a name of :meth:`BalancedGaitGains.named`);
        None: the defaults with the ground-sensing law, which switches to :data:`SLIPPERY_GAINS` when it senses
        the stance foot slide (``baselines.ground_sensing``). It never reads the simulator's friction.
    :param target_speed: forward speed to walk at, m/s (> 0); also settable per step (``set_command``);
        None: the gains' ``default_speed``
    :param heading: direction to walk in, rad (0: +x)
    :param sensing: the ground-sensing law (:class:`baselines.ground_sensing.GroundSensing`, a mapping of its
        settings, True or False); None: on when ``gains`` is None, off when gains are given (told)
    :param recovery: push recovery (:class:`~baselines.push_recovery.PushRecovery`, a mapping of its settings,
        True for its defaults); None or False: none (it acts only outside the unperturbed walk's envelope)
    """

    #: What ``set_command`` takes (a learner's actions): m/s, rad, and offsets (rad) added to the
    #: swing thigh's sagittal and coronal placement angles.
    command_names = ("target_speed", "heading", "step_offset", "step_offset_lateral")

    def __init__(
        self,
        env: gym.Env | VecEnv,
        gains: BalancedGaitGains | None = None,
        target_speed: float | None = None,
        heading: float = 0.0,
        sensing: ground_sensing.GroundSensing | Mapping[str, Any] | bool | None = None,
        recovery: PushRecovery | Mapping[str, Any] | bool | None = None,
    ) -> None:
        read = _reader(env)
        self.recovery = recovery_of(recovery)
        # Nothing of the simulator's ground is read: with no gains, the law senses it from the observation.
        self.sensing = ground_sensing.GroundSensing.of(gains is None if sensing is None else sensing)
        self.gains = BalancedGaitGains.named(gains) if isinstance(gains, str) else gains
        self.gains = BalancedGaitGains() if self.gains is None else self.gains
        if not isinstance(self.gains, BalancedGaitGains):
            raise ValueError(f"gains must be a BalancedGaitGains or a name, got {type(self.gains).__name__}")
        self.slip_gains = SLIPPERY_GAINS  # what the law switches to on a slip in the first step
        self.ice_gains = ICE_GAINS  # ... and on one in mid-walk
        control = read("control")
        if control != "pd":
            raise ValueError(
                f"BalancedGait needs an env with control='pd' (joint servos with torque offsets), got {control!r}; "
                "make it with gym.make('HumanoidWalk-v1', **BalancedGait.env_kwargs())"
            )
        self.joint_names: tuple[str, ...] = tuple(read("joint_names"))
        self.observation_names: tuple[str, ...] = tuple(read("observation_names"))
        missing = [f"{s}_{j}" for s in _SIDES for j in _LEG if f"{s}_{j}" not in self.joint_names]
        missing += [n for n in _NEEDED_OBS if n not in self.observation_names]
        if missing or "abdomen_y" not in self.joint_names:
            raise ValueError(f"BalancedGait needs the humanoid17_v1 body (HumanoidWalk-v1); missing {missing}")
        self.dt = float(read("dt"))
        self._lower = np.asarray(read("joint_lower"), dtype=np.float64)
        self._upper = np.asarray(read("joint_upper"), dtype=np.float64)
        self._mid = 0.5 * (self._upper + self._lower)
        self._half = 0.5 * (self._upper - self._lower)
        self._limits = np.asarray(read("torque_limits"), dtype=np.float64)
        self._n = len(self.joint_names)
        self._n_obs = len(self.observation_names)
        self._j = {name: i for i, name in enumerate(self.joint_names)}
        self._o = {name: self.observation_names.index(name) for name in _NEEDED_OBS}
        self._q0 = _block(self.observation_names, [f"{name}_pos" for name in self.joint_names])
        self._qd0 = _block(self.observation_names, [f"{name}_vel" for name in self.joint_names])
        self._qd_scale = 1.0 / JOINT_VELOCITY_SCALE  # the observation's joint speeds are scaled by the env
        self._chain = _LegChain.of(read("joint_origins"), read("base_inertial_position"))
        self._leg_length = float(np.linalg.norm(self._chain.knee[_RIGHT] + self._chain.ankle))  # hip to ankle
        self._kp = _by_name(self.gains.kp, self.joint_names, "gains.kp")
        self._kd = _by_name(self.gains.kd, self.joint_names, "gains.kd")
        self.target_speed = 1.0
        self.heading = 0.0
        self.step_offset = 0.0
        self.step_offset_lateral = 0.0
        speed = self.gains.default_speed if target_speed is None else target_speed
        self.set_command({"target_speed": speed, "heading": heading})
        env_kp, env_kd = read("pd_kp"), read("pd_kd")
        if not (np.allclose(env_kp, self._kp) and np.allclose(env_kd, self._kd)):
            warnings.warn(
                "the env's servo gains (pd_kp, pd_kd) differ from the gains' kp, kd, with which the controller was "
                "tuned: make the env with BalancedGait.env_kwargs(gains)",
                stacklevel=2,
            )
        self._own_state: np.ndarray | None = None
        self._warned = False

    # ---------------------------------------------------------------- the env it needs
    @staticmethod
    def env_kwargs(gains: BalancedGaitGains | None = None) -> dict[str, Any]:
        """The env arguments this controller was tuned with: ``gym.make("HumanoidWalk-v1", **kwargs)``.

        :param gains: the gains whose servo settings to use (default: :class:`BalancedGaitGains`)
        """
        g = gains if gains is not None else BalancedGaitGains()
        return {"control": "pd", "pd_kp": dict(g.kp), "pd_kd": dict(g.kd), "balance_assist": False}

    # ---------------------------------------------------------------- what a learner steers
    def set_command(self, command: Mapping[str, float]) -> None:
        """Change what it does from the next control step on (no restart).

        :param command: any of :attr:`command_names`: ``target_speed`` (m/s, > 0), ``heading`` (rad),
            ``step_offset`` and ``step_offset_lateral`` (rad, |offset| <= 0.5, added to the swing
            thigh's placement angles: negative ``step_offset`` reaches further forward)
        :raises ValueError: an unknown name or a bad value, naming it
        """
        if not isinstance(command, Mapping):
            raise ValueError(f"command must be a mapping name -> value, got {command!r}")
        for name, value in command.items():
            if name not in self.command_names:
                raise ValueError(f"command: unknown name {name!r}; allowed: {list(self.command_names)}")
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
                raise ValueError(f"command {name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ValueError(f"command {name} must be finite, got {value!r}")
            if name == "target_speed" and not 0.0 < value <= 3.0:
                raise ValueError(f"command target_speed must be in (0, 3] m/s, got {value!r}")
            if name.startswith("step_offset") and abs(value) > 0.5:
                raise ValueError(f"command {name} must be within [-0.5, 0.5] rad, got {value!r}")
        for name, value in command.items():
            setattr(self, name, float(value))

    def phase(self, state: np.ndarray) -> float:
        """The gait's phase in [0, 1) for a state ``predict`` returned (first env): 0-0.5 while the right
        leg stands, 0.5-1 while the left does, each half by its time in swing (``max_swing_seconds``)."""
        s = np.asarray(state, dtype=np.float64).reshape(-1, STATE_SIZE)[0]
        g = ground_sensing.gains_of(self, s[_CORE + ground_sensing.MODE])  # the law's settings of the moment
        half = min(s[_STATE_TIME] / g.max_swing_seconds, 0.999) * 0.5
        return (0.5 * s[_STANCE] + half) % 1.0

    def reset(self) -> None:
        """Forget the state a plain loop's ``predict(obs)`` kept (call it at each new episode)."""
        self._own_state = None

    # ---------------------------------------------------------------- SB3 policy interface
    def predict(
        self,
        observation: np.ndarray,
        state: np.ndarray | None = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The next action for one observation ``(obs_dim,)`` or a batch ``(n_envs, obs_dim)``.

        :param observation: the env's observation(s)
        :param state: the states the previous call returned (None: a new episode, or, without
            ``episode_start``, the state this object kept from its last call)
        :param episode_start: per env, True where an episode begins
        :param deterministic: unused (the controller is deterministic)
        :return: actions (targets then offsets, normalised) and the next states
        """
        batch, single = observation_batch(observation, self._n_obs)
        n = batch.shape[0]
        plain_loop = state is None and episode_start is None
        if plain_loop and self._own_state is not None and self._own_state.shape[0] == n:
            if not self._warned:
                warnings.warn(
                    "BalancedGait.predict(obs) without state keeps its own; call reset() at each new episode",
                    stacklevel=2,
                )
                self._warned = True
            states = self._own_state
        elif state is None:
            states = np.zeros((n, STATE_SIZE))
        else:
            states = np.array(state, dtype=np.float64).reshape(n, STATE_SIZE)
        if episode_start is not None:
            states[np.asarray(episode_start, dtype=bool).reshape(n)] = 0.0
        actions = np.empty((n, 2 * self._n), dtype=np.float32)
        new_states = np.empty_like(states)
        for i in range(n):
            if self.sensing is None:
                actions[i], new_states[i, :_CORE] = self._act(batch[i], states[i, :_CORE])
                new_states[i, _CORE:] = states[i, _CORE:]
            else:
                actions[i], new_states[i] = ground_sensing.act_sensing(self, batch[i], states[i], _CORE)
        if plain_loop:
            self._own_state = new_states.copy()
        return (actions[0] if single else actions), new_states

    # ---------------------------------------------------------------- one env, one control step
    def _act(self, o: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        g = self.gains
        j = self._j
        ix = self._o
        q = self._mid + o[self._q0 : self._q0 + self._n] * self._half
        qd = o[self._qd0 : self._qd0 + self._n] * self._qd_scale
        qn = dict(zip(self.joint_names, q))
        roll, pitch, yaw = o[ix["torso_roll"]], o[ix["torso_pitch"]], o[ix["torso_yaw"]]
        wx, wy, wz = o[ix["torso_wx"]], o[ix["torso_wy"]], o[ix["torso_wz"]]
        contact = (o[ix["right_foot_contact"]] > 0.5, o[ix["left_foot_contact"]] > 0.5)
        t, stance, state_time, swing_state, speed_integral = s
        stance = int(stance)
        swing = 1 - stance
        s_next = s.copy()
        s_next[_T] = t + self.dt

        # The heading frame: x along the heading, y to its left.
        ch, sh = math.cos(self.heading), math.sin(self.heading)
        vx_w, vy_w = o[ix["torso_vx"]], o[ix["torso_vy"]]
        v_fwd, v_lat = ch * vx_w + sh * vy_w, -sh * vx_w + ch * vy_w
        rot = _rotation(roll, pitch, yaw)
        ankle = _ankle_from_com(self._chain, rot, qn, stance)  # stance ankle minus COM, world
        d_fwd = -(ch * ankle[0] + sh * ankle[1])  # COM ahead of the stance ankle
        d_lat = -(-sh * ankle[0] + ch * ankle[1])  # COM left of the stance ankle
        heading_error = _wrap(yaw - self.heading)

        targets = q.copy()  # a joint not set below keeps its angle (the servo holds it where it is)
        offsets = np.zeros(self._n)
        targets[j["abdomen_y"]] = 0.0
        for arm in ("right_shoulder1", "left_shoulder1", "right_elbow", "left_elbow"):
            if arm in j:
                targets[j[arm]] = 0.0

        walking = t >= g.stand_seconds + g.shift_seconds
        lean = g.lean + g.lean_per_speed * self.target_speed
        if not walking:
            # Stand, then shift the weight over the left foot (the first stance) with both feet down.
            shift = 0.0 if t < g.stand_seconds else min(1.0, (t - g.stand_seconds) / max(g.shift_seconds, 1e-9))
            for side in (_RIGHT, _LEFT):
                self._stance_leg(targets, offsets, q, qd, side, roll, pitch, roll - shift * g.shift_roll,
                                 pitch - lean * shift, heading_error, (wx, wy, wz))  # fmt: skip
            s_next[_STANCE] = _LEFT
            s_next[_STATE_TIME] = 0.0
            s_next[_SWING_STATE] = 0.0
        else:
            state_time = state_time + self.dt
            adj = self._recovery_step(v_fwd, v_lat, d_lat, stance)  # None inside the unperturbed walk's envelope
            # A sideways push (fast lateral motion) lengthens the lift, so the foot is not set down too soon.
            lift = g.swing_seconds + g.swing_extend * max(0.0, abs(v_lat) - g.swing_extend_above)
            if g.swing_seconds_per_speed != 0.0:
                lift = max(lift + g.swing_seconds_per_speed * self.target_speed, self.dt)
            if g.k_speed_integral != 0.0:
                limit = g.speed_integral_limit
                low = -limit * g.speed_integral_behind
                speed_integral = min(max(speed_integral + (v_fwd - self.target_speed) * self.dt, low), limit)
                s_next[_SPEED_INTEGRAL] = speed_integral
            if adj is not None:
                lift = max(lift + adj.lift, self.dt)
                if adj.touchdown and state_time >= self.recovery.touchdown_after:
                    lift = 0.0  # set the swing foot down now: the other leg steps next
            if swing_state == 0 and state_time >= lift:
                swing_state = 1
            touched = contact[swing] and swing_state == 1
            if touched or state_time >= g.max_swing_seconds:
                stance, swing = swing, stance
                state_time, swing_state = 0.0, 0
                ankle = _ankle_from_com(self._chain, rot, qn, stance)
                d_fwd = -(ch * ankle[0] + sh * ankle[1])
                d_lat = -(-sh * ankle[0] + ch * ankle[1])
                adj = self._recovery_step(v_fwd, v_lat, d_lat, stance)
            s_next[_STANCE], s_next[_STATE_TIME], s_next[_SWING_STATE] = stance, state_time, swing_state
            k = int(swing_state)
            w = (wx, wy, wz)
            if adj is None:
                self._stance_leg(targets, offsets, q, qd, stance, roll, pitch, roll, pitch - lean, heading_error, w)
            else:
                errors = adj.torso_gain * roll, adj.torso_gain * (pitch - lean - adj.lean)
                self._stance_leg(targets, offsets, q, qd, stance, roll, pitch, *errors, heading_error, w)
            if g.stance_push != 0.0 and state_time >= g.stance_push_after:
                targets[j[f"{_SIDES[stance]}_ankle_y"]] += g.stance_push  # late stance: push off (toe down)
            # Swing thigh's world angles, SIMBICON's placement law, in the heading frame.
            outward = -1.0 if swing == _RIGHT else 1.0
            sagittal = g.swing_hip[k] + self.step_offset - g.c_d * d_fwd - g.c_v * (v_fwd - self.target_speed)
            lateral = outward * g.swing_hip_lateral[k] + self.step_offset_lateral + g.c_d_lateral * d_lat
            lateral += g.c_v_lateral * v_lat
            if g.swing_hip_per_speed != 0.0 or g.k_speed_integral != 0.0:
                # The stride law: longer steps at higher speed; a walk running ahead reaches further (slows).
                sagittal -= g.swing_hip_per_speed * self.target_speed + g.k_speed_integral * speed_integral
            if g.step_width != 0.0:
                # The swing foot half the width out from the hip line: an angle over the leg's length.
                lateral -= outward * 0.5 * g.step_width / self._leg_length
            if adj is not None:  # the capture point's shift beyond the envelope's
                sagittal, lateral = max(sagittal + adj.sagittal, -adj.max_reach), lateral + adj.lateral
            if state_time < g.double_seconds:
                # Double support: the trailing leg stays down and pushes off before it lifts.
                name = _SIDES[swing]
                targets[j[f"{name}_knee"]] = g.stance_knee
                targets[j[f"{name}_ankle_y"]] = g.stance_knee + g.stance_ankle + g.push_off
                targets[j[f"{name}_ankle_x"]] = 0.0
            else:
                self._swing_leg(targets, q, swing, sagittal, lateral, k, roll, pitch, heading_error)
            if g.swing_comp > 0.0:
                name = _SIDES[swing]
                tau_swing = self._kp[j[f"{name}_hip_y"]] * (targets[j[f"{name}_hip_y"]] - q[j[f"{name}_hip_y"]])
                offsets[j[f"{_SIDES[stance]}_hip_y"]] -= g.swing_comp * tau_swing

        if not g.use_hip_yaw:
            targets[j["right_hip_z"]] = targets[j["left_hip_z"]] = 0.0
            offsets[j["right_hip_z"]] = offsets[j["left_hip_z"]] = 0.0
        action = np.empty(2 * self._n, dtype=np.float32)
        action[: self._n] = np.clip((targets - self._mid) / self._half, -1.0, 1.0)
        action[self._n :] = np.clip(offsets / self._limits, -1.0, 1.0)
        return action, s_next

    def _recovery_step(self, v_fwd: float, v_lat: float, d_lat: float, stance: int):
        if self.recovery is None:
            return None
        return self.recovery.assess(v_fwd - self.target_speed, v_lat, d_lat, stance == _LEFT)

    def _stance_leg(self, targets, offsets, q, qd, side, roll, pitch, roll_error, pitch_error, heading_error, w):
        """The stance leg turns the torso (pitch, roll, yaw errors) through its hip; knee and foot hold."""
        g = self.gains
        j = self._j
        name = _SIDES[side]
        mirror = 1.0 if side == _RIGHT else -1.0
        hy, hx, hz = j[f"{name}_hip_y"], j[f"{name}_hip_x"], j[f"{name}_hip_z"]
        # The torso's pitch is the stance thigh's minus the hip's: moving the hip by the error turns the torso.
        targets[hy] = q[hy] + g.k_torso * pitch_error
        targets[hx] = q[hx] + mirror * g.k_torso * roll_error
        targets[hz] = q[hz] + mirror * g.k_heading * heading_error
        # The servo damps the hip's motion, which is mostly the leg turning under the body: cancel that,
        # damp the torso's rotation instead.
        wx, wy, wz = w
        if self.heading != 0.0:
            # The errors are in the heading frame (the torso's yaw follows the heading); the observed rates
            # are in the world frame: turn them into the heading frame, or roll and pitch damping swap at 90
            # degrees. At heading 0 the rates are used as they are (bit for bit as before).
            ch, sh = math.cos(self.heading), math.sin(self.heading)
            wx, wy = ch * wx + sh * wy, -sh * wx + ch * wy
        # (A hip torque turns the pelvis the other way: +tau on hip_y pitches the torso back.)
        c = g.hip_damping_cancel
        offsets[hy] = c * self._kd[hy] * qd[hy] + g.kd_torso * wy
        offsets[hx] = c * self._kd[hx] * qd[hx] + mirror * g.kd_torso * wx
        offsets[hz] = c * self._kd[hz] * qd[hz] + mirror * g.kd_heading * wz
        targets[j[f"{name}_knee"]] = g.stance_knee
        # Joint targets, as SIMBICON's: the ankle's stiffness holds the leg over the foot.
        targets[j[f"{name}_ankle_y"]] = g.stance_knee + g.stance_ankle
        targets[j[f"{name}_ankle_x"]] = 0.0

    def _swing_leg(self, targets, q, side, sagittal, lateral, k, roll, pitch, heading_error):
        g = self.gains
        j = self._j
        name = _SIDES[side]
        mirror = 1.0 if side == _RIGHT else -1.0
        pelvis_pitch = pitch + q[j["abdomen_y"]]
        targets[j[f"{name}_hip_y"]] = sagittal - pelvis_pitch
        targets[j[f"{name}_hip_x"]] = mirror * (lateral - roll)
        targets[j[f"{name}_hip_z"]] = -mirror * heading_error
        knee = g.swing_knee[k]
        targets[j[f"{name}_knee"]] = knee
        # Foot at the state's world pitch, from the thigh's target and the knee's.
        targets[j[f"{name}_ankle_y"]] = g.swing_ankle[k] - sagittal + knee
        targets[j[f"{name}_ankle_x"]] = -lateral  # the foot level: thigh roll plus ankle roll = 0


def _block(names: tuple[str, ...], wanted: list[str]) -> int:
    """Where ``wanted`` starts in the observation (its names in a row, as the env lays them out)."""
    start = names.index(wanted[0]) if wanted[0] in names else -1
    if start < 0 or list(names[start : start + len(wanted)]) != wanted:
        raise ValueError(f"BalancedGait needs the observation to hold {wanted[0]} .. {wanted[-1]} in a row")
    return start


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _by_name(gains: Mapping[str, float], joint_names, what: str) -> np.ndarray:
    out = []
    for joint in joint_names:
        key = next((k for k in gains if k in joint), None)
        if key is None:
            raise ValueError(f"{what}: no key of {sorted(gains)} is part of joint {joint!r}")
        out.append(float(gains[key]))
    return np.asarray(out)


def _reader(env: gym.Env | VecEnv):
    if isinstance(env, VecEnv):
        return lambda name: env.get_attr(name, indices=[0])[0]
    if isinstance(env, gym.Env):
        return env.get_wrapper_attr
    raise ValueError(f"env must be a gymnasium Env or an SB3 VecEnv, got {type(env).__name__}")
