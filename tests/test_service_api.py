"""The live service end to end, on SQLite and on a real PostgreSQL: the real server
(``yardopt serve`` on a free port), its tokens and roles on every endpoint, bodies it
must refuse whole, events in and a new plan out that the validator passes against the
day as the events made it, jobs reported done frozen, and a SIGKILL in mid-re-plan that
loses nothing committed and answers no event twice."""

from __future__ import annotations

import socket
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from sqlalchemy import select

from cli import main
from yardopt import read_instance
from yardopt.day.events import apply_events, event_from_mapping
from yardopt.service import schema, store
from yardopt.service.database import connect
from yardopt.timing.validate import schedule_problems

from .conftest import DATA, INSTANCES
from .postgres import new_database, postgres_empty_url, postgres_url
from .serving import Served, add_token

__all__ = ["postgres_empty_url", "postgres_url"]

#: A day with trains and two cranes, small enough that a server starts in seconds
DAY = DATA / "day_small.yaml"
#: A move at the end of the day (a cancel of it is taken at any time of the tests).
LAST = max(read_instance(DAY).moves, key=lambda m: (m.release or 0.0, m.id)).id
FIRST = read_instance(DAY).moves[0].id
OPTIONS = ["--speed", "30", "--plan-time", "2", "--replan-time", "0.5"]
#: One worker runs this module (``--dist loadgroup``): one server per database kind,
#: not one per worker.
pytestmark = pytest.mark.xdist_group("service")


