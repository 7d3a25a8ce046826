"""The README's library snippet runs as written (budgets shrunk): v2, SB3's PPO from scratch with tensorboard, and
the residual recipe over BalancedGait."""

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def readme_snippet() -> str:
    text = (ROOT / "README.md").read_text()
    return re.search(r"```python\n(.*?)```", text, re.S).group(1)


def test_the_snippet_is_short_and_trains_on_v2():
    code = readme_snippet()
    lines = [line for line in code.splitlines() if line.strip() and not line.lstrip().startswith("#")]
    assert len(lines) <= 12 and 'gym.make("HumanoidWalk-v2")' in code and "tensorboard_log" in code
    assert "wrap_residual" in code


def test_the_readme_snippet_runs(tmp_path):
    code = readme_snippet()
    budgets = re.findall(r"\.learn\(([\d_]+)\)", code)
    assert budgets == ["100_000", "200_000"]  # the snippet's budgets, shrunk to one rollout each below
    small = re.sub(r"\.learn\([\d_]+\)", ".learn(64)", code)
    small = small.replace('PPO("MlpPolicy", env,', 'PPO("MlpPolicy", env, n_steps=256,')
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    done = subprocess.run(
        [sys.executable, "-c", small], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900
    )
    assert done.returncode == 0, done.stderr[-3000:]
    runs = sorted(p.name for p in (tmp_path / "tb").iterdir())
    assert runs == ["PPO_1", "PPO_2"]
    assert all(any(p.name.startswith("events.out.tfevents") for p in (tmp_path / "tb" / r).iterdir()) for r in runs)
