"""The ASGI app: the JSON API, the live stream and the plan board (docs/service.md).

FastAPI (on Starlette, served by uvicorn) because the API's schema at
``/openapi.json`` comes from the endpoints' own declarations, so it cannot drift from
what they do; bodies that must be read more strictly than JSON allows (no key twice,
no ``NaN``, a size limit) are read by the endpoint itself. Every answer comes after
the transaction it depends on has committed; an error is one JSON object naming the
field: ``{"detail": "...", "field": "events[2].until"}``.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import math
import threading
from collections.abc import AsyncIterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any

from fastapi import APIRouter, Depends, FastAPI, HTTPException, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response, StreamingResponse
from fastapi.staticfiles import StaticFiles
from sqlalchemy import Engine
from starlette.concurrency import run_in_threadpool
from starlette.exceptions import HTTPException as StarletteHTTPException

import yardopt
from yardopt.day.event_fields import FIELDS, KINDS, NUMBERS
from yardopt.day.events import Event, apply_events, event_from_mapping
from yardopt.errors import InvalidArgument, ModelError
from yardopt.io.instance_file.document import parse_json
from yardopt.model import MAX_TIME, Instance, clock
from yardopt.service import store, views
from yardopt.service.clock import DayClock
from yardopt.service.planner import Planner
from yardopt.service.tokens import Access

BOARD = Path(__file__).resolve().parent / "board"
#: The largest request body taken (bytes): a batch of a thousand events is ~150 kB.
MAX_BODY = 1_000_000
#: The most events one request may carry.
MAX_EVENTS = 1000
#: Seconds a crane's report may be ahead of the service's clock (their clocks differ).
CLOCK_SKEW = 5.0
#: The largest id or version a database integer holds (PostgreSQL's ``integer``).
LARGEST_ID = 2**31 - 1
#: Seconds between heartbeats on the stream (proxies drop an idle connection).
HEARTBEAT = 15.0


class Refused(HTTPException):
    """An answer of 4xx naming the field at fault."""

    def __init__(self, status: int, detail: str, field: str | None = None) -> None:
        super().__init__(status_code=status, detail=detail)
        self.field = field


@dataclass
class Service:
    """What the app serves: the database, the day, its clock and the re-planner."""

    engine: Engine
    instance: Instance
    clock: DayClock
    planner: Planner | None = None
    listeners: set[asyncio.Queue[tuple[str, dict[str, Any]]]] = field(default_factory=set)
    loop: asyncio.AbstractEventLoop | None = None
    #: Requests that write check what they write against the state as it is when they
    #: write it: one at a time (two batches checked alone could clash together).
    writing: threading.Lock = field(default_factory=threading.Lock)

    def now(self) -> float:
        return self.clock.now()

    def publish(self, kind: str, data: dict[str, Any]) -> None:
        """Tell every open stream (callable from any thread)."""
        loop = self.loop
        if loop is None or loop.is_closed():
            return
        for queue in list(self.listeners):
            loop.call_soon_threadsafe(queue.put_nowait, (kind, data))

    def current(self) -> store.StoredPlan:
        plan = store.load_plan(self.engine)
        if plan is None:
            raise Refused(503, "the day's first plan is still being made")
        return plan


# ------------------------------------------------------------------------- access


def _access(request: Request) -> Access:
    """The token's owner; 401 without a token or with one that is not live."""
    header = request.headers.get("authorization", "")
    scheme, _, token = header.partition(" ")
    if scheme.lower() != "bearer" or not token.strip():
        raise HTTPException(401, "a token is needed: Authorization: Bearer <token>",
                            headers={"WWW-Authenticate": "Bearer"})  # fmt: skip
    service: Service = request.app.state.service
    who = store.access_of(service.engine, token.strip())
    if who is None:
        invalid = {"WWW-Authenticate": 'Bearer error="invalid_token"'}
        raise HTTPException(401, "the token is not valid (unknown or revoked)", headers=invalid)
    return who


Anyone = Annotated[Access, Depends(_access)]


def _reader(who: Anyone) -> Access:
    if not who.reads_plan():
        raise Refused(403, f"a {who.role} token does not read the plan")
    return who


