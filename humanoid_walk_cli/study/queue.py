"""An Optuna study as a work queue that many processes or machines pull from: the study is created
once with all its trials WAITING, each worker claims one at a time (Optuna's own atomic WAITING ->
RUNNING transition), keeps it alive with a heartbeat, and tells its result; a trial whose worker died
goes stale, is failed and queued again with the same parameters, and the next worker picks it up.

Claiming only queued trials, instead of ``study.optimize``'s "pop a queued trial or create a new
one", is what makes the total exact: two workers racing for the last queued trial cannot make the
study one trial longer. ``tune`` queues K empty trials (the sampler fills them in); ``compare``
queues one trial per run, its description in the trial's user attributes."""

from __future__ import annotations

import json
import math
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import optuna
from optuna.exceptions import DuplicatedStudyError, UpdateFinishedTrialError
from optuna.trial import TrialState

from humanoid_walk_cli.parsing import UsageError
from humanoid_walk_cli.study.storage import Liveness, has_heartbeat

#: Study user attribute: how many trials the study's creator queued (set once they all are).
QUEUE_SIZE_KEY = "queue_size"
#: Study user attribute: the settings the study was made with, checked when a worker joins.
PURPOSE_KEY = "purpose"
#: Trial system attribute: the last sign of life (epoch seconds) on storages without a heartbeat.
LEASE_KEY = "humanoid_walk:lease"
UNFINISHED = (TrialState.WAITING, TrialState.RUNNING)

Objective = Callable[[optuna.Trial], float]
STALE_MESSAGE = "trial {number} was failed as stale by another worker meanwhile; its result is dropped (a copy reruns)"


@dataclass
class StudyHandle:
    """How a worker reaches its study.

    :param storage: the storage (from ``study.storage.open_storage``)
    :param study_name: the study's name
    :param liveness: heartbeat and retry settings
    :param sampler: the sampler of this worker (None: Optuna's default, TPE)
    :param pruner: the pruner of this worker (None: no pruning)
    """

    storage: optuna.storages.BaseStorage
    study_name: str
    liveness: Liveness = field(default_factory=Liveness)
    sampler: optuna.samplers.BaseSampler | None = None
    pruner: optuna.pruners.BasePruner | None = None

    def load(self) -> optuna.Study:
        """A fresh view of the study (its trial cache is new, so samplers see every finished trial)."""
        return optuna.load_study(
            study_name=self.study_name, storage=self.storage, sampler=self.sampler, pruner=self.pruner
        )


def create_or_join(
    handle: StudyHandle,
    purpose: dict[str, Any],
    queue: Callable[[optuna.Study], int],
    wait_seconds: float = 120.0,
) -> optuna.Study:
    """Create the study and fill its queue, or join a study another worker created.

    Exactly one of several workers starting at once wins ``create_study``; it calls ``queue`` and then
    publishes the queue's size, which the others wait for before they start pulling.

    :param handle: the study
    :param purpose: what the study is for (JSON values: the settings every trial shares); joining a
        study made with other settings is refused, since its trials would not be comparable
    :param queue: fills the new study with WAITING trials and returns how many it queued
    :param wait_seconds: how long a joining worker waits for the creator to publish the queue
    :raises UsageError: the study exists for another purpose, or its queue never appeared
    """
    if not handle.study_name or not handle.study_name.strip():
        raise UsageError("--study-name: must not be empty")
    try:
        study = optuna.create_study(
            study_name=handle.study_name,
            storage=handle.storage,
            sampler=handle.sampler,
            pruner=handle.pruner,
            direction="maximize",
            load_if_exists=False,
        )
    except DuplicatedStudyError:
        study = handle.load()
    else:
        study.set_user_attr(PURPOSE_KEY, purpose)
        study.set_user_attr(QUEUE_SIZE_KEY, queue(study))
        return study
    deadline = time.monotonic() + wait_seconds
    while QUEUE_SIZE_KEY not in study.user_attrs:
        if time.monotonic() > deadline:
            raise UsageError(
                f"--study-name: study {handle.study_name!r} exists but its creator never queued its trials; "
                "pick another name or delete it (optuna delete-study)"
            )
        time.sleep(0.5)
        study = handle.load()
    made_for = study.user_attrs.get(PURPOSE_KEY) or {}
    # Through JSON, as the storage keeps it (tuples come back as lists).
    wanted = json.loads(json.dumps(purpose))
    differing = sorted(k for k in set(made_for) | set(wanted) if made_for.get(k) != wanted.get(k))
    if differing:
        described = "; ".join(f"{k}: {made_for.get(k)!r} there, {wanted.get(k)!r} here" for k in differing)
        raise UsageError(
            f"--study-name: study {handle.study_name!r} was made with other settings ({described}); "
            "use the same settings or another study name"
        )
    return study


