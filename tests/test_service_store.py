"""The service's state without a server: the schema the migrations build (on SQLite and
on a real PostgreSQL), plans stored and read back exactly, versions and event marks in
one transaction, tokens, the clock, and what the API answers from a stored plan."""

from __future__ import annotations

import datetime as dt
import math
import time

import numpy as np
import pandas as pd
import pytest
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from hypothesis import given
from hypothesis import strategies as st

import yardopt
from yardopt.errors import InvalidArgument
from yardopt.service import codec, schema, store, views
from yardopt.service.clock import DayClock
from yardopt.service.database import connect, engine_for
from yardopt.service.tokens import Access, digest, parse_role

from .conftest import INSTANCES
from .postgres import new_database, postgres_empty_url, postgres_url

__all__ = ["postgres_empty_url", "postgres_url"]


@pytest.fixture(params=["sqlite", "postgresql"])
def engine(request, tmp_path):
    url = f"sqlite:///{tmp_path / 'day.db'}" if request.param == "sqlite" else new_database(request)
    made = connect(url)
    yield made
    made.dispose()


@pytest.fixture(scope="module")
def day_plan():
    instance = yardopt.read_instance(INSTANCES / "prncs_55_2rmg.yaml")
    result = yardopt.solve(instance, "fleet", max_iterations=2000, time_limit=None)
    return instance, result


def _stored(result, now: float = 0.0) -> store.StoredPlan:
    return store.StoredPlan(0, time.time(), now, result.solver, result.message, 1.0,
                            dict(result.kpis), result.schedule, result.trajectories)  # fmt: skip


# ------------------------------------------------------------------------ the schema


def test_the_migrations_build_exactly_the_declared_tables(engine):
    with engine.connect() as db:
        differences = compare_metadata(MigrationContext.configure(db), schema.metadata)
    assert differences == []


def test_migrating_twice_changes_nothing(engine):
    connect(engine.url.render_as_string(hide_password=False))  # at head already: a no-op
    with engine.connect() as db:
        assert compare_metadata(MigrationContext.configure(db), schema.metadata) == []


@pytest.mark.parametrize(
    ("url", "problem"),
    [
        ("not a url", "not a database URL"),
        ("mysql://root@localhost/day", "not supported"),
        ("sqlite://", "must be a file"),
        ("sqlite:///:memory:", "must be a file"),
    ],
    ids=["garbage", "mysql", "sqlite-memory", "sqlite-memory-named"],
)
def test_a_database_url_the_service_cannot_keep_a_day_in_is_refused(url, problem):
    with pytest.raises(InvalidArgument, match=problem):
        engine_for(url)


# ------------------------------------------------------------------------ plans stored


def test_a_plan_reads_back_exactly(engine, day_plan):
    _, result = day_plan
    version = store.commit_plan(engine, _stored(result, 12.5), [])
    back = store.load_plan(engine, version)
    assert back is not None and back.now == 12.5
    pd.testing.assert_frame_equal(back.schedule, result.schedule.reset_index(drop=True))
    pd.testing.assert_frame_equal(back.trajectories, result.trajectories.reset_index(drop=True))
    assert back.kpis == pytest.approx(dict(result.kpis))


frames = st.integers(0, 12).flatmap(
    lambda n: st.fixed_dictionaries({
        "id": st.lists(st.text(max_size=8), min_size=n, max_size=n),
        "seq": st.lists(st.integers(-(2**53), 2**53), min_size=n, max_size=n),
        "x": st.lists(st.floats(allow_infinity=False) | st.just(math.nan), min_size=n,
                      max_size=n),
        "maybe": st.lists(st.none() | st.text(max_size=4), min_size=n, max_size=n),
    })
)  # fmt: skip