def _planner(who: Anyone) -> Access:
    if not who.sends_events():
        raise Refused(403, f"only a planner token sends events (this is a {who.role} token)")
    return who


Reader = Annotated[Access, Depends(_reader)]
Planning = Annotated[Access, Depends(_planner)]


def _service(request: Request) -> Service:
    service: Service = request.app.state.service
    return service


# ------------------------------------------------------------------------ reading bodies


async def _json_body(request: Request) -> Any:
    """The body as strict JSON: at most :data:`MAX_BODY` bytes, no key twice, no
    ``NaN`` or ``Infinity``, no half surrogate pair (which PostgreSQL's text cannot
    hold); 413 or 422 otherwise."""
    declared = request.headers.get("content-length")
    if declared is not None and declared.isdigit() and int(declared) > MAX_BODY:
        raise Refused(413, f"the body is {int(declared):,} bytes, more than {MAX_BODY:,}")
    body = bytearray()
    async for chunk in request.stream():
        body += chunk
        if len(body) > MAX_BODY:
            raise Refused(413, f"the body is more than {MAX_BODY:,} bytes")
    try:
        data = parse_json(bytes(body), "body", constants=False, what="a request")
    except ModelError as err:
        field = f"body{err.field if err.field.startswith('[') else '.' + err.field}"
        raise Refused(422, str(err)[:300], field if err.field else "body") from None
    if _holds_nul(data):  # no database text holds NUL
        raise Refused(422, "body: a text holds the NUL character (\\u0000)", "body")
    return data


def _holds_nul(data: Any) -> bool:
    """Whether a key or text anywhere in ``data`` holds NUL (walked without recursion)."""
    stack = [data]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            if "\x00" in item:
                return True
        elif isinstance(item, dict):
            stack.extend(item.keys())
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
    return False


def _seconds(value: Any, where: str, instance: Instance) -> float:
    """A time field: seconds of the day (or a clock time where the day has a start)."""
    try:
        seconds = clock.seconds(value, where, instance.start)
    except ModelError as err:
        raise Refused(422, f"{where}: {err.problem}", where) from None
    if not (math.isfinite(seconds) and 0 <= seconds <= MAX_TIME):
        raise Refused(422, f"{where}: {seconds!r} is not a time of the day", where)
    return seconds


# ------------------------------------------------------------------------------ events


def _events_of(body: Any, service: Service) -> list[tuple[Event, dict[str, Any]]]:
    """The posted events, each checked alone and then against the day with every
    event before it; 422 naming ``events[i].field`` for the first at fault."""
    if not isinstance(body, list):
        raise Refused(422, "the body must be a JSON list of events", "body")
    if not body or len(body) > MAX_EVENTS:
        raise Refused(422, f"a request carries 1 to {MAX_EVENTS} events, not {len(body)}", "body")
    now, start = service.now(), service.instance.start
    out = []
    for i, raw in enumerate(body):
        where = f"events[{i}]"
        if not isinstance(raw, dict):
            raise Refused(422, f"{where} must be an object (time, kind, ...)", where)
        fields = dict(raw)
        if fields.get("time") is None:
            fields["time"] = now  # not dated: the service's now
        try:
            event = event_from_mapping(fields, where, start)
        except ModelError as err:
            raise Refused(422, str(err), f"{where}.{err.field}" if err.field else where) from None
        fields["time"] = event.time  # a clock time kept as the seconds it reads as
        out.append((event, fields))
    _check_against_day(service, [e for e, _ in out])
    return out


def _check_against_day(service: Service, new: list[Event]) -> None:
    """The day with every live event and the new ones applied: an event that does not
    fit (an unknown crane, a container moved twice) is refused before it is stored."""
    known = [
        event_from_mapping(e.fields, f"event {e.id}", service.instance.start)
        for e in store.live_events(service.engine, math.inf)
    ]
    latest = max([e.time for e in known + new] + [service.now()])
    try:
        apply_events(service.instance, known + new, latest)
    except ModelError as err:
        source = err.source or ""
        field = f"{source}.{err.field}" if source.startswith("events[") and err.field else source
        raise Refused(422, str(err), field or None) from None


