# BalancedGait (baselines/balanced_gait.py): a fixed controller, no training. It walks with no aid in
# control="pd" with the servo gains it was tuned with; these env_kwargs are BalancedGait.env_kwargs()
# (tests/test_balanced_gait.py keeps them equal). Other keys go to BalancedGait: target_speed, heading,
# gains (a mapping of BalancedGaitGains fields).
HumanoidWalk-v1: &balanced
  env_kwargs:
    balance_assist: false
    control: pd
    pd_kp: {hip_y: 900.0, hip_x: 700.0, hip_z: 300.0, knee: 800.0, ankle_y: 300.0, ankle_x: 200.0, abdomen: 600.0, shoulder: 100.0, elbow: 60.0}
    pd_kd: {hip_y: 60.0, hip_x: 50.0, hip_z: 20.0, knee: 50.0, ankle_y: 20.0, ankle_x: 15.0, abdomen: 40.0, shoulder: 10.0, elbow: 6.0}
  target_speed: 1.0

HumanoidWalkSlippery-v1:
  <<: *balanced