@given(frames)
def test_any_table_reads_back_as_it_was(columns):
    frame = pd.DataFrame(columns)
    frame["seq"] = frame["seq"].astype(np.int64)
    frame["x"] = frame["x"].astype(float)
    back = codec.decode(codec.encode(frame))
    assert list(back.columns) == list(frame.columns) and len(back) == len(frame)
    assert back["id"].tolist() == frame["id"].tolist()
    assert back["seq"].tolist() == frame["seq"].tolist()
    assert np.array_equal(back["x"].to_numpy(float), frame["x"].to_numpy(float), equal_nan=True)
    assert [None if pd.isna(v) else v for v in back["maybe"]] == columns["maybe"]


def test_versions_only_grow_and_each_event_is_answered_by_one(engine, day_plan):
    _, result = day_plan
    ids = store.append_events(engine, [{"time": 5.0, "kind": "crane_up", "crane": "RMG1"},
                                       {"time": 9.0, "kind": "crane_up", "crane": "RMG2"}],
                              "tester")  # fmt: skip
    assert store.pending_ids(engine, 6.0) == ids[:1]  # the second is not known yet
    first = store.commit_plan(engine, _stored(result), ids[:1])
    second = store.commit_plan(engine, _stored(result), ids)
    assert (first, second) == (1, 2)
    log = {e["id"]: e for e in store.event_log(engine)}
    assert [log[i]["answered_by"] for i in ids] == [1, 2]  # an answered event stays so
    assert store.count_pending(engine) == 0


def test_a_refused_event_is_left_out_of_the_day(engine):
    ids = store.append_events(engine, [{"time": 1.0, "kind": "crane_up", "crane": "RMG1"}] * 2,
                              "tester")  # fmt: skip
    store.reject_events(engine, ids[:1], "no such outage")
    assert [e.id for e in store.live_events(engine, math.inf)] == ids[1:]
    assert store.event_log(engine)[0]["reason"] == "no such outage"


def test_a_job_is_reported_done_once(engine):
    store.add_completion(engine, "G1", "RMG1", 10.0, "cab")
    with pytest.raises(InvalidArgument, match="already"):
        store.add_completion(engine, "G1", "RMG1", 11.0, "cab")
    assert store.done_moves(engine) == {"G1": ("RMG1", 10.0)}


def test_a_completion_and_the_delay_it_implies_are_one_write(engine):
    delay = {"time": 30.0, "kind": "move_delay", "move": "G1", "extra": 12.0}
    store.add_completion(engine, "G1", "RMG1", 30.0, "cab", delay, [30.0])
    with pytest.raises(InvalidArgument):  # the second report fails whole: no second delay
        store.add_completion(engine, "G1", "RMG1", 31.0, "cab", delay, [31.0])
    assert [e["event"]["kind"] for e in store.event_log(engine)] == ["move_delay"]


def test_the_day_and_its_clock_read_back(engine):
    instance = yardopt.read_instance(INSTANCES / "ten_moves.yaml")
    store.save_day(engine, instance, DayClock(1000.0, 60.0, 10.0))
    loaded = store.load_day(engine)
    assert loaded is not None and loaded[0] == instance
    assert loaded[1] == DayClock(1000.0, 60.0, 10.0)


# ------------------------------------------------------------------------ tokens


def test_tokens_are_checked_by_their_hash_and_end_when_revoked(engine):
    token = store.add_token(engine, "cab1", "crane", "RMG1")
    assert store.access_of(engine, token) == Access("cab1", "crane", "RMG1")
    assert store.access_of(engine, token + "x") is None
    assert store.access_of(engine, digest(token)) is None  # the stored hash is no token
    store.revoke_token(engine, "cab1")
    assert store.access_of(engine, token) is None
    with pytest.raises(InvalidArgument, match="no live token"):
        store.revoke_token(engine, "cab1")


@pytest.mark.parametrize(
    ("text", "role"),
    [("planner", ("planner", None)), ("viewer", ("viewer", None)),
     ("crane:RMG1", ("crane", "RMG1"))],
    ids=["planner", "viewer", "crane"],
)  # fmt: skip
def test_roles_read(text, role):
    assert parse_role(text) == role


