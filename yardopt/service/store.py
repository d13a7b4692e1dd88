"""Every read and write of the service's state, each write one transaction.

The state is in the database and nowhere else (:mod:`yardopt.service.schema`): a
request is answered only after its transaction has committed, and a plan is
committed together with the marks on the events it answers, so after a crash
(SIGKILL mid-re-plan) the events no plan answered are pending again and every other
event stays answered by exactly one version.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import pandas as pd
from sqlalchemy import Engine, func, insert, select, update
from sqlalchemy.exc import IntegrityError

from yardopt.errors import InvalidArgument
from yardopt.io.instance_file import instance_to_dict, parse_instance
from yardopt.model import Instance
from yardopt.service import codec, schema
from yardopt.service.clock import DayClock
from yardopt.service.tokens import Access, check_name, digest, new_token

#: Event statuses: waiting for a plan, answered by one, refused by the day.
PENDING, ANSWERED, REJECTED = "pending", "answered", "rejected"


# ---------------------------------------------------------------------------- the day


def save_day(engine: Engine, instance: Instance, clock: DayClock) -> None:
    """Store the day and its clock (the first start on an empty database)."""
    document = json.dumps(instance_to_dict(instance), allow_nan=False)
    with engine.begin() as db:
        db.execute(insert(schema.day).values(
            id=1, name=instance.name, document=document, created_at=time.time(),
            clock_wall=clock.wall, clock_day=clock.day, clock_speed=clock.speed,
        ))  # fmt: skip


def load_day(engine: Engine) -> tuple[Instance, DayClock] | None:
    """The stored day and its clock, or ``None`` on an empty database."""
    with engine.connect() as db:
        row = db.execute(select(schema.day).where(schema.day.c.id == 1)).first()
    if row is None:
        return None
    instance = parse_instance(json.loads(row.document), name=row.name)
    return instance, DayClock(row.clock_wall, row.clock_day, row.clock_speed)


def save_clock(engine: Engine, clock: DayClock) -> None:
    """A new clock mapping (a restart with another ``--speed``)."""
    with engine.begin() as db:
        db.execute(update(schema.day).where(schema.day.c.id == 1).values(
            clock_wall=clock.wall, clock_day=clock.day, clock_speed=clock.speed))  # fmt: skip


# ------------------------------------------------------------------------------ tokens


def add_token(engine: Engine, name: str, role: str, crane: str | None) -> str:
    """A new token for ``name``; only its digest is stored.

    Raises
    ------
    InvalidArgument
        A name already given (revoked tokens keep theirs: the event log names them).
    """
    token = new_token()
    try:
        with engine.begin() as db:
            db.execute(insert(schema.tokens).values(
                name=check_name(name), role=role, crane=crane, digest=digest(token),
                created_at=time.time(),
            ))  # fmt: skip
    except IntegrityError:
        raise InvalidArgument(f"--add-token: a token named {name!r} exists already") from None
    return token


def revoke_token(engine: Engine, name: str) -> None:
    """End the token ``name``.

    Raises
    ------
    InvalidArgument
        No live token has that name.
    """
    t = schema.tokens
    with engine.begin() as db:
        done = db.execute(update(t).where(t.c.name == name, t.c.revoked_at.is_(None))
                          .values(revoked_at=time.time()))  # fmt: skip
    if done.rowcount != 1:
        raise InvalidArgument(f"--revoke-token: no live token is named {name!r}")


def access_of(engine: Engine, token: str) -> Access | None:
    """Who ``token`` belongs to, or ``None`` for an unknown or revoked one."""
    t = schema.tokens
    with engine.connect() as db:
        row = db.execute(select(t.c.name, t.c.role, t.c.crane).where(
            t.c.digest == digest(token), t.c.revoked_at.is_(None))).first()  # fmt: skip
    return None if row is None else Access(row.name, row.role, row.crane)


# ------------------------------------------------------------------------------ events


@dataclass(frozen=True)
class StoredEvent:
    """An event of the log: its id, the day's time it was learnt and its fields."""

    id: int
    time: float
    fields: Mapping[str, Any]


