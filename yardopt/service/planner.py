"""The background re-planner: events and completions in the log, a new version out.

One thread takes the events known by the day's ``now`` that no plan has answered yet
(a batch: whatever arrived while the last re-plan ran), and hands the re-plan to one
worker process, so the search (compiled kernels that hold the interpreter's lock)
never stalls the API. The worker re-plans with :func:`yardopt.day.replanning.replan`
from the plan being worked (warm: its order and dispatch order), on every event of the
day so far, and validates the whole day; the thread commits the plan together with
the marks on the events it answers (:func:`yardopt.service.store.commit_plan`). A
re-plan that fails is never committed: the last good plan stays, the failure is
stored and shown, and an event the day refuses is marked refused with the reason.
"""

from __future__ import annotations

import json
import logging
import math
import os
import re
import threading
import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from multiprocessing import get_context
from typing import Any

from sqlalchemy import Engine

from yardopt.api import prepare, solve
from yardopt.day.events import event_from_mapping
from yardopt.day.replanning import replan
from yardopt.errors import InvalidArgument, ModelError, YardoptError
from yardopt.io.instance_file import instance_to_dict, parse_instance
from yardopt.io.schedule import Plan
from yardopt.model import Instance
from yardopt.result import Result
from yardopt.service import store
from yardopt.service.clock import DayClock
from yardopt.sources import YardSource

log = logging.getLogger("yardopt")

#: What an error names when an event of the log is to blame: ``event 12``.
BLAMED = re.compile(r"\bevent (\d+)\b")


@dataclass(frozen=True)
class Settings:
    """How the service plans.

    Attributes
    ----------
    plan_time
        Seconds for the day's first plan (``fleet``).
    replan_time
        Seconds for a re-plan, the whole call: the batch's events are answered within
        about this much wall time of being taken (plus the commit).
    seed
        The searches' seed.
    stability, horizon, slack
        As :func:`yardopt.day.replanning.replan` takes them.
    tick
        Wall seconds between looks at the log when nothing wakes the thread (events
        dated later come due, the clock runs on).
    quiet
        No notice from the worker (its kernels compiling the first time).
    """

    plan_time: float = 30.0
    replan_time: float = 0.7
    seed: int = 0
    stability: float = 300.0
    horizon: float = 3600.0
    slack: float = 0.0
    tick: float = 0.5
    quiet: bool = False


# ------------------------------------------------------------------- the worker process

_DAY: dict[str, Instance] = {}


def _start_worker(document: str, name: str, quiet: bool) -> None:
    """The worker's day, read once, and its kernels compiled once (outside any re-plan,
    announced on stderr unless ``quiet``)."""
    notices = logging.StreamHandler()
    notices.setFormatter(logging.Formatter("yardopt serve: %(message)s"))
    log.addHandler(notices)
    log.setLevel(logging.ERROR if quiet else logging.WARNING)
    _DAY["instance"] = parse_instance(json.loads(document), name=name)
    threading.Thread(target=_end_with, args=(os.getppid(),), daemon=True).start()
    prepare("fleet")


def _end_with(parent: int) -> None:
    """End this worker when the service's process is gone: killed (SIGKILL, a power
    cut's restart), it cannot tell its pool, and the pool's queue keeps the worker
    waiting for ever."""
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(0)


def _ready() -> bool:
    return "instance" in _DAY


@dataclass(frozen=True)
class Outcome:
    """What the worker made: a plan, or why not (``refused``: the day refuses an event,
    naming it; ``failed``: anything else, a bug or an invalid plan)."""

    plan: store.StoredPlan | None = None
    refused: str | None = None
    failed: str | None = None


def _planned(result: Result, now: float, made_at: float) -> store.StoredPlan:
    if result.schedule is None:
        raise YardoptError("the solver returned no schedule")
    figures = {k: float(v) for k, v in (result.kpis or {}).items() if math.isfinite(float(v))}
    return store.StoredPlan(0, made_at, now, result.solver, result.message,
                            float(result.runtime), figures, result.schedule.reset_index(drop=True),
                            None if result.trajectories is None
                            else result.trajectories.reset_index(drop=True))  # fmt: skip


def _first_plan(now: float, settings: Settings) -> Outcome:
    """The day's first plan (every move, ``fleet``)."""
    instance = _DAY["instance"]
    try:
        result = solve(YardSource(instance), "fleet", time_limit=settings.plan_time,
                       seed=settings.seed)  # fmt: skip
        return Outcome(plan=_planned(result, now, time.time()))
    except Exception as err:  # stored and shown; the service goes on
        return Outcome(failed=f"{type(err).__name__}: {err}")


def _replanned(
    schedule: Any,
    trajectories: Any,
    events: Sequence[tuple[int, Mapping[str, Any]]],
    now: float,
    settings: Settings,
) -> Outcome:
    """The rest of the day planned again at ``now`` from the plan being worked."""
    started = time.perf_counter()
    instance = _DAY["instance"]
    try:
        given = [event_from_mapping(body, f"event {i}", instance.start) for i, body in events]
        result = replan(
            instance, Plan(schedule, trajectories), given, now, solver="fleet",
            time_limit=settings.replan_time, seed=settings.seed,
            stability=settings.stability, horizon=settings.horizon, slack=settings.slack,
            started=started, trusted=True,  # a committed plan: validated when it was made
        )  # fmt: skip
    except (ModelError, InvalidArgument) as err:  # the day refuses an event
        return Outcome(refused=str(err))
    except Exception as err:  # a bug: stored and shown; the last good plan stays
        return Outcome(failed=f"{type(err).__name__}: {err}")
    return Outcome(plan=_planned(result, now, time.time()))


