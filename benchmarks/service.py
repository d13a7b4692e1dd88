"""The live service under a simulated day's events (issue [17]): ``yardopt serve`` as a
subprocess, sent the events ``yardopt simulate`` draws for a seed at the day's times the
planner learns them, and the cranes' completions, on a clock ``--speed`` times as fast
as real time; its latency, the events it holds, and what it realises against
``yardopt.simulate`` (policy ``replan``) on the same draws.

1. A fresh database (SQLite in a temporary folder, or ``--db``, which must be empty) and
   a planner token. The server starts on a free port with its clock at
   ``--morning-speed`` (1/1000 of real time), so that its first plan (``--plan-time``)
   and the re-plan of what is known in the morning (the draw's events learnt at 0 s,
   given ``--plan-time`` too and ``--stability 0``: no work order is out before the day
   begins) are made at about 0 s of the day, as ``simulate`` makes its morning plan
   (the service's first plan takes no events); then it is stopped and started again at
   ``--speed`` (the service re-anchors its clock at the day's time it has reached).
2. For ``--hours`` of the day, on one ``httpx.AsyncClient``: the sender posts each drawn
   event when the server's clock (``GET /api/health``, re-read every 10 s) reaches the
   time the planner learns it (a truck's real time 900 s ahead, a train's 3,600 s
   ahead, a breakdown when it happens: ``yardopt.day.simulation``), and a stuck
   twistlock (``move_delay``) when its move begins in the plan being worked, as
   ``simulate`` does; the cranes report every job whose end in the plan being worked
   has passed, done at that end (a delayed job once the plan holds its delay, so at the
   end planned before plus the drawn delay; if the delay was refused, at that time
   anyway, so the service derives the delay itself); the listener reads ``/api/stream``
   and fetches each plan committed.
3. After the span, the log is waited on (``--drain`` s at most) until nothing is pending
   and read: every event sent must be in the log, answered; the re-plan latency from a
   plan's batch taken to the plan made (``plans.taken_at``, ``plans.made_at``), from an
   event's receipt (``received_at``) to the plan answering it made and to its commit
   seen on the stream; the open moves of each re-plan (not picked at the plan's
   ``now``); the failures (the ``failures`` table, the stream's, ``last_failure``).
4. ``yardopt.simulate`` with policy ``replan`` on the same draw, re-plan time, stability
   and slack, for each ``--every`` (0: news planned at once, as the service does; 300:
   ``yardopt simulate``'s planner cycle). ``simulate`` runs the whole day (its span
   cannot be cut), so both sides are judged on the moves done (ended) within the span:
   the KPIs of those rows of each side's last plan (``yardopt.timing.evaluate.kpis``).

The default seed, 11, is the first whose first two hours hold a breakdown (seed 0's
first breakdown is at 19 h).

``--flood R`` posts R more events a second besides the draw's (the last truck arrival
said again: the same fact), to see what rate the service holds.

Usage: python benchmarks/service.py [--hours 2] [--speed 10] [--seed 11]
       [--deviation ...] [--every 0,300] [--flood 0] [--db postgresql://...]
       [--markdown out.md] [--out plans.csv]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import math
import os
import platform
import re
import resource
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pandas as pd
import psutil
from sqlalchemy import select
from sqlalchemy.exc import SQLAlchemyError

import yardopt
from yardopt.day.simulation import Draw, draw, parse_deviations, simulate
from yardopt.io.atomic import atomic_write
from yardopt.io.markdown import markdown_table
from yardopt.service import codec, schema, store
from yardopt.service.database import engine_for
from yardopt.timing.evaluate import kpis

INSTANCE = "instances/day_800_3rmg.yaml"
DEVIATION = "truck=N(0,600),train=N(0,900),breakdown=0.5@1800,delay=0.1@120"
#: The fields of an event as the API takes them (docs/replanning.md).
EVENT_FIELDS = ("time", "kind", "move", "truck", "train", "crane", "at", "until", "extra")
#: Wall seconds between the client's looks (events due, jobs ended).
TICK = 0.1
#: Wall seconds between re-reads of the server's clock.
SYNC = 10.0


# --------------------------------------------------------------------------- the server


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _yardopt(*argv: str) -> list[str]:
    return [sys.executable, "-m", "yardopt", *argv]


def _add_token(db: str) -> str:
    done = subprocess.run(
        _yardopt("serve", "--db", db, "--add-token", "bench", "--role", "planner"),
        capture_output=True,
        text=True,
        check=True,
    )
    return done.stdout.strip().splitlines()[-1]


@dataclass
class Server:
    """One run of ``yardopt serve`` (a subprocess of this script), its log in a file."""

    proc: subprocess.Popen[bytes]
    port: int
    log: Path
    children: set[int] = field(default_factory=set)

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def rss(self) -> tuple[float, float]:
        """The server's and its worker's resident memory now (MiB)."""
        try:
            me = psutil.Process(self.proc.pid)
            kids = me.children(recursive=True)
            self.children |= {k.pid for k in kids}
            mine = me.memory_info().rss
            theirs = sum(k.memory_info().rss for k in kids)
        except psutil.Error:
            return 0.0, 0.0
        return mine / 2**20, theirs / 2**20

    def stop(self) -> None:
        """SIGTERM (uvicorn shuts down, the planner stops), then its worker if it is left."""
        self.rss()  # learn the worker's pid while the server runs
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        for pid in self.children:
            try:
                psutil.Process(pid).kill()
            except psutil.Error:
                pass


def _start(args: argparse.Namespace, db: str, folder: Path, speed: float, first: bool) -> Server:
    """The server; the first start (the morning) with the day's file, and its re-plan of
    the morning's news given the first plan's time and no price on moving work orders
    (none has been issued before the day begins), as ``simulate`` plans its morning."""
    port = _free_port()
    replan_time, stability = (args.plan_time, 0.0) if first else (args.replan_time, args.stability)
    argv = [
        "serve", *([args.instance] if first else []), "--db", db, "--port", str(port),
        "--speed", repr(speed), "--plan-time", repr(args.plan_time),
        "--replan-time", repr(replan_time), "--seed", str(args.seed),
        "--stability", repr(stability), "--slack", repr(args.slack),
    ]  # fmt: skip
    log = folder / f"server_{'morning' if first else 'day'}.log"
    with log.open("wb") as out:
        proc = subprocess.Popen(_yardopt(*argv), stdout=out, stderr=subprocess.STDOUT)
    return Server(proc, port, log)


async def _health(client: httpx.AsyncClient) -> dict[str, Any]:
    r = await client.get("/api/health")
    r.raise_for_status()
    return dict(r.json())


async def _ready(client: httpx.AsyncClient, server: Server, timeout: float) -> dict[str, Any]:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if server.proc.poll() is not None:
            raise SystemExit(f"the server ended (exit {server.proc.returncode}): {_tail(server)}")
        try:
            return await _health(client)
        except (httpx.TransportError, httpx.HTTPStatusError):
            await asyncio.sleep(0.2)
    raise SystemExit(f"the server did not answer within {timeout:g} s: {_tail(server)}")


async def _settled(client: httpx.AsyncClient, version: int, timeout: float) -> dict[str, Any]:
    """Health once plan ``version`` is committed and nothing is pending or re-planning."""
    end = time.monotonic() + timeout
    h = await _health(client)
    while time.monotonic() < end:
        h = await _health(client)
        if (h["version"] or 0) >= version and not h["pending_events"] and not h["replanning"]:
            return h
        await asyncio.sleep(0.5)
    return h


def _tail(server: Server, lines: int = 20) -> str:
    text = server.log.read_text(errors="replace") if server.log.exists() else ""
    return "\n".join(text.splitlines()[-lines:])


# --------------------------------------------------------------------------- the client


class Clock:
    """The server's day clock as GET /api/health tells it, between looks run on."""

    def __init__(self) -> None:
        self.day, self.wall, self.speed = 0.0, time.time(), 1.0

    async def sync(self, client: httpx.AsyncClient) -> dict[str, Any]:
        before = time.time()
        h = await _health(client)
        after = time.time()
        self.day, self.wall = float(h["now"]), (before + after) / 2
        self.speed = float(h.get("speed") or self.speed)
        return h

    def now(self) -> float:
        return self.day + (time.time() - self.wall) * self.speed