def _due(event: Event, picks: Mapping[str, float]) -> float:
    """When the re-planner takes the event: when it is learnt; for an outage announced
    ahead, when it begins (a re-plan is at or after an outage's start); for a delay
    reported a little before the plan being worked has its move begin (the plan lags
    the yard by a few seconds), when the plan has it begin (``picks``)."""
    if event.kind == "crane_down" and event.at is not None:
        return max(event.time, event.at)
    if event.kind == "move_delay" and event.move is not None and event.move in picks:
        return max(event.time, picks[event.move] + 1e-3)
    return event.time


# ------------------------------------------------------------------------ completions


def _completion(
    service: Service, crane: str, body: Any
) -> tuple[str, float, dict[str, Any] | None, str | None]:
    """A crane's report checked against the plan being worked: the move, the time, the
    delay it implies (a ``move_delay`` event, when the job ran past its planned end and
    the crane's next job has not begun in the plan) and a note."""
    if not isinstance(body, dict):
        raise Refused(422, "the body must be an object {move, time}", "body")
    unknown = sorted(set(body) - {"move", "time"})
    if unknown:
        raise Refused(422, f"{unknown[0]}: unknown field (allowed: move, time)", unknown[0])
    move = body.get("move")
    if not isinstance(move, str) or not move.strip():
        raise Refused(422, "move: must be the id of a move (a text)", "move")
    now = service.now()
    at = now if body.get("time") is None else _seconds(body["time"], "time", service.instance)
    if at > now + CLOCK_SKEW:
        raise Refused(422, f"time: {at:g} s is after the service's now ({now:g} s)", "time")
    plan = service.current()
    rows = plan.schedule[plan.schedule["move"].astype(str) == move]
    if rows.empty:
        raise Refused(422, f"move: {move} is not in the plan", "move")
    row = rows.iloc[0]
    if str(row["crane"]) != crane:
        raise Refused(409, f"move: {move} is planned on crane {row['crane']}, not {crane}", "move")
    if at < float(row["pick"]) - CLOCK_SKEW:
        raise Refused(409, f"time: the plan picks {move} at {float(row['pick']):g} s, after "
                      f"{at:g} s; report a truck_arrival or re-plan first", "time")  # fmt: skip
    end = float(row["end"])
    if at <= end + 1.0:
        return move, at, None, None
    mine = plan.schedule[plan.schedule["crane"].astype(str) == crane]
    after = mine[mine["seq"] > int(row["seq"])]
    next_pick = float(after["pick"].min()) if len(after) else math.inf
    if next_pick <= at:
        note = (f"done {at - end:.0f} s after its planned end, when the plan had the crane "
                "on its next job: report a move_delay while a job runs long")  # fmt: skip
        return move, at, None, note
    delay = {"time": at, "kind": "move_delay", "move": move, "extra": at - end}
    return move, at, delay, f"done {at - end:.0f} s late: the rest is re-planned"


# ------------------------------------------------------------------------------ the app


def create_app(service: Service) -> FastAPI:
    """The service's app (its planner started and stopped with it, if it has one)."""

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        service.loop = asyncio.get_running_loop()
        if service.planner is not None:
            service.planner.start()
        try:
            yield
        finally:
            if service.planner is not None:
                service.planner.stop()

    app = FastAPI(
        title="yardopt service",
        version=yardopt.__version__,
        description="Events in, every crane's next jobs out (docs/service.md).",
        lifespan=lifespan,
        # the interactive pages load their scripts from a CDN: no use on a terminal's
        # closed network; /openapi.json is the schema
        docs_url=None,
        redoc_url=None,
    )
    app.state.service = service
    _errors(app)
    app.include_router(router)
    if BOARD.is_dir():
        app.mount("/board", StaticFiles(directory=BOARD), name="board")
    return app


def _errors(app: FastAPI) -> None:
    async def refused(request: Request, err: Exception) -> Response:
        assert isinstance(err, StarletteHTTPException)
        field = getattr(err, "field", None)
        return JSONResponse({"detail": err.detail, "field": field},
                            status_code=err.status_code, headers=err.headers)  # fmt: skip

    async def invalid(request: Request, err: Exception) -> Response:
        assert isinstance(err, RequestValidationError)
        first = err.errors()[0] if err.errors() else {"loc": (), "msg": "invalid"}
        where = ".".join(str(p) for p in first.get("loc", ()) if p not in ("query", "path"))
        return JSONResponse({"detail": f"{where}: {first.get('msg')}", "field": where or None},
                            status_code=422)  # fmt: skip

    # Starlette's own (no route, a method not allowed) in the same shape as ours
    app.add_exception_handler(StarletteHTTPException, refused)
    app.add_exception_handler(RequestValidationError, invalid)


