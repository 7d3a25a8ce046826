# NNDelayedQ hyperparameters in rl-baselines3-zoo's format (one entry per env id).
# The env is the plain env (env_wrapper: no action wrapper): NNDelayedQ acts with the env's own joint action and
# trains in its own decision env (tree_agents.nn_delayed_q.training_env), the hand-coded gait as teacher on v0;
# one decision per decision_interval control steps (v0: 1, each 60 Hz control step, the paper's rate). n_timesteps covers both phases: imitation_fraction of it for imitating the gait
# (less if the nets reach imitation_threshold first), the rest for the delayed Q-learner.
# These are the paper's settings but for the two measured fixes at the end (net_output: target and
# phase_encoding: sincos: the nets alone then walk at 1.23 m/s where the paper's drift to 0.07, see the
# README); `--hyperparams net_output:step phase_encoding:linear` gives the paper's agent. The options are
#   phase_encoding: sincos          (the nets see sin/cos of the phase: no jump at the cycle's wrap)
#   coordinated: true               (one Q over the 3^6 joint scale choices)
#   lean_thresholds: [-0.1, 0.1]    (the torso's pitch in the Q-state)
#   net_output: target              (nets give the gait's target at a phase, from the phase alone; the
#                                    step is a difference of two phases, so the targets cannot drift)
#   imitation: dagger               (phase 1 on-policy: dagger_rounds rounds, the nets drive with probability
#                                    1 - beta_decay**i in round i, the teacher labels every state; default plain)
# The balance aid is on, as for the other agents of the comparison: without it the gait itself falls
# within about a second, and so does everything that imitates it.
HumanoidWalk-v0: &humanoid
  n_timesteps: !!float 3e4
  policy: 'NNDelayedQPolicy'
  env_wrapper: []
  coordinated: false
  decision_interval: 1
  env_kwargs:
    balance_assist: true
  learning_rate: 0.1
  gamma: 0.95
  delay: 10
  exploration_initial_eps: 0.2
  exploration_final_eps: 0.02
  exploration_fraction: 0.5
  imitation_fraction: 0.3
  imitation_threshold: 0.02
  imitation_learning_rate: 0.01
  imitation_chunk_size: 500
  imitation_gradient_steps: 200
  hidden_sizes: [9, 3]
  phase_encoding: 'sincos'
  net_output: 'target'
  phase_bin_steps: 10

HumanoidWalkSlippery-v0:
  <<: *humanoid

# v1 (body humanoid17_v1), no aid: the teacher is BalancedGait (teacher: balanced, its commands the decisions).
# Phase 1: nets (32-16 sigmoid, the balance inputs and the command) learn its pd targets and torque offsets
# of the six sagittal joints, its state machine still the clock; phase 2: delayed Q picks its command every 10
# control steps from the "sustainable" set (command 0 = BalancedGait's default, i.e. the nets unchanged), under
# WalkingReward with 100 for a fall, and q_init 30 below for the other commands: phase 2 keeps the nets where no
# command has earned more (docs/learners_unaided.md). n_timesteps counts decisions.
HumanoidWalk-v1: &humanoid_v1
  <<: *humanoid
  n_timesteps: !!float 3e3
  env_wrapper:
    - humanoid_walk_env.wrappers.WalkingReward: {target_speed: 1.5, fall_penalty: 100.0}
  coordinated: null
  teacher: balanced
  commands: sustainable
  decision_interval: 10
  env_kwargs: &balanced_env
    # BalancedGait.env_kwargs() (tests/test_learners_unaided.py keeps them equal): pd servos, no aid
    balance_assist: false
    control: pd
    pd_kp: {hip_y: 680.0, hip_x: 528.9, hip_z: 226.7, knee: 871.2, ankle_y: 218.4, ankle_x: 145.6, abdomen: 600.0, shoulder: 100.0, elbow: 60.0}
    pd_kd: {hip_y: 45.33, hip_x: 37.78, hip_z: 15.11, knee: 54.45, ankle_y: 14.56, ankle_x: 10.92, abdomen: 40.0, shoulder: 10.0, elbow: 6.0}
  hidden_sizes: [32, 16]
  net_inputs: 'balance'
  # 0.7 and 600: 2,100 decisions (21,000 examples) of imitation with 600 Adam steps per chunk; with 0.6 and 300 at
  # 2,000 decisions the nets' held-out error stayed at 10-19% and they fell within 1.5 s (docs/learners_unaided.md)
  imitation_fraction: 0.7
  imitation_chunk_size: 3000
  imitation_gradient_steps: 600
  delay: 3
  gamma: 0.9
  q_init: [0.0, -30.0, -30.0, -30.0]

HumanoidWalkSlippery-v1:
  <<: *humanoid_v1
  env_wrapper:
    - humanoid_walk_env.wrappers.WalkingReward: {target_speed: 0.8, fall_penalty: 100.0}