@dataclass
class Live:
    """What the client knows and did during the span."""

    plan: dict[str, dict[str, Any]] = field(default_factory=dict)
    version: int = 0
    sent: list[tuple[float, int, str]] = field(default_factory=list)  # wall, id, kind
    post_s: list[float] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)
    delay_ids: dict[str, int] = field(default_factory=dict)  # move -> its move_delay's id
    status: dict[int, tuple[str, int | None]] = field(default_factory=dict)
    reported: dict[str, float] = field(default_factory=dict)
    done_s: list[float] = field(default_factory=list)
    done_refused: list[str] = field(default_factory=list)
    derived: int = 0
    commits: dict[int, float] = field(default_factory=dict)  # version -> wall seen
    failures: list[tuple[float, str]] = field(default_factory=list)
    fetches: int = 0
    rss: tuple[float, float] = (0.0, 0.0)
    last_truck: dict[str, Any] | None = None
    changed: asyncio.Event = field(default_factory=asyncio.Event)


def _fields(event: Any) -> dict[str, Any]:
    return {k: getattr(event, k) for k in EVENT_FIELDS if getattr(event, k) is not None}


async def _post(
    client: httpx.AsyncClient, live: Live, batch: list[dict[str, Any]]
) -> list[int | None]:
    """Post events; each one's id (``None``: refused). A batch refused whole (422) is
    posted again one by one, so only the events at fault are lost (and counted)."""
    began = time.perf_counter()
    r = await client.post("/api/events", json=batch)
    live.post_s.append(time.perf_counter() - began)
    if r.status_code == 202:
        ids = [int(i) for i in r.json()["ids"]]
        wall = time.time()
        live.sent += [(wall, i, str(b["kind"])) for i, b in zip(ids, batch, strict=True)]
        return list(ids)
    if len(batch) > 1 and r.status_code == 422:
        out: list[int | None] = []
        for one in batch:
            out += await _post(client, live, [one])
        return out
    live.refused.append(
        f"{r.status_code} {batch[0]['kind']} at {batch[0]['time']:,.1f} s: {r.text[:300]}"
    )
    return [None]