def _event_schema() -> dict[str, Any]:
    """The events-file schema as JSON Schema, for /openapi.json."""
    props: dict[str, Any] = {name: {"type": ["number", "string"] if name in NUMBERS
                                    else "string"} for name in FIELDS}  # fmt: skip
    props["kind"] = {"type": "string", "enum": list(KINDS)}
    return {"type": "array", "maxItems": MAX_EVENTS, "minItems": 1,
            "items": {"type": "object", "properties": props, "required": ["kind"],
                      "additionalProperties": False}}  # fmt: skip


router = APIRouter()


@router.get("/", include_in_schema=False)
async def board() -> Response:
    page = BOARD / "index.html"
    if not page.is_file():
        raise Refused(404, "the plan board is not installed")
    return FileResponse(page, headers={"Cache-Control": "no-cache"})


@router.get("/api/health")
def health(request: Request, who: Anyone) -> dict[str, Any]:
    service = _service(request)
    now = service.now()
    failure = store.last_failure(service.engine)
    planner = service.planner
    return {
        "status": "ok", "version": store.latest_version(service.engine), "now": now,
        "now_clock": views.clock_text(service.instance.start, now),
        "pending_events": store.count_pending(service.engine),
        "replanning": bool(planner is not None and planner.busy),
        "last_failure": None if failure is None else failure["message"],
        "day": service.instance.name, "speed": service.clock.speed,
    }  # fmt: skip


@router.get("/api/plan")
def plan(request: Request, who: Reader) -> dict[str, Any]:
    service = _service(request)
    return views.plan_json(service.current(), service.instance, store.done_moves(service.engine))


@router.get("/api/plan/versions/{version}")
def plan_version(version: int, request: Request, who: Reader) -> dict[str, Any]:
    service = _service(request)
    found = store.load_plan(service.engine, version) if 1 <= version <= LARGEST_ID else None
    if found is None:
        raise Refused(404, f"version: there is no plan version {version}", "version")
    return views.plan_json(found, service.instance, store.done_moves(service.engine))


@router.get("/api/plan/trajectories")
def trajectories(
    request: Request, who: Reader, since: float | None = None, until: float | None = None
) -> dict[str, Any]:
    service = _service(request)
    now = service.now()
    lo = now - 600.0 if since is None else since
    hi = now + 4 * 3600.0 if until is None else until
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise Refused(422, "since/until: a window of the day, since before until", "since")
    return views.trajectories_json(service.current(), lo, hi)


@router.get("/api/kpis")
def kpis(request: Request, who: Reader) -> dict[str, Any]:
    service = _service(request)
    current = service.current()
    return {"version": current.version, "now": current.now, "kpis": dict(current.kpis),
            "late_trains": views.late_trains(current, service.instance.start)}  # fmt: skip


@router.get("/api/events")
def event_log(request: Request, who: Reader, after: int = 0, limit: int = 1000) -> dict[str, Any]:
    if not 1 <= limit <= 10_000:
        raise Refused(422, "limit: 1 to 10,000 events a page", "limit")
    if not 0 <= after <= LARGEST_ID:
        raise Refused(422, f"after: an event id, 0 to {LARGEST_ID:,}", "after")
    return {"events": store.event_log(_service(request).engine, after, limit)}


@router.post("/api/events", status_code=202, openapi_extra={
    "requestBody": {"required": True, "content": {"application/json": {
        "schema": _event_schema()}}}})  # fmt: skip
async def post_events(request: Request, who: Planning) -> dict[str, Any]:
    service = _service(request)
    body = await _json_body(request)
    # checking and storing block on the database: off the event loop
    return await run_in_threadpool(_store_events, service, body, who)


