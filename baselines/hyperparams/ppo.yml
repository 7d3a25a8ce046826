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
