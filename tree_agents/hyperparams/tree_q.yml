# PartitionTreeQ hyperparameters in rl-baselines3-zoo's format (one entry per env id).
#
# The class defaults are the general agent (n_step 8, min_samples_leaf 5, split_prior 5, replay of
# 10,000 transitions with 4 replayed per step, max_leaves 512; docs/tree_agent.md): CartPole-v1,
# MountainCar-v0 and Acrobot-v1 need no entry. An entry says only what its task needs beyond them:
#
# HumanoidWalk-v0 / HumanoidWalkSlippery-v0:
# - env_wrapper, env_kwargs: the task, not the learner: the 5 rate-limited postures (one decision
#   every 5 control steps) and the balance aid the paper's agent had (kp 1500 N m). Without the aid
#   nothing walks (docs/tree_agent.md).
# - gamma 0.9: the walking reward is dense (forward velocity every control step) and a decision lasts
#   5 control steps; 0.9 is the prototype's measured choice.
# - exploration from 0.3 (not 1.0) down to 0.02 over half the run: at epsilon 1 the posture sequence is
#   noise and the walker stands still, so early data says nothing of walking; measured in the prototype.
# - max_leaves 200: 48 observation dimensions; 200 states bound the memory (200 x 5 actions x 40
#   examples x 48 floats) and the measured runs grow 50-130.
# - n_step 4, split_prior 0, no replay: the rule the humanoid was measured best with. The general
#   defaults (n_step 8, split_prior 5, replay) walk slower here: greedy 0.82 and 0.88 m/s after 100k
#   control steps (seeds 0, 1) against 1.36 and 0.96 with these (docs/tree_agent.md). The v1 entries
#   below inherit them too (docs/learners_unaided.md was measured with them).
# n_timesteps counts agent decisions: 20,000 decisions x 5 = 100,000 control steps.
# The paper's agent: --hyperparams preset:paper (tree_agents.tree_q.presets.PAPER_SETTINGS).
HumanoidWalk-v0: &humanoid
  n_timesteps: !!float 2e4
  policy: 'TreeQPolicy'
  env_wrapper:
    - humanoid_walk_env.wrappers.PostureActions:
        decision_interval: 5
  env_kwargs:
    balance_assist: true
  gamma: 0.9
  exploration_initial_eps: 0.3
  exploration_final_eps: 0.02
  exploration_fraction: 0.5
  max_leaves: 200
  n_step: 4
  split_prior: 0.0
  replay_size: 0

HumanoidWalkSlippery-v0:
  <<: *humanoid

# v1 (body humanoid17_v1), no aid: the tree chooses BalancedGait's command every 10 control steps
# (ControllerCommandActions through baselines.gait_commands.wrap_gait_commands) while BalancedGait's feedback keeps
# the body up (docs/learners_unaided.md). The floor is BalancedGait itself (issue 18):
# - commands "sustainable": command 0 is BalancedGait's own default on either ground; the others are x1.2 its
#   speed, x1.2 with the foot reaching 0.03 rad further forward, and that reach alone (measured on resets 0-2);
# - reward: WalkingReward per control step (speed tracking toward 1.5 m/s, 0.8 on Slippery, so faster pays more
#   up to there) and 100 for a fall, about 15 decisions' worth of walking: with gamma 0.9 a fall must cost more
#   than the few decisions the discount sees;
# - q_init: command 0 starts 30 above the others in every new leaf, so greedy keeps BalancedGait where a
#   command has not earned more (about 10 updates at alpha 0.1).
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
  max_leaves: 50
  q_init: [0.0, -30.0, -30.0, -30.0]

HumanoidWalkSlippery-v1:
  <<: *humanoid_v1
  env_wrapper:
    - baselines.gait_commands.wrap_gait_commands:
        controller: balanced
        commands: sustainable
        decision_interval: 10
        reward: {target_speed: 0.8, fall_penalty: 100.0}
