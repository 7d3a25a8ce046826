"""A quiet console: importing the package and connecting print none of PyBullet's C chatter
(``pybullet build time``, ``argv[0]=``), while real C warnings and Python errors still show."""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_python(code: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, env=env, timeout=120, cwd=ROOT
    )


def test_import_make_step_close_prints_nothing():
    done = run_python(
        """
        import warnings
        import gymnasium as gym
        import humanoid_walk_env
        # Gymnasium's own notice that a frozen v0 id has a v1 is Python's, not PyBullet's C chatter.
        warnings.filterwarnings("ignore", message=".*is out of date.*")
        for env_id in humanoid_walk_env.ENV_IDS:
            env = gym.make(env_id, balance_assist=True)
            env.reset(seed=0)
            env.step(env.action_space.sample())
            env.close()
        """
    )
    assert done.returncode == 0, done.stderr.decode()
    assert done.stdout == b"" and done.stderr == b"", (done.stdout, done.stderr)


def test_bare_pybullet_is_noisy_so_the_test_above_can_fail():
    done = run_python(
        """
        import pybullet
        from pybullet_utils.bullet_client import BulletClient
        BulletClient(pybullet.DIRECT).disconnect()
        """
    )
    assert b"argv[0]=" in done.stdout and b"pybullet build time" in done.stderr


def test_real_c_warnings_and_errors_still_show_and_fds_are_restored():
    done = run_python(
        """
        import os
        from humanoid_walk_env.c_output import filtered_c_output  # first: pybullet's import is filtered
        import pybullet
        from humanoid_walk_env.sim import Simulation
        sim = Simulation(240, 4)
        try:
            with filtered_c_output():
                print("python line inside", flush=True)
                sim.client.loadURDF("no_such_file.urdf")  # C prints a warning, Python raises
        except pybullet.error as exc:
            print("caught:", exc, flush=True)
        os.write(1, b"fd 1 after\\n")
        os.write(2, b"fd 2 after\\n")
        sim.close()
        raise RuntimeError("a real error")
        """
    )
    out, err = done.stdout.decode(), done.stderr.decode()
    assert done.returncode == 1
    assert "URDF file 'no_such_file.urdf' not found" in out  # the C library's warning got through
    assert "python line inside" in out and "caught: Cannot load URDF file." in out
    assert out.index("python line inside") < out.index("caught:") < out.index("fd 1 after")
    assert "fd 2 after" in err and "RuntimeError: a real error" in err
    assert "argv[0]=" not in out and "pybullet build time" not in err


def test_cli_commands_print_no_c_chatter_and_no_v0_notice(tmp_path):
    """``humanoid-walk train`` and ``enjoy`` (a worker-free path) and ``compare`` (spawned workers)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""), MPLBACKEND="Agg")
    cli = [sys.executable, "-m", "humanoid_walk_cli"]
    commands = [
        [*cli, "train", "--algo", "hand-coded", "--env", "HumanoidWalk-v0", "-n", "60", "-f", "logs", "--eval-steps",
         "0"],
        [*cli, "enjoy", "--algo", "hand-coded", "--env", "HumanoidWalk-v0", "-f", "logs", "--video",
         str(tmp_path / "walk.gif")],
        [*cli, "compare", "--algos", "random", "--envs", "HumanoidWalk-v0", "--seeds", "1", "-n", "60",
         "--eval-steps", "30", "--interval", "0.5", "-j", "1", "-o", "cmp", "--ladder-levels", "none"],
    ]  # fmt: skip
    for command in commands:
        done = subprocess.run(command, capture_output=True, env=env, timeout=300, cwd=tmp_path, text=True)
        assert done.returncode == 0, done.stderr[-2000:]
        for noise in ("argv[0]=", "pybullet build time", "is out of date"):
            assert noise not in done.stdout + done.stderr, (command[3], noise)
    gif = tmp_path / "walk.gif"
    assert gif.read_bytes()[:6] == b"GIF89a" and 1_000 < gif.stat().st_size < 2_000_000
