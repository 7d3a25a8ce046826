"""The ``humanoid-walk`` console script, run in subprocesses as a user runs it: a tiny ``compare`` with
every agent, ``train`` then ``enjoy`` (with a video), Ctrl-C keeping the model, and bad input."""

from __future__ import annotations

import csv
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import gymnasium as gym
import pytest

import humanoid_walk_env
from humanoid_walk_cli.algos import ALGOS
from humanoid_walk_cli.parsing import UsageError, parse_key_values
from humanoid_walk_env.metrics.gait_parameters import GAIT_WORDS

CLI = str(pathlib.Path(sys.executable).parent / "humanoid-walk")
ENVS = ("HumanoidWalk-v0", "HumanoidWalkSlippery-v0")


def default_sigint() -> None:
    """In the child before exec: a shell's background job (``nohup pytest &``) ignores SIGINT, and so
    would the CLI it starts; a terminal's Ctrl-C reaches a process that has the default handler."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def run_cli(*args: str, cwd: pathlib.Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run([CLI, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


# --------------------------------------------------------------------------- compare
def test_tiny_compare_writes_every_file_with_every_agent(tmp_path: pathlib.Path) -> None:
    out = tmp_path / "cmp"
    # Tiny budgets: the point is that every agent runs through every stage, not that it learns.
    result = run_cli(
        "compare", "--algos", "all", "--seeds", "1", "-n", "240", "--interval", "1",
        "--eval-steps", "120", "-j", "2", "-o", str(out), "--ladder-levels", "0", cwd=tmp_path,
    )  # fmt: skip  (the ladder at no aid only: everything falls within a second, a short episode)
    assert result.returncode == 0, result.stderr[-3000:]
    for name in ("forward_velocity.png", "results.md", "results.csv", "ladder.png", "ladder.md", "ladder.csv"):
        assert (out / name).stat().st_size > 0, name
    with (out / "results.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    # Every agent that acts in the env (balanced-gait needs v1's body: it is left out on v0's grounds).
    pairs = {(e, a) for e in ENVS for a, spec in ALGOS.items() if spec.supports(e)}
    assert {(r["env_id"], r["algo"]) for r in rows} == pairs
    # Every agent's gait has its biomechanical word (n/a when the evaluation was too short for a stride).
    assert all(r["eval_gait"] in GAIT_WORDS for r in rows), [r["eval_gait"] for r in rows]
    # Every row names its aid level: on v0 every agent's YAML entry asks for the aid (kp 1500).
    assert {r["aid"] for r in rows} == {"aid kp 1500"}, [r["aid"] for r in rows]
    markdown = (out / "results.md").read_text()
    assert "| agent | aid | seeds |" in markdown and "| aid kp 1500 |" in markdown
    assert "the aid ladder" in markdown and "| kp (N m) |" in markdown
    assert all(r["ladder_lowest_walking_kp_iqm"] in ("nan", "n/a") for r in rows)  # nobody walks without the aid
    for spec in ALGOS.values():
        if any(spec.supports(e) for e in ENVS):
            assert f"| {spec.label} |" in markdown
    assert markdown.count("(reference)* | walk |") == len(ENVS)
    for env_id in ENVS:
        tb_runs = {p.name for p in (out / "tb" / env_id).iterdir()}
        for algo, spec in ALGOS.items():
            if not spec.supports(env_id):
                continue
            run_dir = out / "logs" / algo / f"{env_id}_1"
            summary = json.loads((run_dir / "summary.json").read_text())
            assert summary["control_steps"] >= 240 and not summary["interrupted"]
            assert (run_dir / "0.monitor.csv").exists()
            assert (run_dir / env_id / "config.yml").exists()
            assert (run_dir / "intervals.csv").read_text().count("\n") > 1  # at least one interval
            assert (run_dir / f"{env_id}.zip").exists() == spec.learner
            assert any(name.startswith(f"{algo}_s0_") for name in tb_runs), (algo, tb_runs)


# --------------------------------------------------------------------------- the aid level
@pytest.mark.parametrize("algo", list(ALGOS))
@pytest.mark.parametrize("env_id", ["HumanoidWalk-v0", "HumanoidWalk-v1", "HumanoidWalkSlippery-v1"])
def test_the_cli_adds_no_aid_the_yaml_does_not_ask_for(algo: str, env_id: str) -> None:
    """The CLI's default is the env's (no aid); every v0 YAML entry that needs the aid says so."""
    from humanoid_walk_cli.hyperparams import read_entry
    from humanoid_walk_cli.train import TrainConfig, prepare

    spec = ALGOS[algo]
    if not spec.supports(env_id):
        pytest.skip(f"{algo} does not act in {env_id}")
    entry = read_entry(spec.hyperparams_path(), env_id)
    run = prepare(TrainConfig(algo=algo, env_id=env_id, log_folder="/nonexistent-logs"))
    if env_id.endswith("-v0"):
        assert entry["env_kwargs"]["balance_assist"] is True, (algo, env_id)  # said, not added
    assert run.env_kwargs.get("balance_assist", False) == (entry.get("env_kwargs") or {}).get("balance_assist", False)
    if env_id.endswith("-v1"):
        assert not run.env_kwargs.get("balance_assist", False), (algo, env_id, run.env_kwargs)
    unaided = prepare(TrainConfig(algo=algo, env_id=env_id, env_kwargs={"balance_assist": False}, log_folder="/x"))
    assert unaided.env_kwargs["balance_assist"] is False


def test_aid_words_name_the_level() -> None:
    from humanoid_walk_cli.records import aid_words, env_aid_words

    assert aid_words(0.0) == "no aid" and aid_words([1500.0, 1500.0]) == "aid kp 1500"
    assert aid_words([200.0, 1500.0, float("nan")]) == "aid kp 200-1500" and aid_words(float("nan")) == "aid n/a"
    assert env_aid_words({}) == "no aid" and env_aid_words({"balance_assist": True}) == "aid kp 1500"
    assert env_aid_words({"balance_assist": True, "assist_kp": 300}, curriculum=True) == (
        "aid kp 300, lowered by AssistCurriculum"
    )


# --------------------------------------------------------------------------- train, enjoy
def test_train_then_enjoy_a_saved_model(tmp_path: pathlib.Path) -> None:
    trained = run_cli(
        "train", "--algo", "tree-q", "--env", "HumanoidWalk-v0", "-n", "120", "-f", "logs", "--eval-steps", "0",
        cwd=tmp_path,
    )  # fmt: skip
    assert trained.returncode == 0, trained.stderr[-3000:]
    model = tmp_path / "logs" / "tree-q" / "HumanoidWalk-v0_1" / "HumanoidWalk-v0.zip"
    assert model.exists()
    assert str(model.relative_to(tmp_path)) in trained.stdout
    cycle = tmp_path / "cycle.png"
    enjoyed = run_cli(
        "enjoy", "--algo", "tree-q", "--env", "HumanoidWalk-v0", "-f", "logs", "--episodes", "2", "--gait-cycle",
        str(cycle), cwd=tmp_path,
    )  # fmt: skip
    assert enjoyed.returncode == 0, enjoyed.stderr[-3000:]
    lines = [line for line in enjoyed.stdout.splitlines() if line.startswith("episode ")]
    assert len(lines) == 2 and all("distance" in line and "m/s" in line for line in lines)
    assert sum(line.startswith("  gait: ") for line in enjoyed.stdout.splitlines()) == 2
    assert cycle.stat().st_size > 10_000
    assert "| joint | phase | tree" in enjoyed.stdout  # the figure's peaks beside the adult reference


def test_an_agent_holding_its_decisions_counts_them_in_control_steps(tmp_path: pathlib.Path) -> None:
    """NNDelayedQ on v1 holds each decision for 10 control steps on the plain env: the progress bar's total and
    the console lines count control steps, and an evaluation shorter than an episode says so instead of nan."""
    from humanoid_walk_cli.train import TrainConfig, planned_control_steps, prepare

    run = prepare(TrainConfig(algo="nn-delayed-q", env_id="HumanoidWalk-v1", n_timesteps=100, eval_steps=100))
    assert planned_control_steps(run) == 100 * 10 + 100
    trained = run_cli(
        "train", "--algo", "nn-delayed-q", "--env", "HumanoidWalk-v1", "-n", "100", "--eval-steps", "100",
        "-f", "logs", cwd=tmp_path,
    )  # fmt: skip
    assert trained.returncode == 0, trained.stderr[-3000:]
    assert "train: 1000 control steps" in trained.stdout
    assert "no episode ended within --eval-steps" in trained.stdout and "nan" not in trained.stdout
    assert "1100/1100" in trained.stderr  # the bar ends at its total, not past it


@pytest.mark.parametrize("algo", ["hand-coded", "tree-q"])
def test_train_on_two_subprocess_envs(tmp_path: pathlib.Path, algo: str) -> None:
    result = run_cli(
        "train", "--algo", algo, "--env", "HumanoidWalk-v0", "--n-envs", "2", "--vec-env", "subproc", "-n", "100",
        "--eval-steps", "50", "-f", "logs", cwd=tmp_path,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-3000:]
    run_dir = tmp_path / "logs" / algo / "HumanoidWalk-v0_1"
    assert {p.name for p in run_dir.glob("*.monitor.csv")} == {"0.monitor.csv", "1.monitor.csv"}
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["evaluation"] is not None and summary["control_steps"] >= 100
    # The console names the aid level of training and evaluation.
    assert "on HumanoidWalk-v0 (aid kp 1500)" in result.stdout and "train: evaluation (aid kp 1500)" in result.stdout


def test_enjoy_records_a_video_headless(tmp_path: pathlib.Path) -> None:
    # The random actor falls within a few hundred steps: a short episode keeps the rendering cheap.
    trained = run_cli("train", "--algo", "random", "-n", "50", "-f", "logs", "--eval-steps", "0", cwd=tmp_path)
    assert trained.returncode == 0, trained.stderr[-3000:]
    video = tmp_path / "videos" / "walk.mp4"
    enjoyed = run_cli("enjoy", "--algo", "random", "-f", "logs", "--video", str(video), cwd=tmp_path)
    assert enjoyed.returncode == 0, enjoyed.stderr[-3000:]
    assert f"video of episode 0 written to {video}" in enjoyed.stdout
    assert video.stat().st_size > 1000


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "kill"])
def test_ctrl_c_or_kill_keeps_the_model_and_says_where(tmp_path: pathlib.Path, sig: signal.Signals) -> None:
    process = subprocess.Popen(
        [CLI, "train", "--algo", "tree-q", "--env", "HumanoidWalk-v0", "-n", "1000000", "-f", "logs"],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=default_sigint,
    )  # fmt: skip
    assert process.stdout is not None
    # This line comes once the agent is built and training starts (PyBullet prints lines of its own).
    line = ""
    while not line.startswith("train: training tree-q"):
        line = process.stdout.readline()
        assert line, "the train command ended before training started"
    process.send_signal(sig)
    stdout, stderr = process.communicate(timeout=300)
    model = tmp_path / "logs" / "tree-q" / "HumanoidWalk-v0_1" / "HumanoidWalk-v0.zip"
    assert process.returncode == 130, stderr[-3000:]
    assert "Traceback" not in stderr
    assert model.exists()
    assert "last checkpoint" in stdout and "HumanoidWalk-v0.zip" in stdout


@pytest.mark.parametrize("how", ["ctrl-c to the process group", "kill (SIGTERM) to the parent"])
def test_ctrl_c_or_kill_in_compare_keeps_each_running_model(tmp_path: pathlib.Path, how: str) -> None:
    out = tmp_path / "cmp"
    # A session of its own: Ctrl-C in a terminal reaches the whole process group, workers included.
    process = subprocess.Popen(
        [CLI, "compare", "--algos", "tree-q", "--envs", "HumanoidWalk-v0", "--seeds", "2", "-n", "1000000",
         "-j", "2", "-o", str(out)],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=default_sigint,
    )  # fmt: skip
    configs = [out / "logs" / "tree-q" / f"HumanoidWalk-v0_{k}" / "HumanoidWalk-v0" / "config.yml" for k in (1, 2)]
    # A run writes its config once its worker is up (and ignoring SIGINT); wait for both, or for an early end.
    while not all(c.exists() for c in configs):
        assert process.poll() is None, process.communicate()
        time.sleep(0.2)
    if how.startswith("ctrl-c"):
        os.killpg(process.pid, signal.SIGINT)
    else:
        process.send_signal(signal.SIGTERM)
    stdout, stderr = process.communicate(timeout=300)
    assert process.returncode == 130, stderr[-3000:]
    assert "Traceback" not in stderr
    for k in (1, 2):
        model = out / "logs" / "tree-q" / f"HumanoidWalk-v0_{k}" / "HumanoidWalk-v0.zip"
        assert model.exists()
        assert f"last checkpoint kept at {model}" in stdout


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    ("args", "names"),
    [
        (["train", "--algo", "td3"], ["--algo", "td3", "tree-q", "sac"]),
        (["train", "--algo", "ppo", "--hyperparams", "normalize:maybe"], ["normalize", "maybe"]),
        (["compare", "--algos", "ppo", "--yaml-entry", "ppo"], ["--yaml-entry", "ALGO:ENTRY"]),
        (["compare", "--algos", "ppo", "--yaml-entry", "dqn:x"], ["--yaml-entry", "dqn"]),
        (["compare", "--algos", "ppo", "--pretrained", "random"], ["--pretrained", "fixed policy"]),
        (["compare", "--envs", "HumanoidWalk-v1", "--pretrained", "sac"], ["--pretrained", "no shipped sac"]),
        (["train", "--algo", "random", "--env", "Walker2d-v4"], ["--env", "Walker2d-v4", "HumanoidWalk-v0"]),
        (["train", "--algo", "random", "-n", "-5"], ["-n", "-5"]),
        (["train", "--algo", "random", "--env-kwargs", "friction=0.1"], ["--env-kwargs", "key:value"]),
        (["train", "--algo", "random", "--env-kwargs", "gravity:3"], ["--env-kwargs", "gravity", "friction"]),
        (["compare", "--algos", "random", "nope"], ["--algo", "nope"]),
        (["compare", "--envs", "CartPole-v1"], ["--env", "CartPole-v1"]),
        (["compare", "-n", "-1"], ["-n", "-1"]),
        (["enjoy", "--algo", "dqn", "-f", "no_such_folder"], ["-f/--folder", "no_such_folder"]),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(tmp_path: pathlib.Path, args: list[str], names: list[str]) -> None:
    result = run_cli(*args, cwd=tmp_path)
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert "Traceback" not in result.stderr
    errors = [line for line in result.stderr.splitlines() if "error:" in line]
    assert len(errors) == 1, result.stderr
    for name in names:
        assert name in errors[0], (name, errors[0])


# --------------------------------------------------------------------------- small parts
def test_key_values_parse_yaml_scalars_and_reject_malformed_items() -> None:
    assert parse_key_values(["friction:0.1", "balance_assist:false", "net:[64, 64]"], "--x") == {
        "friction": 0.1,
        "balance_assist": False,
        "net": [64, 64],
    }
    for bad in ("friction", "friction:", ":0.1"):
        with pytest.raises(UsageError, match="--x"):
            parse_key_values([bad], "--x")


def test_subpackages_keep_their_public_names():
    """The tune/study/compare files moved into subpackages; their public entry points still import."""
    import humanoid_walk_cli.compare as compare_pkg
    from humanoid_walk_cli.compare import QUICK, CompareConfig, compare
    from humanoid_walk_cli.compare.queue import add_queue_arguments, compare_on_study
    from humanoid_walk_cli.tune.command import add_tune_parser, run_tune

    assert callable(compare) and callable(add_queue_arguments) and callable(compare_on_study)
    assert callable(add_tune_parser) and callable(run_tune)
    assert QUICK["seeds"] >= 1
    assert CompareConfig.__module__ == "humanoid_walk_cli.compare.run"
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        compare_pkg.nope  # noqa: B018


def test_enjoy_env_kwargs_override_the_trained_env(tmp_path: pathlib.Path) -> None:
    """``enjoy --env-kwargs`` (train's syntax) watches a run at another aid level or friction."""
    v0 = ("--env", "HumanoidWalk-v0")
    trained = run_cli("train", "--algo", "hand-coded", *v0, "-n", "60", "-f", "logs", "--eval-steps", "0", cwd=tmp_path)
    assert trained.returncode == 0, trained.stderr[-3000:]

    def first_episode(*extra: str) -> str:
        done = run_cli("enjoy", "--algo", "hand-coded", *v0, "-f", "logs", *extra, cwd=tmp_path)
        assert done.returncode == 0, done.stderr[-3000:]
        aid = next(line for line in done.stdout.splitlines() if line.startswith("enjoy: hand-coded gait on"))
        return aid + " / " + next(line for line in done.stdout.splitlines() if line.startswith("episode 0"))

    aided = first_episode()
    assert "1000 steps (time limit)" in aided and "(aid kp 1500)" in aided  # the gait walks the episode
    unaided = first_episode("--env-kwargs", "balance_assist:false")
    assert "(fell)" in unaided and "(no aid)" in unaided  # without the aid it falls within about a second
    bad = run_cli("enjoy", "--algo", "hand-coded", *v0, "-f", "logs", "--env-kwargs", "frction:0.1", cwd=tmp_path)
    assert bad.returncode == 2 and "--env-kwargs: unknown key 'frction'" in bad.stderr
    bad = run_cli("enjoy", "--algo", "hand-coded", *v0, "-f", "logs", "--env-kwargs", "friction:-1", cwd=tmp_path)
    assert bad.returncode == 2 and "error: --env-kwargs:" in bad.stderr and "Traceback" not in bad.stderr


def test_train_and_enjoy_default_to_the_newest_id_with_no_aid(tmp_path: pathlib.Path) -> None:
    from humanoid_walk_cli.__main__ import build_parser

    parser = build_parser()
    for command in ("train", "enjoy"):
        env_id = parser.parse_args([command, "--algo", "random"]).env
        assert env_id == humanoid_walk_env.LATEST_ENV_ID != "HumanoidWalk-v0"
        assert not gym.make(env_id).unwrapped.balance_assist
    # --help shows the defaults and an example
    help_text = parser._subparsers._group_actions[0].choices["train"].format_help()
    assert f"(default: {humanoid_walk_env.LATEST_ENV_ID})" in help_text and "example:" in help_text
    trained = run_cli("train", "--algo", "random", "-n", "40", "-f", "logs", "--eval-steps", "20", cwd=tmp_path)
    assert trained.returncode == 0, trained.stderr[-3000:]
    assert f"on {humanoid_walk_env.LATEST_ENV_ID} (no aid)" in trained.stdout


def test_demo_and_quick_are_exclusive_presets(tmp_path: pathlib.Path) -> None:
    done = run_cli("compare", "--quick", "--demo", cwd=tmp_path)
    assert done.returncode == 2 and "--quick and --demo" in done.stderr


def test_demo_preset_is_the_unaided_v1_headline() -> None:
    from humanoid_walk_cli.compare.demo import demo_panels
    from humanoid_walk_cli.compare.run import DEMO, CompareConfig, runs_of, shipped_plays

    config = CompareConfig(**{**DEMO, "pretrained_folder": str(pathlib.Path(__file__).parent.parent / "pretrained")})
    runs = [(r.config.algo, r.config.seed, r.config.control_steps, r.config.yaml_entry) for r in runs_of(config)]
    assert sorted(runs) == sorted(
        [("ppo", 0, 12_000, "HumanoidWalk-v1-residual"), ("dagger", 0, 9_000, None),
         ("balanced-gait", 0, 3_000, None), ("balanced-gait", 1, 3_000, None)]
    )  # fmt: skip
    assert all(not r.env_kwargs["balance_assist"] for r in runs_of(config))  # no aid anywhere
    # The DAgger student: BalancedGait's (dagger.yml's v1 entry), 3 rounds of 3,000 labels, its best round kept.
    (dagger,) = [r for r in runs_of(config) if r.config.algo == "dagger"]
    assert dagger.settings.algo_kwargs["teacher"] == "balanced-gait"
    assert dagger.settings.algo_kwargs["steps_per_round"] == 3000
    # Residual PPO's learning curve: greedy evaluations every 6,000 steps (DAgger evaluates itself every round).
    assert {(r.config.algo, r.config.eval_freq) for r in runs_of(config)} == {
        ("ppo", 6000), ("dagger", 0), ("balanced-gait", 0)
    }  # fmt: skip
    # BalancedGait's shipped DAgger student at the full budget (run 3, not the residual walker's run 2) and the
    # latest residual PPO are played on BalancedGait's seeds.
    assert [(p.algo, p.env_id, p.seed, p.exp_id) for p in shipped_plays(config)] == [
        ("dagger", "HumanoidWalk-v1", 0, 3), ("dagger", "HumanoidWalk-v1", 1, 3),
        ("ppo", "HumanoidWalk-v1", 0, 0), ("ppo", "HumanoidWalk-v1", 1, 0),
    ]  # fmt: skip
    shipped_config = shipped_plays(config)[0].run_dir() / "HumanoidWalk-v1" / "config.yml"
    assert "teacher: balanced-gait" in shipped_config.read_text()
    # The clip: the teacher, the student trained here, the same shipped student.
    assert [(p.algo, p.folder.endswith("logs"), p.exp_id) for p in demo_panels(config)] == [
        ("balanced-gait", True, 1), ("dagger", True, 1), ("dagger", False, 3)
    ]  # fmt: skip
