"""A damaged model file says so in one line naming it, and a save never destroys the file it replaces."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import zipfile

import gymnasium as gym
import pytest
from stable_baselines3 import PPO

import humanoid_walk_env  # noqa: F401  (registers the ids)


def run_cli(*args: str, cwd: pathlib.Path) -> subprocess.CompletedProcess[str]:
    root = pathlib.Path(__file__).resolve().parents[1]
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": f"{root}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    command = [sys.executable, "-m", "humanoid_walk_cli", *args]
    return subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


def test_enjoy_on_a_truncated_model_prints_one_line_naming_it(tmp_path: pathlib.Path) -> None:
    v0 = ("--algo", "tree-q", "--env", "HumanoidWalk-v0", "-f", "logs")
    trained = run_cli("train", *v0, "-n", "120", "--eval-steps", "0", cwd=tmp_path)
    assert trained.returncode == 0, trained.stderr[-3000:]
    model = tmp_path / "logs" / "tree-q" / "HumanoidWalk-v0_1" / "HumanoidWalk-v0.zip"
    model.write_bytes(model.read_bytes()[:300])  # cut short, as by a full disk or a copy that stopped
    enjoyed = run_cli("enjoy", *v0, "--episodes", "1", cwd=tmp_path)
    assert enjoyed.returncode == 2
    assert "Traceback" not in enjoyed.stderr
    last = enjoyed.stderr.strip().splitlines()[-1]
    assert last == (
        "humanoid-walk enjoy: error: logs/tree-q/HumanoidWalk-v0_1/HumanoidWalk-v0.zip: cannot load a "
        "PartitionTreeQ: not a zip file (300 bytes): damaged, truncated or not a saved model"
    ), enjoyed.stderr


def test_load_model_names_the_file_for_garbage_and_for_a_foreign_zip(tmp_path: pathlib.Path) -> None:
    from humanoid_walk_sb3.model_files import ModelFileError, load_model

    garbage = tmp_path / "model.zip"
    garbage.write_bytes(b"not a model")
    with pytest.raises(ModelFileError, match=r"model.zip: cannot load a PPO: not a zip file \(11 bytes\)"):
        load_model(PPO, garbage)
    foreign = tmp_path / "foreign.zip"  # a zip, but of something else
    with zipfile.ZipFile(foreign, "w") as z:
        z.writestr("hello.txt", "hi")
    with pytest.raises(ModelFileError, match=r"foreign.zip: cannot load a PPO: AssertionError: No data found"):
        load_model(PPO, foreign)
    with pytest.raises(FileNotFoundError, match="no model file"):
        load_model(PPO, tmp_path / "missing.zip")


class _CutShort:
    """A save that dies half-way, as on Ctrl-C or a full disk: it writes part of a file, then raises."""

    def save(self, path: str) -> None:
        pathlib.Path(path).write_bytes(b"PK\x03\x04 half a zip")
        raise KeyboardInterrupt


def test_a_save_cut_short_keeps_the_model_it_would_have_replaced(tmp_path: pathlib.Path) -> None:
    from humanoid_walk_sb3.model_files import atomic_save, load_model

    env = gym.make("HumanoidWalk-v1")
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=32, device="cpu", seed=0)
    path = tmp_path / "HumanoidWalk-v1.zip"
    assert atomic_save(model, path) == path
    saved = path.read_bytes()
    with pytest.raises(KeyboardInterrupt):
        atomic_save(_CutShort(), path)
    assert path.read_bytes() == saved  # the last good model, whole
    assert sorted(p.name for p in tmp_path.iterdir()) == ["HumanoidWalk-v1.zip"]  # no temporary file left
    assert load_model(PPO, path, device="cpu").n_steps == 64
    env.close()
