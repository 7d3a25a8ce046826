source: python examples/residual_learning_curve.py --seed 3 --steps 200000 --target-speed 1.8 --scale 0.25
model: best_model.zip
statistics: best_vecnormalize.pkl
kept_at:
  steps: 200000
  mean_distance: 21.207
  distances: 21.56 20.64 21.42
