source: >-
  DAgger("MlpPolicy", make_vec_env("HumanoidWalk-v1", n_envs=1, seed=0, env_kwargs=BalancedGait.env_kwargs()),
  teacher="balanced-gait", seed=0) with dagger.yml's HumanoidWalk-v1 settings (20,000 labels per round, beta 0.5 ** i,
  30 epochs, eval_seeds 500-502), torch on 1 thread; the student of round 4 (100,000 labels), the best of rounds 0-4
  by the student's greedy walk on the evaluation seeds (17.48 m, no fall); curve.csv has every round
model: HumanoidWalk-v1.zip
statistics: null
kept_at:
  round: 4
  labels: 100000
  eval_seeds: [500, 501, 502]
  mean_distance: 17.48
