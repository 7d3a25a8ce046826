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

# v1 (body humanoid17_v1): the same settings, not yet tuned for the new body.
HumanoidWalk-v1:
  <<: *humanoid

HumanoidWalkSlippery-v1:
  <<: *humanoid
