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

# v1 (body humanoid17_v1): the same settings, not yet tuned for the new body.
HumanoidWalk-v1:
  <<: *humanoid

HumanoidWalkSlippery-v1:
  <<: *humanoid

CartPole-v1:
  n_timesteps: !!float 2e4
  policy: 'TreeQPolicy'
  n_step: 4
  min_samples_leaf: 5
  max_leaves: 512
