"""The service's tables: one schema for SQLite and PostgreSQL.

Everything the service knows is here, nothing only in memory, so the state after a
restart is the state before it: the day, the append-only log of events as received,
the crane completions, every committed plan and every failed re-plan, and the access
tokens (hashed). The migrations in ``yardopt/service/migrations`` build exactly these
tables (``tests/test_service_store.py`` compares them).
"""

from __future__ import annotations

from sqlalchemy import (
    Column,
    Float,
    ForeignKey,
    Index,
    Integer,
    LargeBinary,
    MetaData,
    String,
    Table,
    Text,
)

metadata = MetaData()

#: The day being planned (one row): its instance as the instance file's document
#: (JSON) and the clock mapping wall time to the day's seconds.
day = Table(
    "day",
    metadata,
    Column("id", Integer, primary_key=True),
    Column("name", String(200), nullable=False),
    Column("document", Text, nullable=False),
    Column("created_at", Float, nullable=False),
    Column("clock_wall", Float, nullable=False),
    Column("clock_day", Float, nullable=False),
    Column("clock_speed", Float, nullable=False),
)

#: Every event as received, never changed but for its status: ``pending`` until a
#: committed plan answers it (``answered_by``), or ``rejected`` with the reason when the
#: day refused it at re-planning.
events = Table(
    "events",
    metadata,
    Column("id", Integer, primary_key=True, autoincrement=True),
    Column("received_at", Float, nullable=False),
    Column("sender", String(200), nullable=False),
    Column("time", Float, nullable=False),
    Column("body", Text, nullable=False),
    Column("status", String(16), nullable=False),
    Column("answered_by", Integer, nullable=True),
    Column("reason", Text, nullable=True),
)
Index("events_status", events.c.status)

#: Jobs reported done by the cranes: each move once.
completions = Table(
    "completions",
    metadata,
    Column("id", Integer, primary_key=True, autoincrement=True),
    Column("move", String(200), nullable=False, unique=True),
    Column("crane", String(200), nullable=False),
    Column("time", Float, nullable=False),
    Column("received_at", Float, nullable=False),
    Column("sender", String(200), nullable=False),
    Column("event_id", Integer, ForeignKey("events.id"), nullable=True),
)

#: Every committed plan: its version (only growing), the day's time it was made at (and
#: the wall times its batch of events was taken and it was made), the
#: whole day's schedule and trajectories (:mod:`yardopt.service.codec`) and its KPIs.
plans = Table(
    "plans",
    metadata,
    Column("version", Integer, primary_key=True, autoincrement=False),
    Column("made_at", Float, nullable=False),
    Column("taken_at", Float, nullable=True),
    Column("now", Float, nullable=False),
    Column("solver", String(64), nullable=False),
    Column("message", Text, nullable=False),
    Column("runtime", Float, nullable=False),
    Column("kpis", Text, nullable=False),
    Column("schedule", LargeBinary, nullable=False),
    Column("trajectories", LargeBinary, nullable=True),
)

#: Re-plans that were not committed (refused by the day, or invalid): what and why.
failures = Table(
    "failures",
    metadata,
    Column("id", Integer, primary_key=True, autoincrement=True),
    Column("at", Float, nullable=False),
    Column("now", Float, nullable=False),
    Column("message", Text, nullable=False),
    Column("events", Text, nullable=False),
)

#: Access tokens, stored as their SHA-256 (a token is 32 random bytes, so a fast hash
#: cannot be searched backwards); ``revoked_at`` ends one.
tokens = Table(
    "tokens",
    metadata,
    Column("id", Integer, primary_key=True, autoincrement=True),
    Column("name", String(200), nullable=False, unique=True),
    Column("role", String(16), nullable=False),
    Column("crane", String(200), nullable=True),
    Column("digest", String(64), nullable=False, unique=True),
    Column("created_at", Float, nullable=False),
    Column("revoked_at", Float, nullable=True),
)

__all__ = ["completions", "day", "events", "failures", "metadata", "plans", "tokens"]
