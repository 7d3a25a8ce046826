source: >-
  DAgger("MlpPolicy", make_vec_env("HumanoidWalk-v1", n_envs=1, seed=0, env_kwargs=BalancedGait.env_kwargs()),
  teacher={"residual": {"folder": "pretrained/ppo/HumanoidWalk-v1_2"}}, seed=0) with dagger.yml's
  HumanoidWalk-v1-residual settings (20,000 labels per round, beta 0.5 ** i, 30 epochs, eval_seeds 500-502),
  `train -n 160000` (8 rounds, 1157 s wall), torch on 1 thread; the student of round 5 (120,000 labels), the best
  of rounds 0-7 by the student's greedy walk on the evaluation seeds (22.28 m, no fall); curve.csv has every round
model: HumanoidWalk-v1.zip
statistics: null
kept_at:
  round: 5
  labels: 120000
  eval_seeds: [500, 501, 502]
  mean_distance: 22.28
