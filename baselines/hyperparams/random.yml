# The random actor (baselines/random_agent.py). Its v0 entries run it with the torso aid (kp 1500 N m),
# as the learners of the v0 comparison have it (their YAML entries), so it is their floor at the same aid.
# With no entry (v1) the env's own default holds: no aid.
HumanoidWalk-v0: &humanoid
  env_kwargs:
    balance_assist: true

HumanoidWalkSlippery-v0:
  <<: *humanoid
