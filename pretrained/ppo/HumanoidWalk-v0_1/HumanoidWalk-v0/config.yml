algo: ppo
env_id: HumanoidWalk-v0
policy: MlpPolicy
n_timesteps: 600000.0
env_wrapper: null
env_kwargs:
  balance_assist: true
  healthy_reward: 2.0
  ctrl_cost_weight: 0.01
  assist_kp: 200.0
  assist_kd: 20.0
  assist_kp_yaw: 40.0
  assist_kd_yaw: 4.0
n_envs: 2
assist_curriculum:
  factor: 0.75
  min_episode_length: 600
  min_velocity: 0.5
  velocity_fraction: 0.7
  window: 5
  floor: 50
  patience: 60000
  collapse_length: 150
n_steps: 2048
batch_size: 64
n_epochs: 10
learning_rate: 0.0003
gamma: 0.99
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.0
policy_kwargs:
  net_arch:
  - 128
  - 128
  log_std_init: -1.0
assist_reached:
  final_kp: 150.16937255859375
  lowest_walking_kp: 200.225830078125
  start_kp: 1500.0
  stages: 8
trained_from:
  env_kwargs:
    balance_assist: true
    healthy_reward: 2.0
    ctrl_cost_weight: 0.01
assist_ladder:
  lowest_walking_kp: 200.0
  lowest_walking_mgh: 0.56
  distance_m: 27.6
  note: 'docs/balance_aid.md: 3 greedy episodes per level, full 1000 steps'
