# The hand-coded gait (baselines/hand_coded_gait.py): a fixed open-loop controller, no training. Its YAML
# holds only what the task needs: on the v0 body the open-loop gait falls within about a second without
# the torso aid, so its v0 entries ask for it (kp 1500 N m, the env's default level; docs/balance_aid.md).
# With no entry (v1) the env's own default holds: no aid.
HumanoidWalk-v0: &humanoid
  env_kwargs:
    balance_assist: true

HumanoidWalkSlippery-v0:
  <<: *humanoid
