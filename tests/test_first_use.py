"""What a new user meets first: gymnasium's checker without a display, a misspelt env argument, the test suite's
own warnings."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import warnings

import gymnasium as gym
import pytest

import humanoid_walk_env  # noqa: F401  (registers the ids)
from humanoid_walk_env import HumanoidWalkEnv

ROOT = pathlib.Path(__file__).resolve().parents[1]

CHECK_ENV_DEFAULTS = """
import torch  # with torch loaded PyBullet's failed GUI connect hung instead of exiting
import gymnasium as gym
import humanoid_walk_env
from gymnasium.utils.env_checker import check_env
check_env(gym.make("HumanoidWalk-v1").unwrapped)  # its defaults make a render_mode="human" env
"""


def test_check_env_with_its_defaults_and_no_display_raises_a_clear_error() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run(
        [sys.executable, "-c", CHECK_ENV_DEFAULTS], env=env, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 1
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("humanoid_walk_env.display.NoDisplayError: render_mode='human'"), done.stderr[-2000:]
    assert "$DISPLAY is not set" in last and "skip_render_check=True" in last and "rgb_array" in last


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11 displays: Linux")
def test_a_display_that_does_not_open_is_named() -> None:
    from humanoid_walk_env.display import NoDisplayError, check_gui_display

    with pytest.raises(NoDisplayError, match="the X display ':987' cannot be opened"):
        check_gui_display(environ={"DISPLAY": ":987"})
    with pytest.raises(NoDisplayError, match="DISPLAY is not set"):
        check_gui_display(environ={})
    check_gui_display(platform="darwin", environ={})  # macOS and Windows open their own windows


def test_an_unknown_env_argument_names_the_nearest_one() -> None:
    with pytest.raises(ValueError, match=r"unknown argument 'groud_friction'; did you mean 'ground_friction'\? \(it"):
        gym.make("HumanoidWalk-v1", groud_friction=0.5)
    with pytest.raises(ValueError, match=r"'balance_asist'; did you mean 'balance_assist'\?"):
        HumanoidWalkEnv(balance_asist=True)
    with pytest.raises(ValueError, match=r"unknown argument 'zzz' \(it takes model, control"):
        HumanoidWalkEnv(zzz=1)  # nothing close: no guess


def test_the_v0_notice_is_filtered_and_a_new_warning_still_shows() -> None:
    with warnings.catch_warnings(record=True) as caught:  # keeps the filters pytest set from pyproject
        gym.make("HumanoidWalk-v0").close()
        gym.make("HumanoidWalkSlippery-v0").close()
        gym.make("HumanoidWalk-v1").close()  # frozen beside v2
        warnings.warn("some new deprecation", DeprecationWarning, stacklevel=1)
        warnings.warn("HumanoidWalk-v0 is out of date in some other sense", UserWarning, stacklevel=1)
    messages = [str(w.message) for w in caught]
    assert not any("is out of date. You should" in m for m in messages), messages
    assert "some new deprecation" in messages and len(messages) == 2, messages


def test_docs_state_their_facts_without_citing_files_outside_the_project() -> None:
    # The design notes under shared/ are not shipped: a user cannot open them, so a page that cites them states
    # nothing. (The v1 asset's comment is frozen with the asset.)
    cited = []
    for path in [ROOT / "README.md", *(ROOT / "docs").rglob("*.md"), *(ROOT / "examples").rglob("*.py")]:
        for number, line in enumerate(path.read_text().splitlines(), 1):
            if "shared/design" in line or "findings.md" in line:
                cited.append(f"{path.relative_to(ROOT)}:{number}")
    assert not cited, cited
