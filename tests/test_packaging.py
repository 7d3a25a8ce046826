"""pyproject.toml's floors are the versions .ci/floors.txt pins, which were installed and tested (the
floor said stable-baselines3>=2.3 while the code imports LinearSchedule, which SB3 added in 2.7)."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def floors_in_pyproject() -> dict[str, str]:
    # The [project] dependencies list, read without tomllib (Python >= 3.11 only; the floor is 3.10).
    text = (ROOT / "pyproject.toml").read_text()
    block = text[text.index("dependencies = [") : text.index("]", text.index("dependencies = ["))]
    return {m.group(1).lower(): m.group(2) for m in re.finditer(r'"([A-Za-z0-9_.-]+)\s*>=\s*([0-9][0-9.]*)', block)}


def tested_floors() -> dict[str, str]:
    pins = {}
    for line in (ROOT / ".ci" / "floors.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, version = line.split("==")
            pins[name.strip().lower()] = version.strip()
    return pins


def test_every_tested_floor_is_the_pyproject_floor():
    declared, tested = floors_in_pyproject(), tested_floors()
    assert set(tested) == {"numpy", "gymnasium", "stable-baselines3", "optuna"}
    for name, version in tested.items():
        assert declared.get(name) == version, f"{name}: pyproject says >= {declared.get(name)}, tested {version}"


def test_the_sb3_floor_has_what_the_code_imports():
    from stable_baselines3.common import utils

    assert hasattr(utils, "LinearSchedule")  # tree_agents/common/exploration.py
    major, minor = (int(p) for p in floors_in_pyproject()["stable-baselines3"].split(".")[:2])
    assert (major, minor) >= (2, 7), "LinearSchedule exists from SB3 2.7 on"
