# NNDelayedQ hyperparameters in rl-baselines3-zoo's format (one entry per env id).
# The env is wrapped in ScaledControllerActions with the hand-coded gait as teacher
# (tree_agents.nn_delayed_q.make_env.wrap_for_nn_delayed_q): one agent step is one 60 Hz control step,
# the paper's rate. n_timesteps covers both phases: imitation_fraction of it for imitating the gait
# (less if the nets reach imitation_threshold first), the rest for the delayed Q-learner.
# These are the paper's settings but for the two measured fixes at the end (net_output: target and
# phase_encoding: sincos: the nets alone then walk at 1.23 m/s where the paper's drift to 0.07, see the
# README); `--hyperparams net_output:step phase_encoding:linear` gives the paper's agent. The options are
#   phase_encoding: sincos          (the nets see sin/cos of the phase: no jump at the cycle's wrap)
#   coordinated: true               (under env_wrapper: one Q over the 3^6 joint scale choices)
#   lean_thresholds: [-0.1, 0.1]    (the torso's pitch in the Q-state)
#   net_output: target              (nets give the gait's target at a phase, from the phase alone; the
#                                    step is a difference of two phases, so the targets cannot drift)
# The balance aid is on, as for the other agents of the comparison: without it the gait itself falls
# within about a second, and so does everything that imitates it.
HumanoidWalk-v0: &humanoid
  n_timesteps: !!float 3e4
  policy: 'NNDelayedQPolicy'
  env_wrapper:
    - tree_agents.nn_delayed_q.make_env.wrap_for_nn_delayed_q:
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

# v1 (body humanoid17_v1): the same settings, not yet tuned for the new body.
HumanoidWalk-v1:
  <<: *humanoid

HumanoidWalkSlippery-v1:
  <<: *humanoid
