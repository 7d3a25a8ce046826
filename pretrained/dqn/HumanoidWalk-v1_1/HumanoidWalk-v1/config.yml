algo: dqn
env_id: HumanoidWalk-v1
policy: MlpPolicy
n_timesteps: 3000.0
env_wrapper:
- baselines.gait_commands.wrap_gait_commands:
    controller: balanced
    commands:
    - target_speed: 1.0
    - target_speed: 0.7
    - target_speed: 1.3
    - target_speed: 1.6
    decision_interval: 10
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
  healthy_reward: 1.0
n_envs: 1
learning_rate: 0.001
buffer_size: 20000
learning_starts: 300
batch_size: 64
gamma: 0.9
train_freq: 4
gradient_steps: 1
target_update_interval: 250
exploration_fraction: 0.3
exploration_initial_eps: 0.3
exploration_final_eps: 0.02
policy_kwargs:
  net_arch:
  - 64
  - 64
