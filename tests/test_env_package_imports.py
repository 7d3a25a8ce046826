"""The env package needs only Gymnasium, PyBullet and NumPy: SB3 and torch load only with humanoid_walk_sb3
(issue 22). The SB3 pieces' old import paths still work, with a DeprecationWarning."""

from __future__ import annotations

import subprocess
import sys
import warnings

import pytest

_SCRIPT = """
import sys
import gymnasium as gym
import numpy as np
import humanoid_walk_env, humanoid_walk_env.metrics, humanoid_walk_env.wrappers
for env_id in humanoid_walk_env.ENV_IDS:
    for control in ("position", "torque", "pd"):
        env = gym.make(env_id, control=control)
        env.reset(seed=0)
        for _ in range(3):
            env.step(env.action_space.sample())
        env.close()
print(sorted(m for m in ("stable_baselines3", "torch", "matplotlib") if m in sys.modules))
"""


def test_making_and_stepping_every_id_loads_no_sb3_no_torch():
    out = subprocess.run([sys.executable, "-c", _SCRIPT], capture_output=True, text=True, timeout=300, check=True)
    assert out.stdout.strip().splitlines()[-1] == "[]", out.stdout + out.stderr


@pytest.mark.parametrize(
    "old, name",
    [
        ("humanoid_walk_env.metrics", "WalkingMetricsCallback"),
        ("humanoid_walk_env.metrics", "run_policy"),
        ("humanoid_walk_env.metrics.callback", "WalkingMetricsCallback"),
        ("humanoid_walk_env.metrics.runner", "run_policy"),
        ("humanoid_walk_env.assist_curriculum", "AssistCurriculum"),
        ("humanoid_walk_env.metrics._env_facts", "dt_and_mass"),
    ],
)
def test_old_paths_give_the_same_objects_with_a_deprecation_warning(old, name):
    import importlib

    import humanoid_walk_sb3
    from humanoid_walk_sb3 import env_facts

    if old != "humanoid_walk_env.metrics":  # the package warns at every access, a module shim at its import
        sys.modules.pop(old, None)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        got = getattr(importlib.import_module(old), name)
    new = env_facts.dt_and_mass if name == "dt_and_mass" else getattr(humanoid_walk_sb3, name)
    assert got is new
    assert any(issubclass(w.category, DeprecationWarning) and "humanoid_walk_sb3" in str(w.message) for w in caught)
