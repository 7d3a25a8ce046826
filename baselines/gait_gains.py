"""Every setting of BalancedGait in one frozen dataclass, and the named sets that were tuned (default, slippery,
ice, the human stride)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

from baselines._settings import check_fields
from humanoid_walk_env import pd_servos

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
        positive, unit = (0.0, None, True), (0.0, 1.0)
        ranges = {name: positive for name in ("swing_seconds", "max_swing_seconds", "default_speed")}
        ranges |= {name: unit for name in ("swing_comp", "hip_damping_cancel", "speed_integral_behind")}
        for name in ("stand_seconds", "shift_seconds", "double_seconds", "kd_torso", "kd_heading",
                     "stance_push_after", "step_width", "speed_integral_limit", "kp", "kd"):  # fmt: skip
            ranges[name] = (0.0, None)
        check_fields(self, ranges, flags=("use_hip_yaw",))

    @classmethod
    def human_stride(cls) -> BalancedGaitGains:
        """The human stride: longer, slower steps whose length and swing time grow with the target
        speed (default 1.4 m/s), a torso that leans more with speed. Chosen by name only: the defaults stay the
        short quick steps learners were trained over (docs/balanced_gait.md, "The human stride")."""
        return HUMAN_STRIDE_GAINS

    @classmethod
    def for_friction(cls, friction: float) -> BalancedGaitGains:
        """The tuned settings for a ground a user knows: :data:`SLIPPERY_GAINS` below a contact friction of 0.5
        (``HumanoidWalkSlippery-v1``, 0.1), the defaults above it (``HumanoidWalk-v1``, 1.0). A helper for
        being told (``BalancedGait(env, gains=BalancedGaitGains.for_friction(f), sensing=False)``); BalancedGait
        never calls it: with ``sensing`` on (the default) it senses the ground (``baselines.ground_sensing``).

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


