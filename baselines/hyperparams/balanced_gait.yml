# BalancedGait (baselines/balanced_gait.py): a fixed controller, no training. It walks with no aid in
# control="pd" with the servo gains it was tuned with; these env_kwargs are BalancedGait.env_kwargs()
# (tests/test_balanced_gait.py keeps them equal). Other keys go to BalancedGait: target_speed (default: the
# gains' default_speed, 1.0 on friction 1.0, 0.5 on 0.1), heading,
# gains (a mapping of BalancedGaitGains fields).
HumanoidWalk-v1: &balanced
  env_kwargs:
    balance_assist: false
    control: pd
    pd_kp: {hip_y: 680.0, hip_x: 528.9, hip_z: 226.7, knee: 871.2, ankle_y: 218.4, ankle_x: 145.6, abdomen: 600.0, shoulder: 100.0, elbow: 60.0}
    pd_kd: {hip_y: 45.33, hip_x: 37.78, hip_z: 15.11, knee: 54.45, ankle_y: 14.56, ankle_x: 10.92, abdomen: 40.0, shoulder: 10.0, elbow: 6.0}

HumanoidWalkSlippery-v1:
  <<: *balanced
