"""Engines and migrations: one schema on SQLite (embedded, the default) and PostgreSQL
(what a terminal runs).

:func:`connect` opens the database a ``--db`` URL names and brings its schema to the
newest migration (Alembic, run in-process on the engine's own connection), so a
database made by an older yardopt is upgraded on start and a new one is created.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from alembic import command
from alembic.config import Config
from sqlalchemy import Engine, create_engine, event
from sqlalchemy.engine import make_url
from sqlalchemy.exc import ArgumentError, OperationalError

from yardopt.errors import InvalidArgument

MIGRATIONS = Path(__file__).resolve().parent / "migrations"
#: The URL schemes the service is tested on; ``postgresql://`` means psycopg 3.
SCHEMES = {"sqlite": "sqlite", "postgresql": "postgresql+psycopg",
           "postgresql+psycopg": "postgresql+psycopg"}  # fmt: skip


def engine_for(url: str) -> Engine:
    """An engine for ``url`` (``sqlite:///day.db``, ``postgresql://user@host/db``).

    SQLite runs in WAL mode with a busy timeout, so the background re-planner's commit
    and the API's reads do not block each other, and with foreign keys on; every
    connection is checked before use (a PostgreSQL restart leaves dead ones).

    Raises
    ------
    InvalidArgument
        A URL that is not a database URL, or of a database the service does not run on.
    """
    try:
        parsed = make_url(url)
    except ArgumentError:
        raise InvalidArgument(f"--db: {url!r} is not a database URL (sqlite:///day.db, "
                              "postgresql://user@host/db)") from None  # fmt: skip
    scheme = SCHEMES.get(parsed.drivername)
    if scheme is None:
        raise InvalidArgument(f"--db: {parsed.drivername} databases are not supported "
                              "(sqlite or postgresql)")  # fmt: skip
    parsed = parsed.set(drivername=scheme)
    if scheme == "sqlite":
        if parsed.database in (None, "", ":memory:"):
            raise InvalidArgument("--db: an SQLite database must be a file (sqlite:///day.db): "
                                  "in memory, the day would be lost on a restart")  # fmt: skip
        engine = create_engine(parsed, connect_args={"check_same_thread": False, "timeout": 30})
        event.listen(engine, "connect", _sqlite_pragmas)
        return engine
    return create_engine(parsed, pool_pre_ping=True)


def _sqlite_pragmas(connection: Any, _record: Any) -> None:
    cursor = connection.cursor()
    cursor.execute("PRAGMA journal_mode=WAL")
    cursor.execute("PRAGMA synchronous=FULL")  # a committed plan survives a power cut
    cursor.execute("PRAGMA foreign_keys=ON")
    cursor.close()


def migrate(engine: Engine) -> None:
    """Bring the database's schema to the newest migration (creating it if empty)."""
    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS))
    with engine.begin() as connection:
        config.attributes["connection"] = connection
        command.upgrade(config, "head")


def connect(url: str) -> Engine:
    """The engine for ``url``, its schema migrated to the newest.

    Raises
    ------
    InvalidArgument
        The database cannot be opened (no server there, a wrong password, a folder
        that does not exist), naming ``--db`` and what the driver said.
    """
    engine = engine_for(url)
    try:
        migrate(engine)
    except OperationalError as err:
        engine.dispose()
        shown = engine.url.render_as_string(hide_password=True)
        said = str(err.orig or err).strip().splitlines()[0][:300]
        raise InvalidArgument(f"--db: cannot open {shown}: {said}") from None
    return engine


__all__ = ["MIGRATIONS", "connect", "engine_for", "migrate"]
