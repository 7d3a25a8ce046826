source: python examples/residual_learning_curve.py --seed 0 --steps 300000
model: best_model.zip
statistics: best_vecnormalize.pkl
kept_at:
  steps: 260000
  mean_distance: 21.791
  distances: 21.64 21.97 21.77