@pytest.fixture(params=["sqlite", "postgresql"])
def database(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """An empty database of each kind."""
    if request.param == "sqlite":
        return f"sqlite:///{tmp_path / 'day.db'}"
    return new_database(request)


@pytest.fixture(scope="module", params=["sqlite", "postgresql"])
def served(request: pytest.FixtureRequest, tmp_path_factory: Any) -> Iterator[dict[str, Any]]:
    """One server on the 804-move day, with a token of every role, its first plan made."""
    folder = tmp_path_factory.mktemp(f"serve-{request.param}")
    if request.param == "sqlite":
        db = f"sqlite:///{folder / 'day.db'}"
    else:  # a database of its own on the session's server
        db = new_database(request)
    tokens = {role: add_token(db, role.replace(":", "-"), role, folder)
              for role in ("planner", "viewer", "crane:RMG1")}  # fmt: skip
    server = Served(db, folder, DAY, OPTIONS)
    try:
        server.wait_for_plan(tokens["planner"])
        yield {"server": server, "tokens": tokens, "db": db}
    finally:
        server.stop()


def _events_logged(served: dict[str, Any]) -> int:
    log = served["server"].get("/api/events", served["tokens"]["viewer"]).json()["events"]
    return len(log)


# ------------------------------------------------------------------ tokens and roles

#: Every endpoint, with a body that would be taken, and who may call it.
ENDPOINTS = [
    ("GET", "/api/health", None, {"planner", "viewer", "crane:RMG1"}),
    ("GET", "/api/plan", None, {"planner", "viewer"}),
    ("GET", "/api/plan/versions/1", None, {"planner", "viewer"}),
    ("GET", "/api/plan/trajectories", None, {"planner", "viewer"}),
    ("GET", "/api/kpis", None, {"planner", "viewer"}),
    ("GET", "/api/events", None, {"planner", "viewer"}),
    ("GET", "/api/cranes/RMG1/work-orders?next=3", None, {"planner", "viewer", "crane:RMG1"}),
    ("GET", "/api/cranes/RMG2/work-orders?next=3", None, {"planner", "viewer"}),
    ("POST", "/api/events", [{"kind": "cancel", "move": LAST}], {"planner"}),
    ("POST", "/api/cranes/RMG2/done", {"move": "nothing"}, {"planner"}),
]


@pytest.mark.parametrize(("method", "path", "body", "allowed"), ENDPOINTS,
                         ids=[f"{m} {p}" for m, p, _, _ in ENDPOINTS])  # fmt: skip
def test_every_endpoint_needs_a_live_token_of_a_role_that_may(served, method, path, body, allowed):
    server, tokens = served["server"], served["tokens"]
    before = _events_logged(served)
    call = server.get if method == "GET" else server.post
    kw = {} if body is None else {"json": body}
    for token in (None, "not-a-token", tokens["planner"] + "x"):
        answer = call(path, token, **kw)
        assert answer.status_code == 401, (token, answer.text)
        assert answer.headers["www-authenticate"].startswith("Bearer")
        assert "detail" in answer.json()
    for role, token in tokens.items():
        answer = call(path, token, **kw)
        if role in allowed:
            assert answer.status_code not in (401, 403), (role, answer.text)
        else:
            assert answer.status_code == 403, (role, answer.text)
    assert _events_logged(served) == before + (1 if method == "POST" and "events" in path else 0)


def test_a_revoked_token_is_refused_at_once(served, tmp_path):
    server, db = served["server"], served["db"]
    token = add_token(db, "short-lived", "viewer", tmp_path)
    assert server.get("/api/plan", token).status_code == 200
    assert main(["serve", "--db", db, "--revoke-token", "short-lived", "-q"]) == 0
    assert server.get("/api/plan", token).status_code == 401


def test_tokens_are_stored_hashed(served):
    engine = connect(served["db"])
    with engine.connect() as db:
        digests = set(db.execute(select(schema.tokens.c.digest)).scalars())
    assert digests and not digests & set(served["tokens"].values())


@pytest.mark.parametrize(
    ("args", "problem"),
    [
        (["--add-token", "x"], "needs --role"),
        (["--add-token", "x", "--role", "admin"], "--role"),
        (["--add-token", "x", "--role", "crane"], "--role"),
        (["--add-token", "bad name!", "--role", "viewer"], "token name"),
        (["--revoke-token", "nobody"], "no live token"),
        (["--role", "viewer"], "--add-token"),
    ],
    ids=["no-role", "unknown-role", "crane-without-id", "bad-name", "revoke-unknown", "role-alone"],
)
def test_token_commands_refuse_bad_input_with_exit_2(tmp_path, capsys, args, problem):
    assert main(["serve", "--db", f"sqlite:///{tmp_path / 'day.db'}", *args]) == 2
    err = capsys.readouterr().err
    assert problem in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_a_token_name_is_given_once(tmp_path, capsys):
    db = f"sqlite:///{tmp_path / 'day.db'}"
    assert main(["serve", "--db", db, "--add-token", "alice", "--role", "planner"]) == 0
    token = capsys.readouterr().out.strip()
    assert len(token) >= 40 and "\n" not in token  # the token alone on stdout
    assert main(["serve", "--db", db, "--add-token", "alice", "--role", "viewer"]) == 2
    assert "exists already" in capsys.readouterr().err


def test_a_database_or_an_address_the_service_cannot_use_is_exit_2(tmp_path, capsys):
    day = str(INSTANCES / "ten_moves.yaml")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = str(taken.getsockname()[1])
        cases = [
            (["--db", "postgresql://nobody@127.0.0.1:1/day"], "--db: cannot open"),
            (["--db", f"sqlite:///{tmp_path / 'no' / 'day.db'}"], "--db: cannot open"),
            (["--db", f"sqlite:///{tmp_path / 'day.db'}", "--port", port], "--port"),
            (["--db", "sqlite://"], "must be a file"),
            (["--db", f"sqlite:///{tmp_path / 'day.db'}", "--stability", "1e12"], "--stability"),
            (
                ["--db", f"sqlite:///{tmp_path / 'day.db'}", "--replan-time", "1e12"],
                "--replan-time",
            ),
        ]
        for args, problem in cases:
            assert main(["serve", day, *args]) == 2, args
            err = capsys.readouterr().err
            assert problem in err and len(err.strip().splitlines()) == 1, err


# ------------------------------------------------------------------ bodies refused whole

CANCEL = f'{{"kind": "cancel", "move": "{FIRST}"'
BAD_EVENTS = [
    ("not-json", b"[{", "body"),
    ("key-twice", f'[{CANCEL}, "move": "{LAST}"}}]'.encode(), "body"),
    ("nan", f'[{{"kind": "move_delay", "move": "{FIRST}", "extra": NaN}}]'.encode(), "body"),
    ("not-a-list", (CANCEL + "}").encode(), "body"),
    ("empty", b"[]", "body"),
    ("unknown-field", f'[{CANCEL}, "colour": "red"}}]'.encode(), "events[0].colour"),
    ("unknown-kind", b'[{"kind": "explode"}]', "events[0].kind"),
    ("unknown-crane", b'[{"kind": "crane_down", "crane": "RMG9", "until": 9000}]',
     "events[0].crane"),
    ("until-before", b'[{"kind": "crane_down", "crane": "RMG1", "at": 5000, "until": 10}]',
     "events[0].until"),
    ("second-bad", f'[{CANCEL}}}, {{"kind": "cancel"}}]'.encode(), "events[1].move"),
    ("negative-time", f'[{CANCEL}, "time": -5}}]'.encode(), "events[0].time"),
    ("unknown-move", b'[{"kind": "cancel", "move": "NOPE"}]', "events[0].move"),
    ("half-surrogate", b'[{"kind": "cancel", "move": "\\ud800"}]', "body[0].move"),
    ("too-deep", b"[" * 100_000 + b"]" * 100_000, "body"),
    ("nul", b'[{"kind": "new_move", "move": "N1", "container": "A\\u0000", "from": "x",'
     b' "to": "y"}]', "body"),
]  # fmt: skip


@pytest.mark.parametrize(("body", "field"), [(b, f) for _, b, f in BAD_EVENTS],
                         ids=[name for name, _, _ in BAD_EVENTS])  # fmt: skip
def test_a_bad_event_is_a_422_naming_the_field_and_nothing_is_applied(served, body, field):
    server, token = served["server"], served["tokens"]["planner"]
    before = _events_logged(served)
    answer = server.post("/api/events", token, content=body)
    assert answer.status_code == 422, answer.text
    assert answer.json()["field"] == field, answer.json()
    assert _events_logged(served) == before


def test_an_oversized_body_is_a_413_and_nothing_is_applied(served):
    server, token = served["server"], served["tokens"]["planner"]
    before = _events_logged(served)
    huge = b"[" + b",".join([b'{"kind": "cancel", "move": "G0001"}'] * 40_000) + b"]"
    answer = server.post("/api/events", token, content=huge)
    assert answer.status_code == 413, answer.text
    assert _events_logged(served) == before


@pytest.mark.parametrize(
    ("path", "status", "field"),
    [
        ("/api/plan/versions/99999999999999999999", 404, "version"),
        ("/api/plan/versions/-1", 404, "version"),
        ("/api/plan/versions/one", 422, "version"),
        ("/api/events?after=99999999999999999999", 422, "after"),
        ("/api/events?limit=0", 422, "limit"),
        ("/api/cranes/RMG1/work-orders?next=0", 422, "next"),
        ("/api/cranes/NOPE/work-orders", 404, "crane"),
        ("/api/plan/trajectories?since=5&until=1", 422, "since"),
        ("/api/plan/trajectories?since=nan", 422, "since"),
    ],
    ids=["huge-version", "negative-version", "word-version", "huge-after", "no-limit",
         "no-jobs", "unknown-crane", "window-backwards", "window-nan"],
)  # fmt: skip
def test_a_bad_query_is_refused_naming_it(served, path, status, field):
    answer = served["server"].get(path, served["tokens"]["planner"])
    assert answer.status_code == status, answer.text
    assert answer.json()["field"] == field


def test_the_api_is_described_by_its_openapi_schema(served):
    schema_ = served["server"].get("/openapi.json").json()
    paths = set(schema_["paths"])
    assert {"/api/events", "/api/plan", "/api/plan/versions/{version}", "/api/kpis",
            "/api/cranes/{crane}/work-orders", "/api/cranes/{crane}/done",
            "/api/health"} <= paths  # fmt: skip
    body = schema_["paths"]["/api/events"]["post"]["requestBody"]["content"]["application/json"]
    assert body["schema"]["items"]["properties"]["kind"]["enum"][0] == "truck_arrival"


# ------------------------------------------------------------------ events in, plans out


def _validated(db: str, version: int) -> tuple[store.StoredPlan, list[str]]:
    """Plan ``version`` as stored, checked by the validator against the day with every
    event it answers applied (outages included): independent of the re-plan's own check."""
    engine = connect(db)
    loaded = store.load_day(engine)
    assert loaded is not None
    instance = loaded[0]
    plan = store.load_plan(engine, version)
    assert plan is not None
    log = [e for e in store.live_events(engine, plan.now)]
    events = [event_from_mapping(e.fields, f"event {e.id}", instance.start) for e in log]
    day = apply_events(instance, events, plan.now)
    problems = schedule_problems(day.instance, plan.schedule, trajectories=plan.trajectories,
                                 outages=day.outages)  # fmt: skip
    return plan, problems


def test_an_event_makes_a_new_plan_that_the_validator_passes(served):
    server, token = served["server"], served["tokens"]["planner"]
    health = server.get("/api/health", token).json()
    now = health["now"]
    posted = server.post("/api/events", token, json=[
        {"kind": "crane_down", "crane": "RMG2", "at": now, "until": now + 1800}])  # fmt: skip
    assert posted.status_code == 202, posted.text
    (event_id,) = posted.json()["ids"]
    deadline = time.monotonic() + 60
    while True:
        logged = {e["id"]: e for e in server.get("/api/events", token).json()["events"]}
        if logged[event_id]["status"] != "pending":
            break
        assert time.monotonic() < deadline, server.log()
        time.sleep(0.1)
    assert logged[event_id]["status"] == "answered", logged[event_id]
    version = logged[event_id]["answered_by"]
    assert version > health["version"]
    plan, problems = _validated(served["db"], version)
    assert not problems, problems[:3]
    down = plan.schedule[(plan.schedule["crane"] == "RMG2") & (plan.schedule["pick"] >= now)
                         & (plan.schedule["pick"] < now + 1800)]  # fmt: skip
    assert down.empty, down[["move", "pick"]]
    answer = server.get(f"/api/plan/versions/{version}", token).json()
    assert answer["version"] == version and len(answer["moves"]) == plan.schedule.shape[0]


def _an_ended_job(server: Served, token: str, timeout: float = 150) -> dict[str, Any]:
    """A job not reported done that has ended by the service's clock (the day's first
    jobs end a few minutes of day time after it starts: seconds at x10)."""
    deadline = time.monotonic() + timeout
    while True:
        plan = server.get("/api/plan", token).json()
        now = server.get("/api/health", token).json()["now"]
        ended = [m for m in plan["moves"] if m["end"] <= now and not m["reported_done"]]
        if ended:
            return min(ended, key=lambda m: m["end"])
        assert time.monotonic() < deadline, f"no job ended by {now} s"
        time.sleep(0.5)


def test_a_job_reported_done_is_frozen_in_every_later_plan(served, tmp_path):
    server, tokens = served["server"], served["tokens"]
    job = _an_ended_job(server, tokens["viewer"])
    crane = job["crane"]
    other_crane = next(c for c in ("RMG1", "RMG2") if c != crane)
    cab = add_token(served["db"], f"cab-{crane}-{job['move']}", f"crane:{crane}", tmp_path)
    by_planner = {"move": job["move"]}
    wrong_crane = server.post(f"/api/cranes/{other_crane}/done", tokens["planner"], json=by_planner)
    assert wrong_crane.status_code == 409 and wrong_crane.json()["field"] == "move"
    other = server.post(f"/api/cranes/{other_crane}/done", cab, json=by_planner)
    assert other.status_code == 403
    done = server.post(f"/api/cranes/{crane}/done", cab,
                       json={"move": job["move"], "time": job["end"]})  # fmt: skip
    assert done.status_code == 201, done.text
    again = server.post(f"/api/cranes/{crane}/done", cab, json=by_planner)
    assert again.status_code == 409
    orders = server.get(f"/api/cranes/{crane}/work-orders?next=50", cab).json()
    assert job["move"] not in {o["move"] for o in orders["work_orders"]}
    # a re-plan after the report: the job keeps its crane and its times
    version = server.get("/api/health", cab).json()["version"]
    now = server.get("/api/health", cab).json()["now"]
    later = server.post("/api/events", tokens["planner"], json=[
        {"kind": "crane_down", "crane": other_crane, "until": now + 5000}])  # fmt: skip
    assert later.status_code == 202, later.text
    server.wait_for_version(tokens["planner"], version + 1)
    moves = {m["move"]: m for m in server.get("/api/plan", tokens["viewer"]).json()["moves"]}
    kept = moves[job["move"]]
    assert (kept["crane"], kept["pick"], kept["end"]) == (job["crane"], job["pick"], job["end"])
    assert kept["status"] == "done" and kept["reported_done"]


@pytest.mark.parametrize(
    ("body", "status", "field"),
    [
        ({"move": 5}, 422, "move"),
        ({"move": FIRST, "time": "soon"}, 422, "time"),
        ({"move": FIRST, "colour": "red"}, 422, "colour"),
        ({"move": "NOPE"}, 422, "move"),
        ({"move": FIRST, "time": 1e9}, 422, "time"),
        ([FIRST], 422, "body"),
    ],
    ids=["move-not-text", "time-not-time", "unknown-field", "unknown-move", "future", "list"],
)
def test_a_bad_completion_is_refused_naming_the_field(served, body, status, field):
    server, token = served["server"], served["tokens"]["planner"]
    answer = server.post("/api/cranes/RMG1/done", token, json=body)
    assert answer.status_code == status, answer.text
    assert answer.json()["field"] == field


# ------------------------------------------------------------------ a restart loses nothing


def test_a_sigkill_mid_replan_loses_nothing_committed_and_answers_no_event_twice(
    database, tmp_path
):
    token = add_token(database, "planner", "planner", tmp_path)
    slow = ["--speed", "10", "--plan-time", "2", "--replan-time", "4"]
    first = Served(database, tmp_path, INSTANCES / "prncs_55_2rmg.yaml", slow)
    try:
        first.wait_for_plan(token)
        posted = first.post("/api/events", token, json=[{"kind": "crane_down", "crane": "RMG1",
                                                         "until": 5000}])  # fmt: skip
        assert posted.status_code == 202
        deadline = time.monotonic() + 30
        while not first.get("/api/health", token).json()["replanning"]:
            assert time.monotonic() < deadline, first.log()
            time.sleep(0.05)
        more = first.post("/api/events", token, json=[{"kind": "crane_up", "crane": "RMG1"}])
        assert more.status_code == 202
        engine = connect(database)
        committed = {v: store.load_plan(engine, v) for v in (1,)}
        first.kill()  # mid-re-plan: version 2 never committed
    finally:
        first.kill()
    assert store.latest_version(engine) == 1
    second = Served(database, tmp_path, None, ["--plan-time", "2", "--replan-time", "0.5"])
    try:
        second.wait_for_version(token, 2, timeout=90)
        deadline = time.monotonic() + 60
        while store.count_pending(engine):
            assert time.monotonic() < deadline, second.log()
            time.sleep(0.2)
    finally:
        second.stop()
    log = store.event_log(engine)
    assert [e["status"] for e in log] == ["answered", "answered"], log
    assert all(e["answered_by"] >= 2 for e in log)
    versions = [store.load_plan(engine, v) for v in range(1, store.latest_version(engine) + 1)]
    assert all(p is not None for p in versions)
    again = store.load_plan(engine, 1)
    assert again is not None and committed[1] is not None
    assert again.schedule.equals(committed[1].schedule)  # the committed plan as it was
    with engine.connect() as db:
        answered = db.execute(select(schema.events.c.id, schema.events.c.answered_by)).all()
    assert len({i for i, _ in answered}) == len(answered) == 2


def test_a_restart_with_another_day_is_refused(database, tmp_path, capsys):
    token = add_token(database, "planner", "planner", tmp_path)
    server = Served(database, tmp_path, INSTANCES / "ten_moves.yaml", ["--plan-time", "1"])
    try:
        server.wait_for_plan(token)
    finally:
        server.stop()
    assert main(["serve", str(INSTANCES / "mixed_150.yaml"), "--db", database]) == 2
    assert "holds another day" in capsys.readouterr().err
