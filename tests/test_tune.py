"""``humanoid-walk tune`` and ``compare --storage``: real Optuna studies on real storages (a SQLite file,
a journal file, a throwaway PostgreSQL server on 127.0.0.1), real agents on tiny budgets, real
worker processes that share a study or are killed in the middle of a trial."""

from __future__ import annotations

import csv
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator

import optuna
import pytest
import yaml
from optuna.trial import TrialState

from humanoid_walk_cli.__main__ import main
from humanoid_walk_cli.algos import ALGOS
from humanoid_walk_cli.study.queue import StudyHandle, claim, create_or_join, fail_stale, work
from humanoid_walk_cli.study.storage import Liveness, open_storage
from humanoid_walk_cli.tune.objective import HYPERPARAMS_ATTR, TuneConfig, objective
from humanoid_walk_cli.tune.spaces import SEARCH_SPACES, search_space

# A trial: 40 decisions (200 control steps) of training, two greedy evaluations of 40 control steps.
TINY = ["--algo", "tree-q", "-n", "40", "--n-evaluations", "2", "--eval-steps", "40", "--heartbeat", "1"]


def _cli(*args: str) -> list[str]:
    return [sys.executable, "-m", "humanoid_walk_cli", *args]


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONUNBUFFERED": "1", "MPLBACKEND": "Agg"}


def _storage_url(kind: str, tmp_path: pathlib.Path, request: pytest.FixtureRequest) -> str:
    if kind == "sqlite":
        return f"sqlite:///{tmp_path / 'studies.db'}"
    if kind == "journal":
        return str(tmp_path / "studies.log")
    return request.getfixturevalue("postgres_url")


def _load(url: str, name: str) -> optuna.Study:
    return optuna.load_study(study_name=name, storage=open_storage(url, Liveness(1, 3)))


def _queue(study: optuna.Study, n: int) -> int:
    for _ in range(n):
        study.enqueue_trial({})
    return n


def _trials_ran(stdout: str) -> list[int]:
    return [int(line.split()[2].rstrip(":")) for line in stdout.splitlines() if line.startswith("tune: trial ")]


# --------------------------------------------------------------------------- PostgreSQL
PG_BIN = sorted(pathlib.Path("/usr/lib/postgresql").glob("*/bin/initdb"))


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture(scope="module")
def postgres_url() -> Iterator[str]:
    """A throwaway PostgreSQL cluster in a temp folder, listening on 127.0.0.1 only, run as ``postgres``."""
    if not PG_BIN:
        pytest.skip("no PostgreSQL server binary (/usr/lib/postgresql/*/bin/initdb): apt-get install postgresql")
    if os.geteuid() != 0:
        pytest.skip("the throwaway PostgreSQL cluster is started as the postgres user, which needs root")
    psycopg2 = pytest.importorskip("psycopg2", reason="psycopg2-binary is the PostgreSQL driver")
    bin_dir = PG_BIN[-1].parent
    # Not under pytest's tmp_path: its parents are root's alone, and the server runs as postgres.
    root = pathlib.Path(tempfile.mkdtemp(prefix="humanoid-walk-pg-"))
    shutil.chown(root, user="postgres")
    data, port = root / "data", _free_port()
    as_postgres = ["runuser", "-u", "postgres", "--"]
    subprocess.run(
        [*as_postgres, str(bin_dir / "initdb"), "-D", str(data), "-U", "postgres", "--auth=trust", "--no-sync"],
        check=True,
        capture_output=True,
    )
    options = f"-p {port} -k {root} -c listen_addresses=127.0.0.1 -c fsync=off"
    pg_ctl = [*as_postgres, str(bin_dir / "pg_ctl"), "-D", str(data), "-l", str(root / "log")]
    subprocess.run([*pg_ctl, "-w", "-o", options, "start"], check=True, capture_output=True)
    try:
        connection = psycopg2.connect(host="127.0.0.1", port=port, user="postgres", dbname="postgres")
        connection.autocommit = True
        connection.cursor().execute("CREATE DATABASE optuna")
        connection.close()
        yield f"postgresql+psycopg2://postgres@127.0.0.1:{port}/optuna"
    finally:
        subprocess.run([*pg_ctl, "-m", "immediate", "stop"], capture_output=True)
        shutil.rmtree(root, ignore_errors=True)