async def _sender(
    client: httpx.AsyncClient, live: Live, clock: Clock, drawn: Draw, t_end: float
) -> None:
    """Each drawn event when the server's clock reaches the time it is learnt; each
    stuck twistlock when its move begins in the plan being worked."""
    events = [e for e in drawn.events if 0 < e.time <= t_end]
    i, synced = 0, time.monotonic()
    while True:
        if time.monotonic() - synced > SYNC:
            await clock.sync(client)
            synced = time.monotonic()
        now = clock.now()
        batch = []
        while i < len(events) and events[i].time <= now:
            batch.append(_fields(events[i]))
            i += 1
        for move, extra in drawn.delays.items():
            row = live.plan.get(move)
            if move in live.delay_ids or row is None or row["pick"] + 0.1 > min(now, t_end):
                continue
            batch.append(
                {"time": row["pick"] + 0.1, "kind": "move_delay", "move": move, "extra": extra}
            )
        if batch:
            trucks = [b for b in batch if b["kind"] == "truck_arrival"]
            live.last_truck = trucks[-1] if trucks else live.last_truck
            ids = await _post(client, live, batch)
            for body, eid in zip(batch, ids, strict=True):
                if body["kind"] == "move_delay":  # refused at POST: -1
                    live.delay_ids[str(body["move"])] = -1 if eid is None else eid
        if now >= t_end:
            return
        await asyncio.sleep(TICK)


async def _flood(
    client: httpx.AsyncClient, live: Live, clock: Clock, rate: float, t_end: float
) -> None:
    """``rate`` more events a second (``--flood``): the last truck arrival sent, said
    again at the day's now (the same fact: it changes nothing but the log's length)."""
    while clock.now() < t_end:
        if live.last_truck is not None:
            body = {**live.last_truck, "time": clock.now()}
            if (await _post(client, live, [body]))[0] is not None:
                live.sent[-1] = (*live.sent[-1][:2], "truck_arrival (repeated)")
        await asyncio.sleep(1.0 / rate)


