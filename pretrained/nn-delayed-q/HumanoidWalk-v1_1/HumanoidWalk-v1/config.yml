algo: nn-delayed-q
env_id: HumanoidWalk-v1
policy: NNDelayedQPolicy
n_timesteps: 3000.0
env_wrapper:
- humanoid_walk_env.wrappers.WalkingReward:
    target_speed: 1.5
    fall_penalty: 100.0
teacher: balanced
commands: sustainable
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
n_envs: 1
learning_rate: 0.1
gamma: 0.9
delay: 3
exploration_initial_eps: 0.2
exploration_final_eps: 0.02
exploration_fraction: 0.5
imitation_fraction: 0.7
imitation_threshold: 0.02
imitation_learning_rate: 0.01
imitation_chunk_size: 3000
imitation_gradient_steps: 600
hidden_sizes:
- 32
- 16
phase_encoding: sincos
net_output: target
phase_bin_steps: 10
net_inputs: balance
q_init:
- 0.0
- -30.0
- -30.0
- -30.0
