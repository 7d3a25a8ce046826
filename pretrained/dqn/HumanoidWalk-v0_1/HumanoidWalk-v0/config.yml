algo: dqn
env_id: HumanoidWalk-v0
policy: MlpPolicy
n_timesteps: 20000.0
env_wrapper:
- humanoid_walk_env.wrappers.PostureActions:
    step_size: 0.05
    decision_interval: 5
env_kwargs:
  balance_assist: true
  assist_kp: 300.0
  assist_kd: 30.0
  assist_kp_yaw: 60.0
  assist_kd_yaw: 6.0
n_envs: 1
assist_curriculum:
  exploration_boost: 0.2
  boost_steps: 3000
  patience: 30000
  verbose: 1
learning_rate: 0.001
buffer_size: 50000
learning_starts: 1000
batch_size: 64
gamma: 0.9
train_freq: 4
gradient_steps: 1
target_update_interval: 500
exploration_fraction: 0.3
exploration_initial_eps: 0.3
exploration_final_eps: 0.02
policy_kwargs:
  net_arch:
  - 64
  - 64
assist_reached:
  final_kp: 200.225830078125
  lowest_walking_kp: 266.9677734375
  start_kp: 1500.0
  stages: 7
trained_from:
  env_kwargs:
    balance_assist: true
assist_ladder:
  lowest_walking_kp: 300.0
  lowest_walking_mgh: 0.84
  distance_m: 19.3
  note: 'docs/balance_aid.md: 3 greedy episodes per level, full 1000 steps'