async def _cranes(
    client: httpx.AsyncClient, live: Live, clock: Clock, drawn: Draw, t_end: float
) -> None:
    """Every job whose end in the plan being worked has passed, reported done at it."""
    while True:
        now = min(clock.now(), t_end)
        for move, row in sorted(live.plan.items(), key=lambda kv: kv[1]["end"]):
            if move in live.reported or row["end"] > now:
                continue
            at = float(row["end"])
            if move in drawn.delays:
                eid = live.delay_ids.get(move)
                state, by = live.status.get(eid, ("pending", None)) if eid else ("pending", None)
                if eid == -1 or state == "rejected":
                    at += drawn.delays[move]  # the service derives the delay from the report
                elif eid is None or state != "answered" or (by or 0) > live.version:
                    continue  # its delay is not in the plan being worked yet
                if at > now:
                    continue
            began = time.perf_counter()
            r = await client.post(
                f"/api/cranes/{row['crane']}/done", json={"move": move, "time": at}
            )
            live.done_s.append(time.perf_counter() - began)
            live.reported[move] = at
            if r.status_code == 201:
                live.derived += bool(r.json().get("delay_event"))
            else:
                live.done_refused.append(f"{move} at {at:,.1f} s: {r.status_code} {r.text[:200]}")
        if clock.now() >= t_end:
            return
        await asyncio.sleep(TICK)


async def _listen(client: httpx.AsyncClient, live: Live) -> None:
    """The stream: each commit's wall time as seen, each failure."""
    timeout = httpx.Timeout(None, connect=10.0)
    async with client.stream("GET", "/api/stream", timeout=timeout) as r:
        kind = ""
        async for line in r.aiter_lines():
            if line.startswith("event:"):
                kind = line[6:].strip()
            elif line.startswith("data:"):
                data = json.loads(line[5:])
                if kind == "plan":
                    live.commits.setdefault(int(data["version"]), time.time())
                elif kind == "failure":
                    live.failures.append((time.time(), str(data.get("message"))))
                live.changed.set()
            elif not line:
                kind = ""


async def _fetch(client: httpx.AsyncClient, live: Live) -> None:
    """The plan being worked, fetched at each commit (and every 2 s), and the fate of
    the delays sent."""
    while True:
        try:
            await asyncio.wait_for(live.changed.wait(), 2.0)
        except TimeoutError:
            pass
        live.changed.clear()
        await _refresh(client, live)


async def _refresh(client: httpx.AsyncClient, live: Live) -> None:
    r = await client.get("/api/plan")
    if r.status_code == 200:
        got = r.json()
        live.plan = {str(m["move"]): m for m in got["moves"]}
        live.version = int(got["version"])
        live.fetches += 1
    unsettled = [
        i
        for i in live.delay_ids.values()
        if i > 0 and live.status.get(i, ("",))[0] in ("", "pending")
    ]
    if unsettled:
        r = await client.get("/api/events", params={"after": min(unsettled) - 1, "limit": 10000})
        for e in r.json()["events"]:
            if int(e["id"]) in unsettled:
                live.status[int(e["id"])] = (str(e["status"]), e["answered_by"])


async def _memory(server: Server, live: Live) -> None:
    while True:
        mine, theirs = server.rss()
        live.rss = (max(live.rss[0], mine), max(live.rss[1], theirs))
        await asyncio.sleep(1.0)


async def _log(client: httpx.AsyncClient) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    while True:
        r = await client.get(
            "/api/events", params={"after": out[-1]["id"] if out else 0, "limit": 10000}
        )
        page = r.json()["events"]
        out += page
        if len(page) < 10000:
            return out


# ----------------------------------------------------------------------------- the run


async def _morning(args: argparse.Namespace, db: str, folder: Path, drawn: Draw) -> dict[str, Any]:
    """The first plan and the morning's news, made at about 0 s of the day."""
    server = _start(args, db, folder, args.morning_speed, first=True)
    try:
        headers = {"Authorization": f"Bearer {args.token}"}
        async with httpx.AsyncClient(base_url=server.url, headers=headers, timeout=60) as client:
            await _ready(client, server, 120)
            began = time.perf_counter()
            h = await _settled(client, 1, args.plan_time + 300)
            first = time.perf_counter() - began
            known = [_fields(e) for e in drawn.events if e.time <= 0]
            news = 0.0
            if known:
                r = await client.post("/api/events", json=known)
                r.raise_for_status()
                began = time.perf_counter()
                h = await _settled(client, 2, args.plan_time + 300)
                news = time.perf_counter() - began
            return {
                "first_plan_s": first,
                "news_s": news,
                "morning_events": len(known),
                "health": h,
                "rss": server.rss(),
            }
    finally:
        server.stop()


