# PartitionTreeQ hyperparameters in rl-baselines3-zoo's format (one entry per env id).
# n_timesteps counts agent decisions; with PostureActions(decision_interval=5) each is 5 control
# steps, so 20,000 decisions = 100,000 control steps (the prototype's budget in findings.md).
# The paper's agent is the same entry with inherit_q: false and n_step: 1.
HumanoidWalk-v0: &humanoid
  n_timesteps: !!float 2e4
  policy: 'TreeQPolicy'
  env_wrapper:
    - humanoid_walk_env.wrappers.PostureActions:
        decision_interval: 5
  env_kwargs:
    balance_assist: true
  learning_rate: 0.1
  gamma: 0.9
  n_step: 4
  exploration_initial_eps: 0.3
  exploration_final_eps: 0.02
  exploration_fraction: 0.5
  min_samples_split: 20
  min_samples_leaf: 5
  max_leaves: 200
  inherit_q: true

HumanoidWalkSlippery-v0:
  <<: *humanoid

# v1 (body humanoid17_v1), no aid: the tree chooses BalancedGait's target speed every 10 control steps
# (ControllerCommandActions through baselines.gait_commands.wrap_gait_commands: 1.0 = its default, 0.7,
# 1.3, 1.6 m/s) while BalancedGait's feedback keeps the body up (docs/learners_unaided.md).
HumanoidWalk-v1: &humanoid_v1
  <<: *humanoid
  n_timesteps: !!float 3e3
  env_wrapper:
    - baselines.gait_commands.wrap_gait_commands:
        controller: balanced
        decision_interval: 10
  env_kwargs: &balanced_env
    # BalancedGait.env_kwargs() (tests/test_learners_unaided.py keeps them equal): pd servos, no aid
    balance_assist: false
    control: pd
    pd_kp: {hip_y: 680.0, hip_x: 528.9, hip_z: 226.7, knee: 871.2, ankle_y: 218.4, ankle_x: 145.6, abdomen: 600.0, shoulder: 100.0, elbow: 60.0}
    pd_kd: {hip_y: 45.33, hip_x: 37.78, hip_z: 15.11, knee: 54.45, ankle_y: 14.56, ankle_x: 10.92, abdomen: 40.0, shoulder: 10.0, elbow: 6.0}
    # Staying up pays 1 per control step, about what 1 m/s of forward reward pays: without it a fall
    # costs the learner only the few decisions its discount sees.
    healthy_reward: 1.0
  max_leaves: 50

HumanoidWalkSlippery-v1:
  <<: *humanoid_v1

CartPole-v1:
  n_timesteps: !!float 2e4
  policy: 'TreeQPolicy'
  n_step: 4
  min_samples_leaf: 5
  max_leaves: 512
