"""Hostile bodies against the API (in-process, on SQLite, no re-planner): whatever is
posted, the answer is 202/201 or a 4xx naming a field, never a server error, and what
was taken is stored so that the re-planner reads it back."""

from __future__ import annotations

import json
import math
import time
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import yardopt
from yardopt.day.event_fields import FIELDS, KINDS
from yardopt.day.events import event_from_mapping
from yardopt.service import store
from yardopt.service.app import Service, create_app
from yardopt.service.clock import DayClock
from yardopt.service.database import connect

from .conftest import DATA

testclient = pytest.importorskip("fastapi.testclient")


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fuzz")
    instance = yardopt.read_instance(DATA / "day_small.yaml")
    engine = connect(f"sqlite:///{folder / 'day.db'}")
    clock = DayClock(time.time(), 1000.0, 1.0)
    store.save_day(engine, instance, clock)
    result = yardopt.solve(instance, "nearest")
    store.commit_plan(engine, store.StoredPlan(0, time.time(), 1000.0, "nearest", "", 0.1,
                                               dict(result.kpis), result.schedule,
                                               result.trajectories), [])  # fmt: skip
    token = store.add_token(engine, "fuzz", "planner", None)
    app = create_app(Service(engine, instance, clock))
    with testclient.TestClient(app, raise_server_exceptions=False) as client:
        client.headers["Authorization"] = f"Bearer {token}"
        yield client, engine, instance


def _post(http: Any, path: str, body: Any) -> Any:
    """``body`` as JSON text (escaped: a half surrogate pair goes as ``\\ud800``;
    infinities as ``Infinity``, which is no JSON)."""
    text = json.dumps(body)
    return http.post(path, content=text.encode(), headers={"Content-Type": "application/json"})


ids = st.sampled_from(["RMG1", "RMG2", "TR01", "TR01-U01", "TR02-L01", "", " ", "<x>", "\ud800"])
values = (
    st.none() | st.booleans() | st.integers(-10, 10**12) | ids | st.text(max_size=12)
    | st.floats(allow_nan=False) | st.lists(st.integers(), max_size=2)
    | st.dictionaries(st.text(max_size=3), st.integers(), max_size=2)
)  # fmt: skip
events = st.dictionaries(
    st.sampled_from([*FIELDS, "extra_field"]), values, max_size=6
).map(lambda d: {**d, "kind": d.get("kind", "cancel")}) | st.fixed_dictionaries(
    {"kind": st.sampled_from(list(KINDS)), "move": ids, "crane": ids, "train": ids,
     "until": st.floats(0, 2e5), "at": st.floats(0, 2e5), "extra": st.floats(0, 600)},
)  # fmt: skip


@settings(max_examples=80, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(events, min_size=0, max_size=4) | values)
def test_any_events_body_is_taken_or_refused_naming_the_field(client, body: Any):
    http, engine, instance = client
    before = len(store.event_log(engine, limit=100_000))
    answer = _post(http, "/api/events", body)
    assert answer.status_code in (202, 413, 422), answer.text
    logged = store.event_log(engine, limit=100_000)
    if answer.status_code != 202:
        assert set(answer.json()) == {"detail", "field"}
        assert len(logged) == before  # nothing of the batch
        return
    assert len(logged) == before + len(body)
    for row in logged[before:]:  # what the re-planner will read
        event_from_mapping(row["event"], f"event {row['id']}", instance.start)
        assert math.isfinite(row["time"])


@settings(max_examples=60, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    st.sampled_from(["RMG1", "RMG2", "NOPE", "", "%ED%A0%80", "RMG1%00", "..%2F.."]),
    st.dictionaries(st.sampled_from(["move", "time", "crane"]), values, max_size=3),
)
def test_any_completion_is_taken_or_refused_naming_the_field(client, crane: str, body: Any):
    http = client[0]
    answer = _post(http, f"/api/cranes/{crane}/done", body)
    assert answer.status_code in (201, 404, 409, 422), answer.text
    if answer.status_code != 201:
        assert set(answer.json()) == {"detail", "field"}