@pytest.mark.parametrize("text", ["admin", "crane", "crane:", "viewer:RMG1", "", "Planner"])
def test_other_roles_are_refused(text):
    with pytest.raises(InvalidArgument, match="--role"):
        parse_role(text)


def test_what_each_role_may():
    planner, viewer, cab = Access("a", "planner"), Access("b", "viewer"), Access("c", "crane", "K1")
    assert planner.sends_events() and not viewer.sends_events() and not cab.sends_events()
    assert viewer.reads_plan() and not cab.reads_plan()
    assert cab.reads_crane("K1") and not cab.reads_crane("K2") and viewer.reads_crane("K2")
    assert cab.reports_done("K1") and not cab.reports_done("K2") and not viewer.reports_done("K1")
    assert planner.reports_done("K2")


# ------------------------------------------------------------------------ the clock


def test_a_simulated_clock_runs_at_its_speed():
    clock = DayClock(wall=1000.0, day=3600.0, speed=10.0)
    assert clock.now(1000.0) == 3600.0 and clock.now(1001.5) == 3615.0
    assert clock.wall_of(3615.0) == pytest.approx(1001.5)


def test_a_real_clock_starts_at_the_days_start():
    start = dt.datetime(2026, 12, 22, 6, 0, tzinfo=dt.UTC)
    clock = DayClock.real(start)
    at_0620 = (start + dt.timedelta(minutes=20)).timestamp()
    assert clock.now(at_0620) == pytest.approx(1200.0)


# ------------------------------------------------------------------------ the answers


def test_the_plan_as_answered_has_every_move_and_its_status(day_plan):
    instance, result = day_plan
    plan = _stored(result, now=float(result.schedule["pick"].median()))
    first = result.schedule.sort_values("pick").iloc[0]
    answer = views.plan_json(plan, instance, {str(first["move"]): (str(first["crane"]), 1.0)})
    assert len(answer["moves"]) == instance.n_moves
    by_id = {m["move"]: m for m in answer["moves"]}
    assert by_id[str(first["move"])]["status"] == "done" and by_id[str(first["move"])][
        "reported_done"]  # fmt: skip
    statuses = {m["status"] for m in answer["moves"]}
    assert statuses <= {"done", "under_way", "planned"} and "planned" in statuses
    for move in answer["moves"]:
        assert move["status"] != "planned" or move["pick"] >= plan.now - 1e-9


def test_work_orders_leave_out_jobs_done_and_follow_the_cranes_order(day_plan):
    instance, result = day_plan
    crane = instance.cranes[0].id
    mine = result.schedule[result.schedule["crane"] == crane].sort_values("seq")
    done = {str(mine.iloc[0]["move"]): (crane, float(mine.iloc[0]["end"]))}
    orders = views.work_orders_json(_stored(result), instance, crane, done, 0.0, 5)
    assert [o["move"] for o in orders] == [str(m) for m in mine["move"].iloc[1:6]]
    assert [o["#"] for o in orders] == sorted(o["#"] for o in orders)


def test_trajectories_cover_the_window_asked(day_plan):
    _, result = day_plan
    answer = views.trajectories_json(_stored(result), 600.0, 1800.0)
    for path in answer["cranes"].values():
        t = path["t"]
        assert t == sorted(t) and t[0] <= 600.0 and t[-1] >= min(1800.0, max(t))


def test_a_late_train_is_listed_with_how_late():
    schedule = pd.DataFrame({"train": ["T1", "T1", "T2", None],
                             "due": [100.0, 100.0, 500.0, np.nan],
                             "end": [90.0, 130.0, 400.0, 50.0]})  # fmt: skip
    plan = store.StoredPlan(1, 0.0, 0.0, "fleet", "", 0.0, {}, schedule, None)
    late = views.late_trains(plan, None)
    assert late == [{"train": "T1", "due": 100.0, "due_clock": "00:01:40", "finish": 130.0,
                     "finish_clock": "00:02:10", "late_s": 30.0}]  # fmt: skip
