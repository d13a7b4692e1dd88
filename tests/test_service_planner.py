"""The background re-planner's decisions, with the worker's outcome given: a plan is
committed with the events it answers; a failed re-plan commits nothing, keeps the last
good plan, is stored and shown, and is not tried again on the same batch; an event the
day refuses is marked refused, alone when the message names it."""

from __future__ import annotations

import time
from concurrent.futures import Future
from typing import Any

import pytest

import yardopt
from yardopt.service import store
from yardopt.service.clock import DayClock
from yardopt.service.database import connect
from yardopt.service.planner import Outcome, Planner, Settings

from .conftest import INSTANCES


class Given:
    """A stand-in for the worker process: each job answers the next outcome given."""

    def __init__(self, *outcomes: Outcome) -> None:
        self.outcomes = list(outcomes)
        self.jobs: list[tuple[Any, ...]] = []

    def submit(self, job: Any, *args: Any) -> Future[Outcome]:
        self.jobs.append((job.__name__, *args))
        done: Future[Outcome] = Future()
        done.set_result(self.outcomes.pop(0))
        return done


def _day(tmp_path: Any, clock: DayClock) -> tuple[Any, Any, store.StoredPlan]:
    """A stored day on a fresh database, and a plan of it (not committed)."""
    instance = yardopt.read_instance(INSTANCES / "ten_moves.yaml")
    engine = connect(f"sqlite:///{tmp_path / 'day.db'}")
    store.save_day(engine, instance, clock)
    result = yardopt.solve(instance, "nearest")
    plan = store.StoredPlan(0, time.time(), 0.0, "nearest", "", 0.1, dict(result.kpis),
                            result.schedule, result.trajectories)  # fmt: skip
    return engine, instance, plan


@pytest.fixture
def setting(tmp_path):
    clock = DayClock(time.time(), 1000.0, 1.0)
    engine, instance, plan = _day(tmp_path, clock)
    store.commit_plan(engine, plan, [])
    told: list[str] = []
    planner = Planner(engine, instance, clock, Settings(), on_failure=told.append)
    return engine, planner, plan, told


def _events(engine: Any, count: int) -> list[int]:
    bodies = [{"time": 10.0 * i, "kind": "crane_up", "crane": "RMG1"} for i in range(count)]
    return store.append_events(engine, bodies, "tester")


def test_a_plan_is_committed_with_the_events_it_answers(setting):
    engine, planner, plan, _ = setting
    ids = _events(engine, 2)
    planner._pool = Given(Outcome(plan=plan))  # type: ignore[assignment]
    assert planner.step() == 2
    assert [e["answered_by"] for e in store.event_log(engine)] == [2, 2]
    assert store.load_plan(engine, 2).taken_at is not None  # type: ignore[union-attr]
    assert planner.step() is None  # nothing pending: no re-plan
    assert ids


def test_a_failed_replan_commits_nothing_and_is_shown(setting):
    engine, planner, plan, told = setting
    _events(engine, 1)
    pool = Given(
        Outcome(failed="SolverError: the re-planned day is invalid: ..."), Outcome(plan=plan)
    )
    planner._pool = pool  # type: ignore[assignment]
    assert planner.step() is None
    assert store.latest_version(engine) == 1  # the last good plan stays
    assert "invalid" in store.last_failure(engine)["message"]  # type: ignore[index]
    assert told and "invalid" in told[0]
    assert store.count_pending(engine) == 1
    assert planner.step() is None and len(pool.jobs) == 1  # the same batch: not again
    _events(engine, 1)  # news: tried again, with both
    assert planner.step() == 2 and store.count_pending(engine) == 0


def test_an_event_the_day_refuses_is_marked_alone_when_named(setting):
    engine, planner, plan, told = setting
    ids = _events(engine, 3)
    planner._pool = Given(  # type: ignore[assignment]
        Outcome(refused=f"event {ids[1]}: crane: no crane 'RMG9' in the day"), Outcome(plan=plan)
    )
    assert planner.step() is None
    log = {e["id"]: e for e in store.event_log(engine)}
    assert [log[i]["status"] for i in ids] == ["pending", "rejected", "pending"]
    assert "RMG9" in log[ids[1]]["reason"] and told
    assert planner.step() == 2  # the rest at once
    log = {e["id"]: e for e in store.event_log(engine)}
    assert [log[i]["status"] for i in ids] == ["answered", "rejected", "answered"]


def test_events_dated_later_wait_until_the_clock_reaches_them(setting):
    engine, planner, plan, _ = setting
    store.append_events(engine, [{"time": 5000.0, "kind": "crane_up", "crane": "RMG1"}],
                        "tester")  # fmt: skip
    pool = Given(Outcome(plan=plan))
    planner._pool = pool  # type: ignore[assignment]
    assert planner.step() is None and not pool.jobs  # the day is at 1000 s
    planner.clock = DayClock(time.time(), 6000.0, 1.0)
    assert planner.step() == 2


def test_the_first_plan_is_made_when_there_is_none(tmp_path):
    clock = DayClock(time.time(), 0.0, 1.0)
    engine, instance, plan = _day(tmp_path, clock)
    pool = Given(Outcome(plan=plan))
    planner = Planner(engine, instance, clock, Settings(plan_time=3.0))
    planner._pool = pool  # type: ignore[assignment]
    assert planner.step() == 1 and pool.jobs[0][0] == "_first_plan"