def append_events(
    engine: Engine,
    bodies: Sequence[Mapping[str, Any]],
    sender: str,
    due: Sequence[float] | None = None,
    db: Any = None,
) -> list[int]:
    """Append events to the log in one transaction (or in ``db``'s); their ids.

    ``due`` is, per event, the day's time from which re-plans take it (default: its
    ``time``, when it is learnt).
    """
    if db is None:
        with engine.begin() as db:
            return append_events(engine, bodies, sender, due, db)
    now = time.time()
    ids = []
    for i, body in enumerate(bodies):
        when = float(body["time"]) if due is None else float(due[i])
        row = db.execute(insert(schema.events).values(
            received_at=now, sender=sender, time=when,
            body=json.dumps(dict(body), allow_nan=False), status=PENDING,
        ).returning(schema.events.c.id))  # fmt: skip
        ids.append(int(row.scalar_one()))
    return ids


def live_events(engine: Engine, until: float) -> list[StoredEvent]:
    """Every event not refused and due by ``until`` (the day's time), in the order
    received: what the day is made of then."""
    e = schema.events
    with engine.connect() as db:
        rows = db.execute(select(e.c.id, e.c.time, e.c.body)
                          .where(e.c.status != REJECTED, e.c.time <= until)
                          .order_by(e.c.id)).all()  # fmt: skip
    return [StoredEvent(r.id, r.time, json.loads(r.body)) for r in rows]


def pending_ids(engine: Engine, until: float) -> list[int]:
    """Events no plan has answered yet that are known by ``until`` (the day's time)."""
    e = schema.events
    with engine.connect() as db:
        rows = db.execute(select(e.c.id).where(e.c.status == PENDING, e.c.time <= until)
                          .order_by(e.c.id)).all()  # fmt: skip
    return [int(r.id) for r in rows]


def count_pending(engine: Engine) -> int:
    e = schema.events
    with engine.connect() as db:
        return int(db.execute(select(func.count()).where(e.c.status == PENDING)).scalar_one())


def reject_events(engine: Engine, ids: Iterable[int], reason: str) -> None:
    """Mark events refused by the day, with the reason; later re-plans leave them out."""
    e = schema.events
    with engine.begin() as db:
        db.execute(update(e).where(e.c.id.in_(list(ids)), e.c.status == PENDING)
                   .values(status=REJECTED, reason=reason))  # fmt: skip


def event_log(engine: Engine, after: int = 0, limit: int = 1000) -> list[dict[str, Any]]:
    """The log from id ``after`` on: every event with who sent it, when and its fate."""
    e = schema.events
    with engine.connect() as db:
        rows = db.execute(select(e).where(e.c.id > after).order_by(e.c.id).limit(limit)).all()
    return [
        {"id": r.id, "received_at": r.received_at, "sender": r.sender, "time": r.time,
         "event": json.loads(r.body), "status": r.status, "answered_by": r.answered_by,
         "reason": r.reason}
        for r in rows
    ]  # fmt: skip


# ------------------------------------------------------------------------------- plans


@dataclass(frozen=True)
class StoredPlan:
    """A committed plan: the whole day's schedule and trajectories, as made at ``now``."""

    version: int
    made_at: float
    now: float
    solver: str
    message: str
    runtime: float
    kpis: Mapping[str, float]
    schedule: pd.DataFrame
    trajectories: pd.DataFrame | None
    taken_at: float | None = None


def commit_plan(
    engine: Engine,
    plan: StoredPlan,
    answers: Iterable[int],
) -> int:
    """Commit ``plan`` as the next version, with the events it answers marked in the
    same transaction; the version it got (one more than the last)."""
    p, e = schema.plans, schema.events
    with engine.begin() as db:
        last = db.execute(select(func.max(p.c.version))).scalar_one()
        version = 1 if last is None else int(last) + 1
        db.execute(insert(p).values(
            version=version, made_at=plan.made_at, taken_at=plan.taken_at, now=plan.now,
            solver=plan.solver, message=plan.message, runtime=plan.runtime,
            kpis=json.dumps(dict(plan.kpis), allow_nan=False),
            schedule=codec.encode(plan.schedule),
            trajectories=None if plan.trajectories is None else codec.encode(plan.trajectories),
        ))  # fmt: skip
        ids = list(answers)
        if ids:
            db.execute(update(e).where(e.c.id.in_(ids), e.c.status == PENDING)
                       .values(status=ANSWERED, answered_by=version))  # fmt: skip
    return version


