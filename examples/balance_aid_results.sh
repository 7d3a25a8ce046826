#!/usr/bin/env bash
# The balance-aid results of docs/balance_aid.md, from one command:
#   bash examples/balance_aid_results.sh [OUT]          (default OUT: results/balance_aid)
# Budgets are set for a 2-core machine; raise them with the variables below. On the shared machine of
# the measured run everything below took about 1.5 hours of wall time, with other jobs running.
set -euo pipefail
OUT=${1:-results/balance_aid}
HW=${HW:-humanoid-walk}
Q_DECISIONS=${Q_DECISIONS:-30000}      # tree-q / dqn: agent decisions (x5 control steps)
PPO_STEPS=${PPO_STEPS:-900000}          # ppo: control steps (2 envs); the measured run was stopped at 308k
SEEDS=${SEEDS:-"0"}
# Tabular learners get epsilon raised to 0.2 after each lowering, fading over 3,000 decisions.
CURRICULUM="exploration_boost:0.2 boost_steps:3000 patience:30000"

# 1. PPO on the continuous joint targets, weaned from kp 1500 (baselines/hyperparams/ppo.yml).
$HW train --algo ppo --yaml-entry HumanoidWalk-v0-weaning -n "$PPO_STEPS" --vec-env subproc --seed 0 \
    -f "$OUT/curriculum" -tb "$OUT/tb" --eval-steps 1000

# 2. tree-q and dqn on the posture actions: with the curriculum, and at the fixed kp 1500.
for seed in $SEEDS; do
  for algo in tree-q dqn; do
    $HW train --algo "$algo" -n "$Q_DECISIONS" --seed "$seed" -f "$OUT/curriculum" -tb "$OUT/tb" \
        --eval-steps 1000 --assist-curriculum $CURRICULUM
    $HW train --algo "$algo" -n "$Q_DECISIONS" --seed "$seed" -f "$OUT/fixed" -tb "$OUT/tb" --eval-steps 1000
  done
done

# 3. Every agent's aid ladder (3 episodes per level, kp 1500 ... 0), the fixed policies beside them.
$HW ladder --algo ppo tree-q dqn --levels 1500 1000 600 400 356 300 267 200 150 100 50 0 --env HumanoidWalk-v0 -f "$OUT/curriculum" --episodes 3 -o "$OUT/ladder_curriculum"
$HW ladder --algo tree-q dqn hand-coded random --env HumanoidWalk-v0 -f "$OUT/fixed" --episodes 3 \
    -o "$OUT/ladder_fixed"
