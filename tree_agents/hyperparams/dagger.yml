# DAgger hyperparameters in rl-baselines3-zoo's format (one entry per env id). The student acts on the env's own
# observation, with no controller wrapper: at run time (enjoy, compare, robustness) nothing but its net acts.
# n_timesteps counts labelled control steps; a round is steps_per_round of them; in round i the teacher acts
# with probability beta_decay ** i (round 0: behaviour cloning's data). The student keeps the best round of a
# greedy evaluation on eval_seeds (never the held-out seeds). The student's net (256-256 tanh, standardised
# inputs inside the policy) is tree_agents.dagger.student_policy_kwargs.
HumanoidWalk-v1: &humanoid_v1
  n_timesteps: !!float 2e5
  policy: 'MlpPolicy'
  n_envs: 1
  teacher: 'balanced-gait'
  steps_per_round: 20000
  beta_decay: 0.5
  n_epochs: 30
  batch_size: 512
  learning_rate: !!float 1e-3
  eval_seeds: [500, 501, 502]
  env_kwargs: &balanced_env
    # BalancedGait.env_kwargs(): pd servos, no aid (tests/test_dagger.py keeps them equal)
    balance_assist: false
    control: pd
    pd_kp: {hip_y: 680.0, hip_x: 528.9, hip_z: 226.7, knee: 871.2, ankle_y: 218.4, ankle_x: 145.6, abdomen: 600.0, shoulder: 100.0, elbow: 60.0}
    pd_kd: {hip_y: 45.33, hip_x: 37.78, hip_z: 15.11, knee: 54.45, ankle_y: 14.56, ankle_x: 10.92, abdomen: 40.0, shoulder: 10.0, elbow: 6.0}

# The student of the shipped residual walker (BalancedGait plus its PPO correction): a controller-free walker
# of its speed. `humanoid-walk train --algo dagger --env HumanoidWalk-v1 --yaml-entry HumanoidWalk-v1-residual`
HumanoidWalk-v1-residual:
  <<: *humanoid_v1
  teacher: {residual: {folder: pretrained/ppo/HumanoidWalk-v1_2}}

HumanoidWalkSlippery-v1:
  <<: *humanoid_v1

# v2 as registered is BalancedGait's env (pd servos with its gains, no aid): the same settings, no env_kwargs.
HumanoidWalk-v2: &humanoid_v2
  <<: *humanoid_v1
  env_kwargs: {}

HumanoidWalkSlippery-v2:
  <<: *humanoid_v2
