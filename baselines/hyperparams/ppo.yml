# PPO defaults in rl-baselines3-zoo's format (one entry per env id), read by baselines.sb3 and the CLI.
# PPO acts on the env's continuous joint targets (Box) with the balance aid; to give it the discrete
# posture set of DQN and the tree agent instead, override env_wrapper with
#   [{humanoid_walk_env.wrappers.PostureActions: {decision_interval: 5}}]
# n_timesteps counts agent steps (here control steps): 100,000, the prototype's budget.
HumanoidWalk-v0: &humanoid
  n_timesteps: !!float 1e5
  policy: 'MlpPolicy'
  n_envs: 1
  env_kwargs:
    balance_assist: true
  n_steps: 1024
  batch_size: 64
  n_epochs: 10
  learning_rate: !!float 3e-4
  gamma: 0.95
  gae_lambda: 0.9
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0

HumanoidWalkSlippery-v0:
  <<: *humanoid

# Weaning off the balance aid (docs/balance_aid.md): `humanoid-walk train --algo ppo --yaml-entry
# HumanoidWalk-v0-weaning --vec-env subproc`. What a Humanoid user would give PPO: a reward for
# staying up (healthy_reward 2 per control step), a small control cost, 2 envs, longer rollouts, a
# wider net; the aid starts at kp 1500 and AssistCurriculum lowers it by 0.75 per stage whenever 5
# episodes at the level average >= 600 control steps and >= 0.5 m/s (and >= 0.7 of the level's best).
HumanoidWalk-v0-weaning:
  <<: *humanoid
  n_timesteps: !!float 6e5
  n_envs: 2
  env_kwargs:
    balance_assist: true
    healthy_reward: 2.0
    ctrl_cost_weight: 0.01
  n_steps: 2048
  gamma: 0.99
  gae_lambda: 0.95
  policy_kwargs:
    net_arch: [128, 128]
    log_std_init: -1.0
  assist_curriculum:
    factor: 0.75
    min_episode_length: 600
    min_velocity: 0.5
    velocity_fraction: 0.7
    window: 5
    floor: 50
    patience: 60000
    collapse_length: 150

# v1 (body humanoid17_v1): the same settings, not yet tuned for the new body, but with the env's default
# of no aid (v1 is the body built to walk without it; --env-kwargs balance_assist:true adds it).
HumanoidWalk-v1: &humanoid_v1
  <<: *humanoid
  env_kwargs:
    balance_assist: false

HumanoidWalkSlippery-v1:
  <<: *humanoid_v1

# A residual over BalancedGait with no aid (issue 18; examples/residual_learning_curve.py's settings):
# `humanoid-walk train --algo ppo --env HumanoidWalk-v1 --yaml-entry HumanoidWalk-v1-residual`.
# The env action is clip(BalancedGait's action + 0.15 x residual) (baselines.residual.wrap_residual: the
# observation gets BalancedGait's phase appended), the reward WalkingReward's speed tracking at 1.5 m/s with a
# fall penalty of 5, VecNormalize on the observations only (rl-zoo3's normalize key; its statistics are saved as
# <run>/<env>/vecnormalize.pkl and loaded by enjoy, compare and ladder). SB3's PPO defaults but n_steps 1024,
# batch_size 256, n_epochs 5, [64, 64] and log_std_init -1, over 2 envs. env_kwargs are BalancedGait.env_kwargs()
# (control="pd" with its servo gains, no aid), the same on both grounds.
HumanoidWalk-v1-residual: &residual
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  n_envs: 2
  env_kwargs:
    balance_assist: false
    control: pd
    pd_kp: {hip_y: 680.0, hip_x: 528.9, hip_z: 226.7, knee: 871.2, ankle_y: 218.4, ankle_x: 145.6, abdomen: 600.0, shoulder: 100.0, elbow: 60.0}
    pd_kd: {hip_y: 45.33, hip_x: 37.78, hip_z: 15.11, knee: 54.45, ankle_y: 14.56, ankle_x: 10.92, abdomen: 40.0, shoulder: 10.0, elbow: 6.0}
  env_wrapper:
    - baselines.residual.wrap_residual:
        scale: 0.15
        smoothing: 0.0
        reward: {target_speed: 1.5, fall_penalty: 5.0, energy_weight: 0.0}
        controller_kwargs: {gains: default, sensing: false}  # told (no ground sensing), as the shipped v1 walkers were trained
  normalize: {norm_obs: true, norm_reward: false}
  n_steps: 1024
  batch_size: 256
  n_epochs: 5
  learning_rate: !!float 3e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0

# The slippery ground (friction 0.1): the reward's target is 0.8 m/s (BalancedGait alone walks 0.30-0.34 there).
# BalancedGait is told the ground by this configuration (gains: slippery and sensing: false: SLIPPERY_GAINS from the
# first step), as the shipped walker pretrained/ppo/HumanoidWalkSlippery-v1_1 was trained; without them, it senses.
HumanoidWalkSlippery-v1-residual:
  <<: *residual
  env_wrapper:
    - baselines.residual.wrap_residual:
        scale: 0.15
        smoothing: 0.0
        reward: {target_speed: 0.8, fall_penalty: 5.0, energy_weight: 0.0}
        controller_kwargs: {gains: slippery, sensing: false}

# The same with the residual's reach ramped from 0.05 to 0.15 over the first half of training
# (baselines.residual_schedule.ResidualScaleSchedule, an SB3 callback named by rl-zoo3's callback key).
# Not measured yet against the fixed 0.15.
HumanoidWalk-v1-residual-ramp:
  <<: *residual
  callback:
    - baselines.residual_schedule.ResidualScaleSchedule: {start: 0.05, end: 0.15, fraction: 0.5}

# From scratch on v2 (no controller, no demonstrations, no aid; v2's defaults: pd servos with the tuned gains, the
# walking task): `humanoid-walk train --algo ppo --env HumanoidWalk-v2 --yaml-entry HumanoidWalk-v2-scratch`.
# rl-zoo3's settings for the Bullet humanoids, scaled to a 2-core machine: VecNormalize on observations and
# rewards, 4 envs of 512 steps (2,048 per update), 10 epochs of batch 256, gamma 0.99, GAE 0.95, [256, 256],
# log_std_init -1 (an initial std of 0.37 on normalised joint targets: uniform-random targets make the pd servos
# flail at about 17 kW). Measured in docs/from_scratch.md.
HumanoidWalk-v2-scratch: &scratch
  n_timesteps: !!float 1e6
  policy: 'MlpPolicy'
  n_envs: 4
  normalize: {norm_obs: true, norm_reward: true}
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  learning_rate: !!float 3e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
  max_grad_norm: 0.5
  policy_kwargs:
    net_arch: [256, 256]
    log_std_init: -1.0

HumanoidWalk-v2: *scratch

HumanoidWalkSlippery-v2: *scratch