def latest_version(engine: Engine) -> int | None:
    with engine.connect() as db:
        last = db.execute(select(func.max(schema.plans.c.version))).scalar_one()
    return None if last is None else int(last)


def latest_header(engine: Engine) -> tuple[int, float] | None:
    """The newest plan's version and the day's time it was made at (no plan read)."""
    p = schema.plans
    with engine.connect() as db:
        row = db.execute(select(p.c.version, p.c.now).order_by(p.c.version.desc())
                         .limit(1)).first()  # fmt: skip
    return None if row is None else (int(row.version), float(row.now))


def load_plan(engine: Engine, version: int | None = None) -> StoredPlan | None:
    """Plan ``version`` (default: the newest), or ``None`` where there is none."""
    p = schema.plans
    query = select(p).order_by(p.c.version.desc()).limit(1)
    if version is not None:
        query = select(p).where(p.c.version == version)
    with engine.connect() as db:
        row = db.execute(query).first()
    if row is None:
        return None
    paths = None if row.trajectories is None else codec.decode(row.trajectories)
    return StoredPlan(row.version, row.made_at, row.now, row.solver, row.message,
                      row.runtime, json.loads(row.kpis), codec.decode(row.schedule),
                      paths, row.taken_at)  # fmt: skip


def record_failure(engine: Engine, now: float, message: str, ids: Sequence[int]) -> None:
    with engine.begin() as db:
        db.execute(
            insert(schema.failures).values(
                at=time.time(), now=now, message=message, events=json.dumps(list(ids))
            )
        )


def last_failure(engine: Engine) -> dict[str, Any] | None:
    f = schema.failures
    with engine.connect() as db:
        row = db.execute(select(f).order_by(f.c.id.desc()).limit(1)).first()
    if row is None:
        return None
    return {"at": row.at, "now": row.now, "message": row.message,
            "events": json.loads(row.events)}  # fmt: skip


# ------------------------------------------------------------------------- completions


def add_completion(
    engine: Engine,
    move: str,
    crane: str,
    at: float,
    sender: str,
    derived: Mapping[str, Any] | None = None,
    due: Sequence[float] | None = None,
) -> int:
    """Record ``move`` done by ``crane`` at ``at`` (with the event it implies, such as
    the delay of a job that ran long, in the same transaction); its id.

    Raises
    ------
    InvalidArgument
        The move was reported done already.
    """
    c = schema.completions
    try:
        with engine.begin() as db:
            event_id = None
            if derived is not None:
                event_id = append_events(engine, [derived], sender, due, db)[0]
            row = db.execute(insert(c).values(
                move=move, crane=crane, time=at, received_at=time.time(), sender=sender,
                event_id=event_id,
            ).returning(c.c.id))  # fmt: skip
            return int(row.scalar_one())
    except IntegrityError:
        raise InvalidArgument(f"move {move} was reported done already") from None


def done_moves(engine: Engine) -> dict[str, tuple[str, float]]:
    """Every move reported done: its crane and when."""
    c = schema.completions
    with engine.connect() as db:
        rows = db.execute(select(c.c.move, c.c.crane, c.c.time)).all()
    return {r.move: (r.crane, r.time) for r in rows}


__all__ = [
    "ANSWERED", "PENDING", "REJECTED", "StoredEvent", "StoredPlan", "access_of",
    "add_completion", "add_token", "append_events", "commit_plan", "count_pending",
    "done_moves", "event_log", "last_failure", "latest_header", "latest_version", "live_events",
    "load_day", "load_plan", "pending_ids", "record_failure", "reject_events",
    "revoke_token", "save_clock", "save_day",
]  # fmt: skip
