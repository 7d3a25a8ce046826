source: python examples/residual_learning_curve.py --env HumanoidWalkSlippery-v1 --seed 1 --steps 150000 --target-speed 0.8 --scale 0.1
model: best_model.zip
statistics: best_vecnormalize.pkl
kept_at:
  steps: 140000
  mean_distance: 11.224
  distances: 11.29 11.28 11.10