# --------------------------------------------------------------------- the thread


class Planner:
    """Re-plans in the background, on the service's one database.

    Parameters
    ----------
    engine
        The service's database.
    instance, clock
        The day and its clock.
    settings
        How it plans.
    on_commit
        Called with the new version and its ``now`` after each commit (from this
        thread: the app hands it to its event loop).
    on_failure
        Called with the message of each re-plan not committed.
    """

    def __init__(
        self,
        engine: Engine,
        instance: Instance,
        clock: DayClock,
        settings: Settings,
        on_commit: Callable[[int, float], None] = lambda version, now: None,
        on_failure: Callable[[str], None] = lambda message: None,
    ) -> None:
        self.engine, self.instance, self.clock, self.settings = engine, instance, clock, settings
        self.on_commit, self.on_failure = on_commit, on_failure
        self.latencies: list[float] = []
        self.busy = False
        self._wake = threading.Event()
        self._stop = threading.Event()
        self._failed: frozenset[int] = frozenset()
        self._pool: ProcessPoolExecutor | None = None
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        """Start the worker process (it compiles the kernels once, if needed) and the
        thread."""
        document = json.dumps(instance_to_dict(self.instance), allow_nan=False)
        self._pool = ProcessPoolExecutor(
            1, mp_context=get_context("spawn"), initializer=_start_worker,
            initargs=(document, self.instance.name, self.settings.quiet),
        )  # fmt: skip
        # the worker starts (imports, compiled kernels loaded) now, not in the first
        # re-plan: a pool starts its processes at the first job
        self._pool.submit(_ready).result()
        self._thread = threading.Thread(target=self._run, name="yardopt-planner", daemon=True)
        self._thread.start()

    def wake(self) -> None:
        """Look at the log now (new events, a completion)."""
        self._wake.set()

    def stop(self) -> None:
        self._stop.set()
        self._wake.set()
        if self._thread is not None:
            self._thread.join(timeout=30)
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self.step()
            except Exception as err:  # the database went away, a bug: logged, retried
                log.exception("re-planning failed")
                self.on_failure(f"{type(err).__name__}: {err}")
                time.sleep(1.0)
            self._wake.wait(timeout=self.settings.tick)
            self._wake.clear()

    def step(self) -> int | None:
        """One look at the log: the first plan if there is none, else a re-plan of the
        events due by now that no plan has answered; the version committed, if any."""
        assert self._pool is not None, "start() first"
        now = self.clock.now()
        if store.latest_version(self.engine) is None:
            return self._commit(self._pool.submit(_first_plan, now, self.settings).result(), [])
        batch = store.pending_ids(self.engine, now)
        if not batch or frozenset(batch) == self._failed:
            return None
        current = store.load_plan(self.engine)
        assert current is not None
        events = [(e.id, e.fields) for e in store.live_events(self.engine, now)]
        taken, taken_at = time.perf_counter(), time.time()
        # planned from the day's time it will be committed at: what the cranes begin
        # while it runs stays as the plan being worked has it (a move the crane has
        # begun is never moved by a plan that arrives after)
        at = max(now + self.settings.replan_time * self.clock.speed, current.now)
        self.busy = True
        try:
            job = self._pool.submit(_replanned, current.schedule, current.trajectories,
                                    events, at, self.settings)  # fmt: skip
            outcome = job.result()
        finally:
            self.busy = False
        if outcome.refused is not None:
            self._refuse(outcome.refused, batch, at)
            return None
        if outcome.plan is not None:
            outcome = replace(outcome, plan=replace(outcome.plan, taken_at=taken_at))
        version = self._commit(outcome, batch)
        if version is not None:
            self.latencies.append(time.perf_counter() - taken)
        else:
            self._failed = frozenset(batch)  # tried again when another event comes
        return version

    def _commit(self, outcome: Outcome, batch: list[int]) -> int | None:
        if outcome.plan is None:
            message = outcome.failed or "no plan"
            store.record_failure(self.engine, self.clock.now(), message, batch)
            log.warning("re-plan not committed: %s", message)
            self.on_failure(message)
            return None
        version = store.commit_plan(self.engine, outcome.plan, batch)
        self._failed = frozenset()
        self.on_commit(version, outcome.plan.now)
        return version

    def _refuse(self, message: str, batch: list[int], now: float) -> None:
        """The day refuses an event: the one the message names (else the batch) is
        marked refused with the reason, and the rest is re-planned at once."""
        blamed = [int(m) for m in BLAMED.findall(message)]
        refused = [i for i in blamed if i in batch] or batch
        store.reject_events(self.engine, refused, message)
        store.record_failure(self.engine, now, f"refused: {message}", refused)
        log.warning("event refused by the day: %s", message)
        self.on_failure(f"refused: {message}")
        self._wake.set()


__all__ = ["Outcome", "Planner", "Settings"]