def extend_queue(study: optuna.Study, total: int, queue_more: Callable[[optuna.Study, int], None]) -> int:
    """Grow a joined study's queue to ``total`` trials (a later command asking for more trials).

    Run it from one process at a time: two processes extending at once would both add the difference.

    :param study: the study
    :param total: the number of trials wanted in all
    :param queue_more: queues that many more WAITING trials
    :return: the queue's size afterwards
    """
    size = int(study.user_attrs.get(QUEUE_SIZE_KEY, 0))
    if total > size:
        queue_more(study, total - size)
        study.set_user_attr(QUEUE_SIZE_KEY, total)
        return total
    return size


class Heartbeat:
    """Signs of life of one running trial, from a background thread, while the objective runs.

    :param handle: the study
    :param trial_id: the storage's id of the trial
    """

    def __init__(self, handle: StudyHandle, trial_id: int) -> None:
        self.handle = handle
        self.trial_id = trial_id
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name=f"heartbeat-{trial_id}", daemon=True)

    def beat(self) -> None:
        """One sign of life: Optuna's heartbeat row on SQL storages, our lease attribute elsewhere."""
        storage = self.handle.storage
        if has_heartbeat(storage):
            storage.record_heartbeat(self.trial_id)  # type: ignore[attr-defined]
        else:
            storage.set_trial_system_attr(self.trial_id, LEASE_KEY, time.time())

    def _run(self) -> None:
        while not self._stop.wait(self.handle.liveness.heartbeat_seconds):
            try:
                self.beat()
            except UpdateFinishedTrialError:
                return  # told meanwhile (or failed as stale by another worker): nothing left to keep alive
            except Exception as error:  # a storage hiccup: keep beating, or the trial goes stale while it runs
                print(f"heartbeat of trial id {self.trial_id}: {type(error).__name__}: {error}", file=sys.stderr)

    def __enter__(self) -> Heartbeat:
        self.beat()
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


def _last_sign_of_life(trial: optuna.trial.FrozenTrial) -> float:
    start = trial.datetime_start.timestamp() if trial.datetime_start is not None else 0.0
    return max(float(trial.system_attrs.get(LEASE_KEY, 0.0)), start)


def fail_stale(handle: StudyHandle, study: optuna.Study) -> list[int]:
    """Fail the running trials whose worker fell silent, and queue them again (``Liveness.max_retry``).

    :param handle: the study
    :param study: a fresh view of it
    :return: the numbers of the trials failed here
    """
    if has_heartbeat(handle.storage):
        before = {t.number for t in study.get_trials(deepcopy=False, states=(TrialState.FAIL,))}
        # Optuna's own sweep: fails trials whose heartbeat is older than the grace period and runs the
        # storage's retry callback on each.
        optuna.storages.fail_stale_trials(study)
        after = handle.load().get_trials(deepcopy=False, states=(TrialState.FAIL,))
        return sorted(t.number for t in after if t.number not in before)
    failed = []
    now = time.time()
    for trial in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        if now - _last_sign_of_life(trial) <= handle.liveness.grace_seconds:
            continue
        try:
            # FrozenTrial keeps the storage id private; Optuna's own queue code reads it the same way.
            if not handle.storage.set_trial_state_values(trial._trial_id, state=TrialState.FAIL):
                continue
        except UpdateFinishedTrialError:
            continue  # another worker failed it first
        failed.append(trial.number)
        handle.liveness.retry_callback()(study, handle.storage.get_trial(trial._trial_id))
    return failed