@router.get("/api/cranes/{crane}/work-orders")
def work_orders(crane: str, request: Request, who: Anyone, next: int = 10) -> dict[str, Any]:
    service = _service(request)
    _known_crane(service, crane)
    if not who.reads_crane(crane):
        raise Refused(403, f"this token reads the work orders of crane {who.crane} only")
    if not 1 <= next <= 1000:
        raise Refused(422, "next: 1 to 1,000 jobs", "next")
    current, now = service.current(), service.now()
    orders = views.work_orders_json(current, service.instance, crane,
                                    store.done_moves(service.engine), now, next)  # fmt: skip
    return {"crane": crane, "version": current.version, "now": now,
            "now_clock": views.clock_text(service.instance.start, now),
            "work_orders": orders}  # fmt: skip


@router.post("/api/cranes/{crane}/done", status_code=201)
async def done(crane: str, request: Request, who: Anyone) -> dict[str, Any]:
    service = _service(request)
    _known_crane(service, crane)
    if not who.reports_done(crane):
        raise Refused(403, f"this token does not report the jobs of crane {crane}")
    body = await _json_body(request)
    return await run_in_threadpool(_store_completion, service, crane, body, who)


@router.get("/api/stream")
async def stream(request: Request, who: Reader) -> StreamingResponse:
    service = _service(request)
    queue: asyncio.Queue[tuple[str, dict[str, Any]]] = asyncio.Queue()
    service.listeners.add(queue)
    header = store.latest_header(service.engine)

    async def lines() -> AsyncIterator[str]:
        try:
            if header is not None:
                yield _sse("plan", {"version": header[0], "now": header[1]})
            while True:
                try:
                    kind, data = await asyncio.wait_for(queue.get(), HEARTBEAT)
                except TimeoutError:
                    yield ": heartbeat\n\n"
                    continue
                yield _sse(kind, data)
        finally:
            service.listeners.discard(queue)

    return StreamingResponse(lines(), media_type="text/event-stream",
                             headers={"Cache-Control": "no-cache",
                                      "X-Accel-Buffering": "no"})  # fmt: skip


def _store_events(service: Service, body: Any, who: Access) -> dict[str, Any]:
    """The posted events checked and stored in one transaction; the re-planner woken."""
    with service.writing:  # checked against the log as it is when they are stored
        checked = _events_of(body, service)
        bodies = [fields for _, fields in checked]
        picks = _picks(service, [e.move for e, _ in checked if e.kind == "move_delay"])
        due = [_due(event, picks) for event, _ in checked]
        ids = store.append_events(service.engine, bodies, who.sender, due=due)
    if service.planner is not None:
        service.planner.wake()
    return {"ids": ids}


def _picks(service: Service, moves: list[str | None]) -> dict[str, float]:
    """When the plan being worked picks ``moves`` (none before the first plan)."""
    plan = store.load_plan(service.engine) if moves else None
    if plan is None:
        return {}
    rows = plan.schedule[plan.schedule["move"].astype(str).isin(set(moves))]
    return dict(zip(rows["move"].astype(str), rows["pick"].astype(float), strict=True))


def _store_completion(service: Service, crane: str, body: Any, who: Access) -> dict[str, Any]:
    """A crane's report checked and stored (with the delay it implies, if any)."""
    with service.writing:
        move, at, delay, note = _completion(service, crane, body)
        due = None if delay is None else [float(delay["time"])]
        try:
            got = store.add_completion(service.engine, move, crane, at, who.sender, delay, due)
        except InvalidArgument as err:  # reported twice
            raise Refused(409, f"move: {err}", "move") from None
    if delay is not None and service.planner is not None:
        service.planner.wake()
    return {"id": got, "move": move, "time": at, "delay_event": delay is not None, "note": note}


def _known_crane(service: Service, crane: str) -> None:
    if crane not in {c.id for c in service.instance.cranes}:
        raise Refused(404, f"crane: the day has no crane {crane!r}", "crane")


def _sse(kind: str, data: Mapping[str, Any]) -> str:
    return f"event: {kind}\ndata: {json.dumps(dict(data))}\n\n"


__all__ = ["BOARD", "MAX_BODY", "MAX_EVENTS", "Refused", "Service", "create_app"]
