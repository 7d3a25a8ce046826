source: >-
  DAgger("MlpPolicy", make_vec_env("HumanoidWalk-v1", n_envs=1, seed=2, env_kwargs=BalancedGait.env_kwargs()),
  teacher="balanced-gait", seed=2) with dagger.yml's HumanoidWalk-v1 settings (20,000 labels per round, beta 0.5 ** i,
  30 epochs, eval_seeds 500-502), `train -n 200000` (10 rounds, 1495 s wall on a shared 2-core machine), torch on 1
  thread; the student of round 7 (160,000 labels), the best of rounds 0-9 by the student's greedy walk on the
  evaluation seeds (17.86 m, no fall); curve.csv has every round. Chosen over the seed-1 run of the same settings
  (its best, round 6: 17.53 m) by the evaluation seeds alone.
model: HumanoidWalk-v1.zip
statistics: null
kept_at:
  round: 7
  labels: 160000
  eval_seeds: [500, 501, 502]
  mean_distance: 17.86
