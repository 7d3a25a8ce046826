"""Turns a ``--storage`` argument into an Optuna storage that several processes (SQLite file, journal
file) or several machines (any SQLAlchemy URL, e.g. PostgreSQL) can share, with stale-trial
detection: Optuna's heartbeat on the SQL storages, a lease of our own on the journal file, which has
no heartbeat (see ``study.queue``)."""

from __future__ import annotations

import pathlib
import random
import time
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

from humanoid_walk_cli.parsing import UsageError

if TYPE_CHECKING:  # optuna is imported where it is used: the command line starts without it
    import optuna
    from optuna.storages import RetryHeartbeatStaleTrialCallback

JOURNAL_PREFIX = "journal:"
JOURNAL_SUFFIXES = (".log", ".journal", ".jsonl")
SQLITE_SUFFIXES = (".db", ".sqlite", ".sqlite3")
# Optuna marks its heartbeat and retry callback experimental; they are its documented way to recover
# from dead workers, and the warning would be printed by every worker for every storage it opens.
warnings.filterwarnings("ignore", message=".*(heartbeat|RetryHeartbeatStaleTrialCallback|fail_stale_trials).*")
STORAGE_FORMS = (
    "sqlite:///FILE.db or FILE.db (one machine), journal:FILE or FILE.log (Optuna's journal file, one machine), "
    "or an SQLAlchemy URL such as postgresql://USER:PASSWORD@HOST:PORT/DB (many machines)"
)


@dataclass(frozen=True)
class Liveness:
    """How a worker shows that its trial is alive, and what happens to a trial whose worker died.

    :param heartbeat_seconds: seconds between two signs of life of a running trial
    :param grace_seconds: a running trial silent for longer is failed as stale
    :param max_retry: times a stale trial is queued again with the same parameters (None: always)
    """

    heartbeat_seconds: int = 30
    grace_seconds: int = 90
    max_retry: int | None = 3

    def __post_init__(self) -> None:
        if self.heartbeat_seconds < 1:
            raise UsageError(f"--heartbeat: must be >= 1 second, got {self.heartbeat_seconds}")
        if self.grace_seconds <= self.heartbeat_seconds:
            raise UsageError(f"--grace: must exceed --heartbeat ({self.heartbeat_seconds} s), got {self.grace_seconds}")
        if self.max_retry is not None and self.max_retry < 0:
            raise UsageError(f"--max-retry: must be >= 0, got {self.max_retry}")

    def retry_callback(self) -> RetryHeartbeatStaleTrialCallback:
        """Optuna's callback that queues a stale trial again (a WAITING copy with its parameters)."""
        from optuna.storages import RetryHeartbeatStaleTrialCallback

        return RetryHeartbeatStaleTrialCallback(max_retry=self.max_retry)


def storage_kind(url: str) -> str:
    """``"sqlite"``, ``"journal"`` or ``"sql"`` (any other SQLAlchemy URL).

    :param url: the ``--storage`` argument
    :raises UsageError: none of the accepted forms
    """
    if not url or not url.strip():
        raise UsageError(f"--storage: empty; expected {STORAGE_FORMS}")
    if url.startswith(JOURNAL_PREFIX) or url.endswith(JOURNAL_SUFFIXES):
        return "journal"
    if url.startswith("sqlite:") or (("://" not in url) and url.endswith(SQLITE_SUFFIXES)):
        return "sqlite"
    if "://" in url:
        return "sql"
    raise UsageError(f"--storage: cannot tell the storage of {url!r}; expected {STORAGE_FORMS}")


def _sqlite_url(url: str) -> str:
    if url.startswith("sqlite:"):
        return url
    return f"sqlite:///{pathlib.Path(url).resolve()}"


def open_storage(url: str, liveness: Liveness) -> optuna.storages.BaseStorage:
    """The storage behind ``url``, created if it is a new file.

    :param url: the ``--storage`` argument (see ``STORAGE_FORMS``)
    :param liveness: heartbeat and retry settings (applied by Optuna on the SQL storages)
    :raises UsageError: a malformed URL, a missing database driver, a server that does not answer
    """
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    kind = storage_kind(url)
    if kind == "journal":
        path = pathlib.Path(url.removeprefix(JOURNAL_PREFIX))
        if not path.parent.is_dir():
            raise UsageError(f"--storage: the folder of the journal file {str(path)!r} does not exist")
        return JournalStorage(JournalFileBackend(str(path)))
    sql_url = _sqlite_url(url) if kind == "sqlite" else url
    engine_kwargs: dict = {}
    if kind == "sqlite":
        database = sql_url.removeprefix("sqlite:///")
        if database and database != ":memory:" and not pathlib.Path(database).parent.is_dir():
            raise UsageError(f"--storage: the folder of the SQLite file {database!r} does not exist")
        # Several processes write one file: wait for SQLite's lock instead of failing at once.
        engine_kwargs = {"connect_args": {"timeout": 60}}
    else:
        # A server that went away between two trials: test the pooled connection before use.
        engine_kwargs = {"pool_pre_ping": True}
    try:
        return _rdb_storage(sql_url, engine_kwargs, liveness)
    except ImportError as error:
        raise UsageError(
            f"--storage: no database driver for {_redacted(sql_url)} ({error}); for PostgreSQL install "
            "psycopg2-binary (pip install 'humanoid-walk[postgres]')"
        ) from error
    except Exception as error:  # SQLAlchemy's ArgumentError, OperationalError, ...: one line for the user
        message = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise UsageError(f"--storage: cannot open {_redacted(sql_url)}: {message}") from error


def _rdb_storage(url: str, engine_kwargs: dict, liveness: Liveness, attempts: int = 4) -> optuna.storages.RDBStorage:
    """Optuna's SQL storage; a first connection creates its tables.

    Workers started together on a new database race to create the tables and all but one fail
    (PostgreSQL: a unique violation in its catalog; SQLite: "table already exists"). The tables are
    there by then, so the losers simply open the storage again.
    """
    from optuna.storages import RDBStorage
    from sqlalchemy.exc import IntegrityError, OperationalError, ProgrammingError

    for attempt in range(attempts):
        try:
            return RDBStorage(
                url,
                engine_kwargs=engine_kwargs,
                heartbeat_interval=liveness.heartbeat_seconds,
                grace_period=liveness.grace_seconds,
                heartbeat_stale_trial_callback=liveness.retry_callback(),
            )
        except (IntegrityError, ProgrammingError, OperationalError) as error:
            lost_the_race = not isinstance(error, OperationalError) or "already exists" in str(error)
            if not lost_the_race or attempt == attempts - 1:
                raise
            time.sleep(0.5 + random.random())
    raise AssertionError("unreachable")


def _redacted(url: str) -> str:
    """The URL without its password, for error messages."""
    try:
        from sqlalchemy.engine import make_url

        return make_url(url).render_as_string(hide_password=True)
    except Exception:
        return url.split("@")[-1] if "@" in url else url


def has_heartbeat(storage: optuna.storages.BaseStorage) -> bool:
    """True if Optuna itself records heartbeats in ``storage`` (the SQL storages).

    :param storage: a storage from :func:`open_storage`
    """
    from optuna.storages import RDBStorage

    return isinstance(storage, RDBStorage) and storage.get_heartbeat_interval() is not None