# --------------------------------------------------------------------------- sharing and dying
@pytest.mark.parametrize("kind", ["journal", "postgresql"])
def test_two_processes_share_one_study_without_losing_or_duplicating_a_trial(
    kind: str, tmp_path: pathlib.Path, request: pytest.FixtureRequest
) -> None:
    url = _storage_url(kind, tmp_path, request)
    command = _cli("tune", *TINY, "--n-trials", "4", "--storage", url, "--study-name", "shared", "-f", str(tmp_path))
    # On the journal file one command runs two worker processes (-j 2); on PostgreSQL two commands
    # start at once, as on two machines (racing to create the tables and the study).
    commands = [[*command, "-j", "2"]] if kind == "journal" else [command, command]
    workers = [
        subprocess.Popen(argv, cwd=tmp_path, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for argv in commands
    ]
    outputs = [worker.communicate(timeout=240) for worker in workers]
    for worker, (_, err) in zip(workers, outputs):
        assert worker.returncode == 0, err[-2000:]
    ran = [number for out, _ in outputs for number in _trials_ran(out)]
    # Every trial ran in exactly one worker, and the study holds exactly the four asked for.
    assert sorted(ran) == [0, 1, 2, 3], ran
    study = _load(url, "shared")
    assert [t.number for t in study.trials] == [0, 1, 2, 3]
    assert all(t.state in (TrialState.COMPLETE, TrialState.PRUNED) for t in study.trials)
    assert all(HYPERPARAMS_ATTR in t.user_attrs and t.params for t in study.trials)
    # The best trial's values went into the package's YAML format, keyed by env id.
    best = max((t for t in study.trials if t.state == TrialState.COMPLETE), key=lambda t: t.value)
    entry = yaml.safe_load((tmp_path / "tune" / "shared" / "tree_q.yml").read_text())["HumanoidWalk-v0"]
    for key, value in best.user_attrs[HYPERPARAMS_ATTR].items():
        assert entry[key] == value
    assert entry["policy"] == "TreeQPolicy" and entry["env_wrapper"]


def _wait_for_running_trial(url: str, name: str, worker: subprocess.Popen, timeout: float = 120) -> int:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert worker.poll() is None, worker.communicate()[1][-2000:]
        try:
            for trial in _load(url, name).get_trials(states=(TrialState.RUNNING,)):
                if HYPERPARAMS_ATTR in trial.user_attrs:  # sampled: killed mid-training, not mid-sampling
                    return trial.number
        except KeyError:
            pass  # the study is not created yet
        time.sleep(0.1)
    raise AssertionError("no trial started running")


def test_a_worker_killed_mid_trial_leaves_the_study_for_the_next_worker(tmp_path: pathlib.Path) -> None:
    url = f"sqlite:///{tmp_path / 'studies.db'}"  # Optuna's own heartbeat (the journal's lease: below)
    # Longer trials (100 decisions) so that the kill lands inside one.
    command = _cli(
        "tune", *TINY, "-n", "100", "--grace", "3", "--n-trials", "3", "--storage", url, "--study-name", "dies"
    )
    first = subprocess.Popen(
        command, cwd=tmp_path, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    killed = _wait_for_running_trial(url, "dies", first)
    first.send_signal(signal.SIGKILL)
    first.communicate()
    second = subprocess.run(command, cwd=tmp_path, env=_env(), capture_output=True, text=True, timeout=240)
    assert second.returncode == 0, second.stderr[-2000:]
    trials = _load(url, "dies").trials
    states = {t.number: t.state for t in trials}
    # The dead worker's trial was failed as stale and queued again with the same parameters; the
    # second worker ran the rest, so the study has its three trials and nothing is left running.
    assert states[killed] == TrialState.FAIL
    assert sum(s in (TrialState.COMPLETE, TrialState.PRUNED) for s in states.values()) == 3
    assert not [t for t in trials if t.state in (TrialState.WAITING, TrialState.RUNNING)]
    (retry,) = [t for t in trials if t.system_attrs.get("failed_trial") == killed]
    assert retry.state in (TrialState.COMPLETE, TrialState.PRUNED)
    assert retry.params == next(t for t in trials if t.number == killed).params
    assert sorted(_trials_ran(second.stdout)) == sorted(n for n, s in states.items() if s != TrialState.FAIL)


def test_on_a_journal_file_a_live_trial_keeps_its_lease_and_a_silent_one_is_run_again(
    tmp_path: pathlib.Path,
) -> None:
    liveness = Liveness(heartbeat_seconds=1, grace_seconds=2)
    handle = StudyHandle(open_storage(str(tmp_path / "studies.log"), liveness), "lease", liveness)
    create_or_join(handle, {"command": "tune"}, lambda study: _queue(study, 2))
    # A worker claims trial 0, draws its parameters and dies: no sign of life follows.
    dead = claim(handle, handle.load())
    assert dead is not None and dead.number == 0
    search_space("tree-q")(dead)
    time.sleep(liveness.grace_seconds + 0.5)
    # The next worker's sweep fails it and queues a copy with the same parameters (trial 2).
    assert fail_stale(handle, handle.load()) == [0]
    config = TuneConfig("tree-q", "HumanoidWalk-v0", n_timesteps=40, n_evaluations=1, eval_steps=30)
    stale_seen_while_running: list[list[int]] = []

    def slow_objective(trial: optuna.Trial) -> float:
        if not stale_seen_while_running:
            # Longer than the grace period: another worker's sweep must leave this live trial alone.
            time.sleep(liveness.grace_seconds + 1.0)
            stale_seen_while_running.append(fail_stale(handle, handle.load()))
        return objective(config, trial)

    ran = work(handle, slow_objective, poll_seconds=0.2)
    trials = handle.load().trials
    assert stale_seen_while_running == [[]]
    assert trials[0].state == TrialState.FAIL
    assert sorted(ran) == [1, 2] and all(t.state in (TrialState.COMPLETE, TrialState.PRUNED) for t in trials[1:])
    assert trials[2].system_attrs["failed_trial"] == 0 and trials[2].params == trials[0].params


def test_a_trial_that_raises_fails_alone_and_the_worker_goes_on(tmp_path: pathlib.Path) -> None:
    liveness = Liveness(heartbeat_seconds=1, grace_seconds=3)
    handle = StudyHandle(open_storage(f"sqlite:///{tmp_path / 's.db'}", liveness), "raises", liveness)
    create_or_join(handle, {"command": "tune"}, lambda study: _queue(study, 2))
    # Two evaluations: training must go on in its own env after the one in the middle.
    config = TuneConfig("tree-q", "HumanoidWalk-v0", n_timesteps=20, n_evaluations=2, eval_steps=20)

    def first_one_breaks(trial: optuna.Trial) -> float:
        if trial.number == 0:
            raise RuntimeError("the simulator exploded")
        return objective(config, trial)

    assert work(handle, first_one_breaks) == [0, 1]
    first, second = handle.load().trials
    assert first.state == TrialState.FAIL and first.user_attrs["error"] == "RuntimeError: the simulator exploded"
    assert second.state == TrialState.COMPLETE and list(second.intermediate_values) == [10, 20]


# --------------------------------------------------------------------------- compare over a study
def test_compare_workers_on_one_study_merge_into_one_table(tmp_path: pathlib.Path) -> None:
    url = f"sqlite:///{tmp_path / 'runs.db'}"
    command = _cli(
        "compare", "--algos", "random", "hand-coded", "--envs", "HumanoidWalk-v0", "--seeds", "2",
        "-n", "120", "--eval-steps", "60", "--interval", "0.5", "-j", "1", "-o", "out",
        "--storage", url, "--study-name", "seeds",
    )  # fmt: skip
    machines = [tmp_path / "machine_a", tmp_path / "machine_b"]
    for folder in machines:
        folder.mkdir()
    workers = [
        subprocess.Popen(command, cwd=folder, env=_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for folder in machines
    ]
    outputs = [worker.communicate(timeout=240) for worker in workers]
    for worker, (_, err) in zip(workers, outputs):
        assert worker.returncode == 0, err[-2000:]
    # Two "machines" with separate folders pulled the four runs from one study; each wrote the merged
    # table and figure with all four, also the runs the other one ran.
    for folder in machines:
        out = folder / "out"
        with (out / "results.csv").open() as stream:
            table = list(csv.DictReader(stream))
        assert len(table) == 2 and (out / "forward_velocity.png").stat().st_size > 0
        assert {row["seeds"] for row in table} == {"2"}, table
    trials = _load(url, "seeds").trials
    assert len(trials) == 4 and all(t.state == TrialState.COMPLETE for t in trials)
    runs = sorted((t.user_attrs["run"]["algo"], t.user_attrs["run"]["seed"]) for t in trials)
    assert runs == [("hand-coded", 0), ("hand-coded", 1), ("random", 0), ("random", 1)]


# --------------------------------------------------------------------------- search spaces
@pytest.mark.parametrize("algo", sorted(SEARCH_SPACES))
def test_every_search_space_gives_arguments_its_agent_accepts(algo: str, tmp_path: pathlib.Path) -> None:
    assert algo in ALGOS, f"a search space for {algo!r}, which the command line does not know"
    from humanoid_walk_cli.train import build_venv

    config = TuneConfig(algo, "HumanoidWalk-v0", n_timesteps=10, log_folder=str(tmp_path))
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=1), direction="maximize")
    for _ in range(2):
        trial = study.ask()
        run = config.prepare(SEARCH_SPACES[algo](trial), trial.number)
        venv = build_venv(run, 1, 0, monitor=False)
        try:
            agent = run.spec.build(venv, run.settings, 0, None)  # raises on an argument it rejects
            assert agent is not None
        finally:
            venv.close()
        study.tell(trial, 0.0)


def test_a_tree_q_trial_that_goes_badly_is_pruned(tmp_path: pathlib.Path) -> None:
    config = TuneConfig("tree-q", "HumanoidWalk-v0", n_timesteps=40, n_evaluations=2, eval_steps=30)
    # A pruner that prunes everything past its warm-up: the first intermediate report stops training.
    study = optuna.create_study(direction="maximize", pruner=optuna.pruners.ThresholdPruner(lower=1e9))
    trial = study.ask()
    with pytest.raises(optuna.TrialPruned, match="pruned at step 20"):
        objective(config, trial)
    assert list(study.trials[0].intermediate_values) == [20]


# --------------------------------------------------------------------------- bad input
def _error_line(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    return capsys.readouterr().err.strip().splitlines()[-1]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--algo", "random"], "--algo: 'random' has no search space; allowed: tree-q"),
        (["--algo", "tree-q", "--n-trials", "0"], "--n-trials: must be >= 1, got 0"),
        (["--algo", "tree-q", "-j", "0"], "-j/--jobs: must be >= 1, got 0"),
        (["--algo", "tree-q", "--env", "Walker-v9"], "--env: unknown env 'Walker-v9'"),
        (["--algo", "tree-q", "--storage", "just-a-name"], "--storage: cannot tell the storage of 'just-a-name'"),
        (["--algo", "tree-q", "--storage", "/no/such/folder/s.db"], "--storage: the folder of the SQLite file"),
        (["--algo", "tree-q", "--storage", "/no/such/folder/s.log"], "--storage: the folder of the journal file"),
        (["--algo", "tree-q", "--sampler", "grid"], "--sampler: unknown 'grid'; allowed: tpe, random"),
        (["--algo", "tree-q", "--heartbeat", "5", "--grace", "5"], "--grace: must exceed --heartbeat (5 s), got 5"),
        (["--algo", "tree-q", "--hyperparams", "n_step"], "--hyperparams: expected key:value"),
        (["--algo", "tree-q", "--hyperparams", "n_step:0"], "--hyperparams: tree-q rejects {'n_step': 0}: n_step must"),
    ],
)
def test_bad_tune_input_gives_one_line_and_exit_code_2(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str], tmp_path: pathlib.Path
) -> None:
    line = _error_line(capsys, ["tune", "-f", str(tmp_path), *argv])
    assert line.startswith("humanoid-walk tune: error: ") and message in line, line