def claim(handle: StudyHandle, study: optuna.Study) -> optuna.Trial | None:
    """Take one WAITING trial, or None if there is none left.

    :param handle: the study
    :param study: a fresh view of it
    """
    for frozen in study.get_trials(deepcopy=False, states=(TrialState.WAITING,)):
        try:
            # The storage changes WAITING -> RUNNING for exactly one caller (False or the error for the rest).
            if not handle.storage.set_trial_state_values(frozen._trial_id, state=TrialState.RUNNING):
                continue
        except UpdateFinishedTrialError:
            continue
        # As Study.ask builds it; the constructor hands the sampler this trial's queued parameters.
        return optuna.Trial(study, frozen._trial_id)
    return None


def _tell(study: optuna.Study, trial: optuna.Trial, value: float | None = None, **state: Any) -> TrialState:
    """``study.tell``; a trial that another worker failed as stale meanwhile stays failed (its copy counts)."""
    frozen = study.tell(trial, value, skip_if_finished=True, **state)
    if frozen.state == TrialState.FAIL and state.get("state") != TrialState.FAIL:
        print(STALE_MESSAGE.format(number=trial.number), file=sys.stderr)
    return frozen.state


def run_trial(handle: StudyHandle, study: optuna.Study, trial: optuna.Trial, objective: Objective) -> TrialState:
    """Run the objective on a claimed trial under a heartbeat and tell the study how it ended.

    An exception fails the trial (its message in the user attribute ``error``) and the worker goes
    on with the next one; Ctrl-C fails it, queues it again and stops the worker.

    :param handle: the study
    :param study: the view the trial was claimed from
    :param trial: the claimed trial
    :param objective: returns the trial's value, or raises ``optuna.TrialPruned``
    """
    try:
        with Heartbeat(handle, trial._trial_id):
            try:
                value = objective(trial)
            except optuna.TrialPruned:
                return _tell(study, trial, state=TrialState.PRUNED)
            except KeyboardInterrupt:
                # Stopped by the user, not by the trial: queue it again for the next worker, as a stale one is
                # (unless a sweep already did, having found it stale).
                if handle.storage.get_trial(trial._trial_id).state == TrialState.RUNNING:
                    frozen = study.tell(trial, state=TrialState.FAIL, skip_if_finished=True)
                    handle.liveness.retry_callback()(study, frozen)
                raise
            except UpdateFinishedTrialError:
                raise
            except Exception as error:  # one bad trial must not stop the sweep
                trial.set_user_attr("error", f"{type(error).__name__}: {error}")
                print(f"trial {trial.number} failed: {type(error).__name__}: {error}", file=sys.stderr)
                return _tell(study, trial, state=TrialState.FAIL)
            if math.isnan(value):
                trial.set_user_attr("error", "the objective returned NaN")
                return _tell(study, trial, state=TrialState.FAIL)
            return _tell(study, trial, value)
    except UpdateFinishedTrialError:
        # Another worker failed it as stale meanwhile (this worker fell silent for longer than the grace
        # period) and queued a copy: that copy's result counts, this one is dropped.
        print(STALE_MESSAGE.format(number=trial.number), file=sys.stderr)
        return TrialState.FAIL


def work(handle: StudyHandle, objective: Objective, poll_seconds: float = 1.0) -> list[int]:
    """Pull trials until the study has none WAITING or RUNNING (so every worker ends with the study
    complete, its stale trials retried), and return the numbers this worker ran.

    :param handle: the study
    :param objective: the trial's work
    :param poll_seconds: pause while other workers' trials are still running
    """
    ran: list[int] = []
    while True:
        study = handle.load()
        fail_stale(handle, study)
        trial = claim(handle, study)
        if trial is not None:
            run_trial(handle, study, trial, objective)
            ran.append(trial.number)
            continue
        if not handle.load().get_trials(deepcopy=False, states=UNFINISHED):
            return ran
        time.sleep(poll_seconds)


def counts(study: optuna.Study) -> dict[str, int]:
    """Trials per state, for the end-of-run line.

    :param study: the study
    """
    out: dict[str, int] = {}
    for trial in study.get_trials(deepcopy=False):
        out[trial.state.name.lower()] = out.get(trial.state.name.lower(), 0) + 1
    return out
