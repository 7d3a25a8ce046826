# SAC defaults in rl-baselines3-zoo's format (one entry per env id), read by baselines.sb3 and the CLI.
# SAC acts on the env's continuous joint targets (Box), like PPO. The plain entries are SB3's defaults with a
# replay buffer the size of the budget and a small net: not tuned for the humanoid.
HumanoidWalk-v0: &humanoid
  n_timesteps: !!float 1e5
  policy: 'MlpPolicy'
  n_envs: 1
  env_kwargs:
    balance_assist: true
  buffer_size: 100000
  learning_starts: 1000
  batch_size: 256
  train_freq: 1
  gradient_steps: 1
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0

HumanoidWalkSlippery-v0:
  <<: *humanoid

# v1: the env's default of no aid (--env-kwargs balance_assist:true adds it).
HumanoidWalk-v1: &humanoid_v1
  <<: *humanoid
  env_kwargs:
    balance_assist: false

HumanoidWalkSlippery-v1:
  <<: *humanoid_v1

# A residual over BalancedGait with no aid (issue 18; examples/residual_learning_curve.py --algo sac):
# `humanoid-walk train --algo sac --env HumanoidWalk-v1 --yaml-entry HumanoidWalk-v1-residual`. The env and
# reward as ppo.yml's HumanoidWalk-v1-residual (0.15 x residual over BalancedGait, speed tracking at 1.5 m/s,
# fall penalty 5, VecNormalize on the observations only); SAC: 5,000 random steps first, batch 256, one
# gradient step every 2 steps of the 2-env VecEnv (4 transitions), [64, 64], log_std_init -1. The buffer holds
# the whole budget.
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
  normalize: {norm_obs: true, norm_reward: false}
  buffer_size: 300000
  learning_starts: 5000
  batch_size: 256
  train_freq: 2
  gradient_steps: 1
  policy_kwargs:
    net_arch: [64, 64]
    log_std_init: -1.0

HumanoidWalkSlippery-v1-residual:
  <<: *residual
  env_wrapper:
    - baselines.residual.wrap_residual:
        scale: 0.15
        smoothing: 0.0
        reward: {target_speed: 0.8, fall_penalty: 5.0, energy_weight: 0.0}

# From scratch on v2 (no controller, no demonstrations, no aid; v2's defaults): `humanoid-walk train --algo sac
# --env HumanoidWalk-v2 --yaml-entry HumanoidWalk-v2-scratch`. rl-zoo3's SAC settings for the Bullet humanoids
# (buffer 1M, batch 256, gamma 0.99, tau 0.02, one gradient step per env step, 10,000 random steps first,
# [400, 300]) on one env; VecNormalize on the observations. Measured in docs/from_scratch.md.
HumanoidWalk-v2-scratch: &scratch
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  n_envs: 1
  normalize: {norm_obs: true, norm_reward: false}
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 256
  learning_rate: !!float 7.3e-4
  gamma: 0.99
  tau: 0.02
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
  policy_kwargs:
    net_arch: [400, 300]
    log_std_init: -3.0

HumanoidWalk-v2: *scratch

HumanoidWalkSlippery-v2: *scratch
