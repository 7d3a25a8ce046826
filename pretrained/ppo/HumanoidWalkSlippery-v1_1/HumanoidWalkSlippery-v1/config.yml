algo: ppo
env_id: HumanoidWalkSlippery-v1
policy: MlpPolicy
n_timesteps: 150000.0
n_envs: 2
seed: 1
env_wrapper:
- baselines.residual.wrap_residual:
    scale: 0.1
    smoothing: 0.0
    reward:
      target_speed: 0.8
      fall_penalty: 5.0
      energy_weight: 0.0
    controller_kwargs:
      gains: slippery
      sensing: false
env_kwargs:
  control: pd
  pd_kp:
    hip_y: 680.0
    hip_x: 528.9
    hip_z: 226.7
    knee: 871.2
    ankle_y: 218.4
    ankle_x: 145.6
    abdomen: 600.0
    shoulder: 100.0
    elbow: 60.0
  pd_kd:
    hip_y: 45.33
    hip_x: 37.78
    hip_z: 15.11
    knee: 54.45
    ankle_y: 14.56
    ankle_x: 10.92
    abdomen: 40.0
    shoulder: 10.0
    elbow: 6.0
  balance_assist: false
normalize:
  norm_obs: true
  norm_reward: false
n_steps: 1024
batch_size: 256
n_epochs: 5
policy_kwargs:
  net_arch:
  - 64
  - 64
  log_std_init: -1.0
