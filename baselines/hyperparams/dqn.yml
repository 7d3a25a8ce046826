# DQN defaults in rl-baselines3-zoo's format (one entry per env id), read by baselines.sb3 and the CLI.
# The action set is the one the prototype before the project found learnable: 5 rate-limited postures
# (the gait's key frames and neutral), one decision every 5 control steps, with the balance aid.
# n_timesteps counts decisions: 20,000 x 5 = 100,000 control steps, the prototype's budget.
HumanoidWalk-v0: &humanoid
  n_timesteps: !!float 2e4
  policy: 'MlpPolicy'
  n_envs: 1
  env_kwargs:
    balance_assist: true
  env_wrapper:
    - humanoid_walk_env.wrappers.PostureActions:
        step_size: 0.05
        decision_interval: 5
  learning_rate: !!float 1e-3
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
    net_arch: [64, 64]

HumanoidWalkSlippery-v0:
  <<: *humanoid

# v1 (body humanoid17_v1), no aid: DQN on the tree's actions and reward, BalancedGait's command every 10 control
# steps (baselines.gait_commands.wrap_gait_commands, commands "sustainable": command 0 is BalancedGait's default;
# WalkingReward with 100 for a fall; docs/learners_unaided.md). DQN has no per-action initial value: its floor is
# the action set and the fall penalty.
HumanoidWalk-v1: &humanoid_v1
  <<: *humanoid
  n_timesteps: !!float 3e3
  env_wrapper:
    - baselines.gait_commands.wrap_gait_commands:
        controller: balanced
        commands: sustainable
        decision_interval: 10
        reward: {target_speed: 1.5, fall_penalty: 100.0}
  env_kwargs: &balanced_env
    # BalancedGait.env_kwargs() (tests/test_learners_unaided.py keeps them equal): pd servos, no aid
    balance_assist: false
    control: pd
    pd_kp: {hip_y: 680.0, hip_x: 528.9, hip_z: 226.7, knee: 871.2, ankle_y: 218.4, ankle_x: 145.6, abdomen: 600.0, shoulder: 100.0, elbow: 60.0}
    pd_kd: {hip_y: 45.33, hip_x: 37.78, hip_z: 15.11, knee: 54.45, ankle_y: 14.56, ankle_x: 10.92, abdomen: 40.0, shoulder: 10.0, elbow: 6.0}
  learning_starts: 300
  buffer_size: 20000
  target_update_interval: 250

HumanoidWalkSlippery-v1:
  <<: *humanoid_v1
  env_wrapper:
    - baselines.gait_commands.wrap_gait_commands:
        controller: balanced
        commands: sustainable
        decision_interval: 10
        reward: {target_speed: 0.8, fall_penalty: 100.0}
