algo: dagger
env_id: HumanoidWalk-v1
policy: MlpPolicy
n_timesteps: 200000.0
env_wrapper: null
env_kwargs:
  balance_assist: false
  control: pd
  pd_kp:
    hip_y: 680.0
    hip_x: 528.9
    hip_z: 226.7
    knee: 871.2
    ankle_y: 218.4
    ankle_x: 145.6
    abdomen: 600.0
    shoulder: 100.0
    elbow: 60.0
  pd_kd:
    hip_y: 45.33
    hip_x: 37.78
    hip_z: 15.11
    knee: 54.45
    ankle_y: 14.56
    ankle_x: 10.92
    abdomen: 40.0
    shoulder: 10.0
    elbow: 6.0
n_envs: 1
seed: 2
teacher: balanced-gait
steps_per_round: 20000
beta_decay: 0.5
n_epochs: 30
batch_size: 512
learning_rate: 0.001
eval_seeds:
- 500
- 501
- 502
