"""The shipped walkers in ``pretrained/<algo>/<env>_<n>/`` (rl-zoo layout): small, without buffers, with
their config, trained with no aid (or weaned by the aid curriculum, the level it walks at recorded),
and ``humanoid-walk enjoy -f pretrained`` plays them."""

from __future__ import annotations

import os
import pathlib
import re
import subprocess
import sys
import zipfile

import pytest
import yaml

ROOT = pathlib.Path(__file__).parent.parent
PRETRAINED = ROOT / "pretrained"
CLI = str(pathlib.Path(sys.executable).parent / "humanoid-walk")
RUNS = sorted(p for p in PRETRAINED.glob("*/*_*") if p.is_dir())


def run_of(run_dir: pathlib.Path) -> tuple[str, str, int]:
    env_id, _, exp_id = run_dir.name.rpartition("_")
    return run_dir.parent.name, env_id, int(exp_id)


def test_walkers_are_shipped():
    assert RUNS, "pretrained/ ships no model"
    assert any(run_of(r)[1].endswith("-v1") for r in RUNS)


@pytest.mark.parametrize("run_dir", RUNS, ids=[f"{a}/{e}_{n}" for a, e, n in map(run_of, RUNS)])
def test_a_shipped_model_is_small_bufferless_unaided_and_configured(run_dir):
    algo, env_id, _ = run_of(run_dir)
    model = run_dir / f"{env_id}.zip"
    assert model.stat().st_size <= 1_000_000
    with zipfile.ZipFile(model) as archive:
        assert not [name for name in archive.namelist() if "buffer" in name]
    config = yaml.safe_load((run_dir / env_id / "config.yml").read_text())
    assert config["algo"] == algo and config["env_id"] == env_id
    if config["env_kwargs"].get("balance_assist"):
        # An aided walker only as weaned by the aid curriculum, its level recorded (docs/balance_aid.md).
        assert "assist_reached" in config and config["env_kwargs"]["assist_kp"] < 1500
        assert config["env_kwargs"]["assist_kp"] <= config["assist_ladder"]["lowest_walking_kp"]
    else:
        assert config["env_kwargs"].get("balance_assist") is False
    if config.get("normalize"):
        # Trained on normalised observations: the statistics travel with the model (rl-zoo3's place).
        assert (run_dir / env_id / "vecnormalize.pkl").stat().st_size > 0


UNAIDED = [r for r in RUNS if run_of(r)[1].endswith("-v1")]
WEANED = [r for r in RUNS if not run_of(r)[1].endswith("-v1")][:1]


def _enjoy(run_dir: pathlib.Path) -> tuple[str, float, int]:
    """``enjoy`` of one shipped run: its console, episode 0's distance (m) and length (control steps)."""
    algo, env_id, exp_id = run_of(run_dir)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [CLI, "enjoy", "--algo", algo, "--env", env_id, "-f", str(PRETRAINED), "--exp-id", str(exp_id)],
        env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    match = re.search(r"episode 0: distance (-?[\d.]+) m, velocity (-?[\d.]+) m/s, (\d+) steps", done.stdout)
    assert match, done.stdout
    return done.stdout, float(match.group(1)), int(match.group(3))


@pytest.mark.parametrize("run_dir", UNAIDED, ids=[f"{a}/{e}_{n}" for a, e, n in map(run_of, UNAIDED)])
def test_enjoy_plays_a_shipped_unaided_walker_a_full_episode(run_dir):
    """Every v1 walker, with no aid: 15-22 m in the full 1,000 steps when shipped, 11 m on the slippery ground
    (issue 21: the only played model used to be the aided v0 DQN, under a "no aid" comment)."""
    stdout, distance, length = _enjoy(run_dir)
    assert "(no aid)" in stdout.splitlines()[0] or "(no aid)" in stdout
    least = 8.0 if "Slippery" in run_dir.name else 12.0  # BalancedGait alone: about 5 m there, 17 m on v1
    assert distance > least and length == 1000  # it walks the whole episode: no fall forward


@pytest.mark.parametrize("run_dir", WEANED, ids=[f"{a}/{e}_{n}" for a, e, n in map(run_of, WEANED)])
def test_enjoy_plays_a_weaned_v0_walker_at_its_recorded_aid(run_dir):
    _, env_id, _ = run_of(run_dir)
    kp = yaml.safe_load((run_dir / env_id / "config.yml").read_text())["env_kwargs"]["assist_kp"]
    stdout, distance, _ = _enjoy(run_dir)
    assert f"(aid kp {kp:g})" in stdout  # the aid it was weaned to, named
    assert distance > 5.0


#: The shipped residual learners: each must walk farther than its own controller, BalancedGait, alone.
RESIDUAL = [
    PRETRAINED / "ppo" / "HumanoidWalk-v1_1",
    PRETRAINED / "ppo" / "HumanoidWalk-v1_2",
    PRETRAINED / "ppo" / "HumanoidWalkSlippery-v1_1",
]
#: A reset seed that no training, tuning or model selection of these walkers used (and not a held-out one).
SEED = 2000


def _controller_alone(run_dir: pathlib.Path, seed: int) -> tuple[float, int]:
    """BalancedGait alone, as the walker's configuration builds it (its gains, env and wrapper), residual zero:
    (distance in m, control steps)."""
    import numpy as np

    from humanoid_walk_cli.envs import make_env

    _, env_id, _ = run_of(run_dir)
    config = yaml.safe_load((run_dir / env_id / "config.yml").read_text())
    env = make_env(env_id, config["env_kwargs"], config["env_wrapper"])
    try:
        _, info = env.reset(seed=seed)
        x0, steps = info["x_position"], 0
        while True:
            _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
            steps += 1
            if terminated or truncated:
                return info["x_position"] - x0, steps
    finally:
        env.close()


@pytest.mark.parametrize("run_dir", RESIDUAL, ids=[r.name for r in RESIDUAL])
def test_the_shipped_residual_learner_beats_its_controller_alone_through_enjoy(run_dir):
    """A learned walker over BalancedGait (residual PPO, no aid), played by enjoy with its VecNormalize statistics:
    a full episode, at least 10% farther than BalancedGait alone on the same seed (a walker that learned nothing
    walks BalancedGait's own 17 m, or 5 m on the slippery ground)."""
    _, env_id, exp_id = run_of(run_dir)
    config = yaml.safe_load((run_dir / env_id / "config.yml").read_text())
    assert config["normalize"] and "baselines.residual.wrap_residual" in config["env_wrapper"][0]
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run(
        [CLI, "enjoy", "--algo", "ppo", "--env", env_id, "-f", str(PRETRAINED), "--exp-id", str(exp_id),
         "--seed", str(SEED)],
        env=env, capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    match = re.search(r"episode 0: distance (-?[\d.]+) m, velocity [-\d.]+ m/s, (\d+) steps \(time limit", done.stdout)
    assert match and "(no aid)" in done.stdout, done.stdout
    alone, _ = _controller_alone(run_dir, SEED)
    assert alone > 2.0  # the controller itself walks (on seed 2000's slippery ground: 3.9 m, then a fall at 11.3 s)
    assert int(match.group(2)) == 1000 and float(match.group(1)) > 1.1 * alone, (float(match.group(1)), alone)
