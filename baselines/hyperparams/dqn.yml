# DQN defaults in rl-baselines3-zoo's format (one entry per env id), read by baselines.sb3 and the CLI.
# The action set is the one the prototype found learnable (findings.md): 5 rate-limited postures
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

# v1 (body humanoid17_v1): the same settings, not yet tuned for the new body.
HumanoidWalk-v1:
  <<: *humanoid

HumanoidWalkSlippery-v1:
  <<: *humanoid