async def _day(args: argparse.Namespace, db: str, folder: Path, drawn: Draw) -> dict[str, Any]:
    server = _start(args, db, folder, args.speed, first=False)
    live = Live()
    tasks: list[asyncio.Task[Any]] = []
    try:
        headers = {"Authorization": f"Bearer {args.token}"}
        limits = httpx.Limits(max_connections=20)
        async with httpx.AsyncClient(
            base_url=server.url, headers=headers, timeout=60, limits=limits
        ) as client:
            await _ready(client, server, 120)
            clock = Clock()
            h = await clock.sync(client)
            start_version = int(h["version"] or 0)
            t_start = clock.now()
            t_end = t_start + 3600.0 * args.hours
            await _refresh(client, live)
            tasks = [
                asyncio.create_task(c)
                for c in (_listen(client, live), _fetch(client, live), _memory(server, live))
            ]
            wall0 = time.time()
            await asyncio.gather(
                _sender(client, live, clock, drawn, t_end),
                _cranes(client, live, clock, drawn, t_end),
                *([_flood(client, live, clock, args.flood, t_end)] if args.flood > 0 else []),
            )
            wall_span = time.time() - wall0
            # the log waited on until nothing is pending
            drained_from = time.monotonic()
            health = await _health(client)
            while time.monotonic() - drained_from < args.drain:
                health = await _health(client)
                if not health["pending_events"] and not health["replanning"]:
                    break
                await asyncio.sleep(0.5)
            drain = time.monotonic() - drained_from
            health = await _health(client)
            await asyncio.sleep(1.0)  # the last commit's notice on the stream
            log = await _log(client)
            for task in tasks:
                task.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)
    finally:
        for task in tasks:
            task.cancel()
        server.stop()
    return {
        "live": live,
        "log": log,
        "health": health,
        "t_start": t_start,
        "t_end": t_end,
        "wall": wall_span,
        "wall0": wall0,
        "drain_s": drain,
        "start_version": start_version,
        "server": server,
        "client_rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def _plans(db: str) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The plans table (with each re-plan's open moves), the failures, the last schedule."""
    engine = engine_for(db)
    p = schema.plans
    rows = []
    with engine.connect() as conn:
        for r in conn.execute(
            select(
                p.c.version, p.c.made_at, p.c.taken_at, p.c.now, p.c.runtime, p.c.schedule
            ).order_by(p.c.version)
        ):
            schedule = codec.decode(r.schedule)
            rows.append(
                {
                    "version": r.version,
                    "made_at": r.made_at,
                    "taken_at": r.taken_at,
                    "now": r.now,
                    "runtime": r.runtime,
                    "open": int((schedule["pick"] >= r.now - 1e-9).sum()),
                }
            )
        failures = pd.DataFrame(conn.execute(select(schema.failures)).mappings().all())
    last = store.load_plan(engine)
    engine.dispose()
    assert last is not None
    return pd.DataFrame(rows), failures, last.schedule


def _q(values: Any) -> tuple[float, float, float]:
    a = np.asarray(list(values), float)
    if not len(a):
        return (math.nan, math.nan, math.nan)
    return float(np.median(a)), float(np.quantile(a, 0.95)), float(a.max())


def _mpm(values: Any, digits: int = 2) -> str:
    med, p95, top = _q(values)
    return "" if math.isnan(med) else f"{med:.{digits}f} / {p95:.{digits}f} / {top:.{digits}f}"


def _span_kpis(schedule: pd.DataFrame, t_end: float) -> dict[str, float]:
    """The KPIs of the moves done (ended) by ``t_end``."""
    done = schedule[schedule["end"] <= t_end + 1e-9]
    f = kpis(done)
    return {
        "moves done": len(done),
        "truck wait mean s": f["truck_wait_mean"],
        "truck wait p95 s": f["truck_wait_p95"],
        "lateness s": f["lateness"],
        "late trains": f["late_trains"],
        "empty travel s": f["empty_travel"],
    }


_PROGRESS = re.compile(r": ([\d,.]+) s, (\d+) re-plans")


def _baseline(
    args: argparse.Namespace, instance: yardopt.Instance, every: float, t_end: float
) -> dict[str, Any]:
    """``simulate`` (policy replan) on the same draw: its KPIs over the span and its
    re-plans' latency within it (each re-plan's day time read from the progress line)."""
    nows: list[float] = []

    def progress(line: str) -> None:
        match = _PROGRESS.search(line)
        if match:
            nows.append(float(match[1].replace(",", "")))

    began = time.perf_counter()
    run = simulate(
        instance,
        "replan",
        args.deviation,
        args.seed,
        plan_time=args.plan_time,
        replan_time=args.replan_time,
        every=every,
        stability=args.stability,
        slack=args.slack,
        progress=progress,
    )
    wall = time.perf_counter() - began
    lat = list(run.latencies)
    inside = (
        [x for x, now in zip(lat, nows, strict=False) if now <= t_end]
        if len(nows) == len(lat)
        else lat
    )
    print(
        f"simulate replan every {every:g} s: {wall:,.0f} s wall, {len(lat)} re-plans "
        f"({len(inside)} in the span)",
        flush=True,
    )
    return {
        "kpis": _span_kpis(run.schedule, t_end),
        "latencies": inside,
        "wall": wall,
        "whole": bool(len(nows) == len(lat)),
    }


def _machine() -> str:
    model = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = psutil.virtual_memory().total / 2**30
    return (
        f"{os.cpu_count()} cores ({platform.machine()}, {model or 'unknown CPU'}), "
        f"{mem:.0f} GiB; Python {platform.python_version()}, yardopt {yardopt.__version__}, "
        f"httpx {httpx.__version__}"
    )


def report(
    args: argparse.Namespace,
    morning: dict[str, Any],
    day: dict[str, Any],
    plans: pd.DataFrame,
    failures: pd.DataFrame,
    last: pd.DataFrame,
    baselines: dict[float, dict[str, Any]],
) -> tuple[str, dict[str, Any]]:
    live: Live = day["live"]
    log = {int(e["id"]): e for e in day["log"]}
    wall, t_start, t_end = day["wall"], day["t_start"], day["t_end"]
    live_plans = plans[plans["version"] > day["start_version"]]
    made = dict(zip(plans["version"], plans["made_at"], strict=True))
    # events: every one sent answered?
    sent_ids = [i for _, i, _ in live.sent]
    fate = Counter(log[i]["status"] if i in log else "missing" for i in sent_ids)
    lost = len(sent_ids) - fate.get("answered", 0) + len(live.refused)
    per_second = Counter(int(w - day["wall0"]) for w, _, _ in live.sent)
    to_made = [
        made[log[i]["answered_by"]] - log[i]["received_at"]
        for i in sent_ids
        if i in log and log[i]["answered_by"] in made
    ]
    to_seen = [
        live.commits[log[i]["answered_by"]] - log[i]["received_at"]
        for i in sent_ids
        if i in log and log[i]["answered_by"] in live.commits
    ]
    batch = (live_plans["made_at"] - live_plans["taken_at"]).dropna()
    opened = live_plans.loc[batch.index, "open"]
    live_failures = failures[failures["at"] >= day["wall0"]] if len(failures) else failures
    kinds = Counter(k for _, _, k in live.sent)
    figures: dict[str, Any] = {
        "instance": f"{Path(args.instance).stem} ({len(last)} moves)",
        "deviations (seed)": f"{args.deviation} ({args.seed})",
        "span of the day": f"{t_start:,.0f} to {t_end:,.0f} s ({args.hours:g} h) at "
        f"x{args.speed:g}: {wall:,.0f} s wall",
        "morning (clock at 1/1000)": f"first plan {morning['first_plan_s']:.1f} s wall; the "
        f"{morning['morning_events']} events known at 0 s re-planned in "
        f"{morning['news_s']:.1f} s",
        "events sent": f"{len(sent_ids)} ("
        + ", ".join(f"{k} {n}" for k, n in sorted(kinds.items()))
        + ")",
        "events/s held (mean / peak in a second)": f"{len(sent_ids) / wall:.3f} / "
        f"{max(per_second.values(), default=0)}",
        "POST /api/events answer s (median / p95 / max)": _mpm(live.post_s, 3),
        "jobs reported done (refused; delays derived)": f"{len(live.reported)} "
        f"({len(live.done_refused)}; "
        f"{live.derived})",
        "POST done answer s (median / p95 / max)": _mpm(live.done_s, 3),
        "plan versions committed in the span": f"{len(live_plans)} (versions "
        f"{int(live_plans['version'].min()) if len(live_plans) else '-'}"
        f" to {int(plans['version'].max())})",
        "open moves at the re-plans (min / median / max)": (
            f"{int(opened.min())} / {int(opened.median())} / {int(opened.max())}"
            if len(opened)
            else ""
        ),
        "re-plan latency s, batch taken to plan made (median / p95 / max)": _mpm(batch),
        "the first re-plan after the start, s (the worker process starting)": (
            f"{batch.iloc[0]:.2f}; without it {_mpm(batch.iloc[1:])}" if len(batch) else ""
        ),
        "event received to its plan made s (median / p95 / max)": _mpm(to_made),
        "event received to its commit on the stream s (median / p95 / max)": _mpm(to_seen),
        "failures (table / stream)": f"{len(live_failures)} / {len(live.failures)}",
        "last_failure at the end": str(day["health"].get("last_failure")),
        "events lost (not answered)": f"{lost} ("
        + ", ".join(f"{k} {n}" for k, n in sorted(fate.items()))
        + (f", refused at POST {len(live.refused)}" if live.refused else "")
        + ")",
        "pending at the end (drained in)": f"{day['health']['pending_events']} "
        f"({day['drain_s']:.1f} s)",
        "peak RSS MiB (server / worker / this client)": f"{live.rss[0]:.0f} / {live.rss[1]:.0f} / "
        f"{day['client_rss']:.0f}",
    }
    text = [
        f"machine: {_machine()}",
        "",
        "The live service (`yardopt serve`) under the simulated day",
        "",
        markdown_table(
            pd.DataFrame({"figure": list(figures), "value": [str(v) for v in figures.values()]})
        ),
    ]
    # latency by size
    if len(batch):
        frame = pd.DataFrame({"open": opened.to_numpy(), "s": batch.to_numpy()})
        width = args.bucket
        frame["bucket"] = (frame["open"] // width) * width
        rows = []
        for lo, rows_ in frame.groupby("bucket"):
            med, p95, top = _q(rows_["s"])
            rows.append(
                {
                    "open moves": f"{int(lo)}-{int(lo) + width - 1}",
                    "re-plans": len(rows_),
                    "median s": med,
                    "p95 s": p95,
                    "max s": top,
                    f"under {args.goal:g} s": f"{(rows_['s'] < args.goal).mean():.0%}",
                }
            )
        text += [
            "",
            "Re-plan latency (batch taken to plan made) by open moves",
            "",
            markdown_table(pd.DataFrame(rows), digits=2),
        ]
    # KPIs against simulate
    rows = [
        {
            "run": f"service (x{args.speed:g})",
            **_span_kpis(last, t_end),
            "re-plans in the span": len(live_plans),
            "latency s (median / p95 / max)": _mpm(batch),
        }
    ]
    for every, got in baselines.items():
        rows.append(
            {
                "run": f"simulate replan, every {every:g} s",
                **got["kpis"],
                "re-plans in the span": len(got["latencies"]),
                "latency s (median / p95 / max)": _mpm(got["latencies"]),
            }
        )
    text += [
        "",
        f"Realised over the span: the moves done by {t_end:,.0f} s of the day, from "
        "each side's last plan",
        "",
        markdown_table(pd.DataFrame(rows), digits=1),
    ]
    big = batch[opened >= 500]
    p95 = _q(big)[1]
    text += [
        "",
        f"Goal: p95 under {args.goal:g} s at 500 open moves or more: "
        + (
            "no re-plan at that size"
            if not len(big)
            else f"{p95:.2f} s over {len(big)} re-plans ({'met' if p95 < args.goal else 'missed'})"
        )
        + f"; events lost: {lost}.",
    ]
    notes = live.refused + live.done_refused
    notes += [f"stream failure: {m}" for _, m in live.failures]
    if len(live_failures):
        notes += [
            f"failure at {r['now']:,.0f} s of the day: {r['message']}"
            for r in live_failures.to_dict("records")
        ]
    not_answered = [log[i] for i in sent_ids if i in log and log[i]["status"] != "answered"]
    notes += [
        f"event {e['id']} {e['event']['kind']} {e['status']}: {e['reason']}"
        for e in not_answered[:10]
    ]
    if notes:
        text += ["", "Problems:"] + [f"- {n}" for n in notes[:40]]
    return "\n".join(text), figures


async def _run(args: argparse.Namespace, db: str, folder: Path, drawn: Draw) -> tuple[Any, ...]:
    morning = await _morning(args, db, folder, drawn)
    print(
        f"morning: first plan in {morning['first_plan_s']:.1f} s wall, "
        f"{morning['morning_events']} events known at 0 s re-planned "
        f"(version {morning['health']['version']})",
        flush=True,
    )
    day = await _day(args, db, folder, drawn)
    return morning, day


def _holds_day(db: str) -> bool:
    try:
        return store.load_day(engine_for(db)) is not None
    except SQLAlchemyError:  # no tables yet
        return False


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instance", default=INSTANCE)
    parser.add_argument("--hours", type=float, default=2.0, help="span of the day simulated")
    parser.add_argument("--speed", type=float, default=10.0, help="the day clock's speed")
    parser.add_argument(
        "--morning-speed",
        type=float,
        default=0.001,
        help="the clock's speed while the first plan is made",
    )
    parser.add_argument("--seed", type=int, default=11, help="the draw's (and searches') seed")
    parser.add_argument("--deviation", default=DEVIATION)
    parser.add_argument("--plan-time", type=float, default=30.0)
    parser.add_argument("--replan-time", type=float, default=0.7)  # the service's default
    parser.add_argument("--stability", type=float, default=300.0)
    parser.add_argument(
        "--slack",
        type=float,
        default=900.0,
        help="both sides' (simulate's replan default; the service's is 0)",
    )
    parser.add_argument(
        "--every", default="0,300", help="simulate's planner cycles to compare with ('' for none)"
    )
    parser.add_argument("--db", help="an empty database (default: SQLite in a temp folder)")
    parser.add_argument("--drain", type=float, default=60.0, help="wall s to wait for the log")
    parser.add_argument("--bucket", type=int, default=100, help="open moves a latency row")
    parser.add_argument("--goal", type=float, default=1.5, help="the p95 latency goal (s)")
    parser.add_argument(
        "--flood",
        type=float,
        default=0.0,
        help="more events a second: the last truck arrival said again",
    )
    parser.add_argument("--keep", action="store_true", help="keep the temp folder")
    parser.add_argument("--out", help="the plans (version, times, open moves) as CSV")
    parser.add_argument("--markdown", help="write the tables here too")
    args = parser.parse_args()
    instance = yardopt.read_instance(args.instance)
    drawn = draw(instance, parse_deviations(args.deviation), args.seed)
    folder = Path(tempfile.mkdtemp(prefix="yardopt_service_"))
    db = args.db or f"sqlite:///{folder / 'day.db'}"
    if args.db and _holds_day(args.db):
        raise SystemExit(f"--db {args.db}: holds a day already; give an empty database")
    args.token = _add_token(db)
    print(f"folder {folder}, database {db.split('@')[-1]}", flush=True)
    morning, day = asyncio.run(_run(args, db, folder, drawn))
    print(
        f"span done: {len(day['live'].sent)} events sent, {len(day['live'].reported)} jobs "
        f"reported, in {day['wall']:,.0f} s wall",
        flush=True,
    )
    plans, failures, last = _plans(db)
    server_log = [
        line
        for s in ("morning", "day")
        for line in (folder / f"server_{s}.log").read_text(errors="replace").splitlines()
        if line.strip()
    ]
    baselines = {}
    for every in [float(e) for e in args.every.split(",") if e.strip()]:
        baselines[every] = _baseline(args, instance, every, day["t_end"])
    text, _ = report(args, morning, day, plans, failures, last, baselines)
    text += "\n\nServer log (both starts):\n" + "\n".join(f"    {line}" for line in server_log[:60])
    print(text)
    if args.markdown:
        atomic_write(args.markdown, text + "\n")
    if args.out:
        atomic_write(args.out, plans.to_csv(index=False))
    if not args.keep and not args.db:
        for path in sorted(folder.iterdir()):
            path.unlink()
        folder.rmdir()


if __name__ == "__main__":
    main()