def test_a_server_that_does_not_answer_is_a_clear_error(
    capsys: pytest.CaptureFixture[str], tmp_path: pathlib.Path
) -> None:
    port = _free_port()  # nothing listens there
    url = f"postgresql+psycopg2://nobody:secret@127.0.0.1:{port}/optuna"
    line = _error_line(capsys, ["tune", "--algo", "tree-q", "-f", str(tmp_path), "--storage", url])
    assert f"--storage: cannot open postgresql+psycopg2://nobody:***@127.0.0.1:{port}/optuna" in line
    assert "secret" not in line


def test_joining_a_study_made_with_other_settings_is_refused(
    capsys: pytest.CaptureFixture[str], tmp_path: pathlib.Path
) -> None:
    url = f"sqlite:///{tmp_path / 'studies.db'}"
    handle = StudyHandle(open_storage(url, Liveness(1, 3)), "mine")
    create_or_join(handle, {"command": "tune", "algo": "dqn"}, lambda study: 0)
    argv = ["tune", "--algo", "tree-q", "--storage", url, "--study-name", "mine", "-f", str(tmp_path)]
    line = _error_line(capsys, argv)
    assert "--study-name: study 'mine' was made with other settings (algo: 'dqn' there, 'tree-q' here" in line



def test_compare_with_a_bad_storage_gives_one_line_and_exit_code_2(
    capsys: pytest.CaptureFixture[str], tmp_path: pathlib.Path
) -> None:
    argv = ["compare", "--algos", "random", "--envs", "HumanoidWalk-v0", "-o", str(tmp_path), "--storage", "nowhere"]
    line = _error_line(capsys, argv)
    assert line.startswith("humanoid-walk compare: error: --storage: cannot tell the storage of 'nowhere'"), line
