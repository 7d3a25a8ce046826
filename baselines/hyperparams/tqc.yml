# TQC (sb3-contrib: truncated quantile critics, SAC's successor) in rl-baselines3-zoo's format, read by the CLI.
# From scratch on v2 (no controller, no demonstrations, no aid; v2's defaults): `humanoid-walk train --algo tqc
# --env HumanoidWalk-v2`. rl-zoo3's TQC settings for the MuJoCo/Bullet humanoids (SAC's, with 5 critics of 25
# quantiles, the top 2 per critic dropped) on one env, [256, 256]; VecNormalize on the observations.
# Measured in docs/from_scratch.md.
HumanoidWalk-v2: &scratch
  n_timesteps: !!float 3e5
  policy: 'MlpPolicy'
  n_envs: 1
  normalize: {norm_obs: true, norm_reward: false}
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 256
  learning_rate: !!float 7.3e-4
  gamma: 0.99
  tau: 0.02
  train_freq: 1
  gradient_steps: 1
  top_quantiles_to_drop_per_net: 2
  policy_kwargs:
    net_arch: [256, 256]
    log_std_init: -3.0
    n_critics: 5
    n_quantiles: 25

HumanoidWalk-v2-scratch: *scratch

HumanoidWalkSlippery-v2: *scratch
