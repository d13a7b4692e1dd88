"""The tests' PostgreSQL server (tests/postgres.py) is a real one, and its databases are
separate: what the service's PostgreSQL tests rely on."""

from __future__ import annotations

import uuid

import pytest
from sqlalchemy import Engine, create_engine, text

from .postgres import postgres_empty_url, postgres_url

# re-exported: pytest finds the fixtures in this module's names, and ruff then reads the
# import as used and the parameters of the same names as no redefinition (F401, F811)
__all__ = ["postgres_empty_url", "postgres_url"]


@pytest.fixture
def engine(postgres_empty_url: str) -> Engine:
    return create_engine(postgres_empty_url)


def test_the_server_is_postgresql(postgres_url: str) -> None:
    assert postgres_url.startswith("postgresql+psycopg://")
    assert postgres_url.endswith("/yardopt_test")
    engine = create_engine(postgres_url)
    try:
        with engine.connect() as connection:
            version = connection.execute(text("select version()")).scalar_one()
            database = connection.execute(text("select current_database()")).scalar_one()
    finally:
        engine.dispose()
    assert "PostgreSQL" in version
    assert database == "yardopt_test"


def test_a_committed_transaction_is_kept(engine: Engine) -> None:
    try:
        with engine.begin() as connection:
            connection.execute(text("create table moves (id integer primary key, place text)"))
            connection.execute(
                text("insert into moves values (:id, :place)"),
                [{"id": 1, "place": "A01"}, {"id": 2, "place": "B17"}],
            )
            # read back inside the same transaction
            inside = connection.execute(text("select place from moves order by id")).all()
        with engine.connect() as connection:
            after = connection.execute(text("select place from moves order by id")).all()
    finally:
        engine.dispose()
    assert [row.place for row in inside] == ["A01", "B17"]
    assert [row.place for row in after] == ["A01", "B17"]


def test_a_rolled_back_transaction_leaves_nothing(engine: Engine) -> None:
    try:
        with engine.begin() as connection:
            connection.execute(text("create table moves (id integer primary key)"))
        with engine.connect() as connection:
            transaction = connection.begin()
            connection.execute(text("insert into moves values (1), (2)"))
            # PostgreSQL's DDL is transactional too: the table goes with the rollback
            connection.execute(text("create table plans (id integer)"))
            assert connection.execute(text("select count(*) from moves")).scalar_one() == 2
            transaction.rollback()
        with engine.connect() as connection:
            count = connection.execute(text("select count(*) from moves")).scalar_one()
            plans = connection.execute(text("select to_regclass('plans')")).scalar_one()
    finally:
        engine.dispose()
    assert count == 0
    assert plans is None


def test_empty_databases_are_separate(postgres_empty_url: str, postgres_url: str) -> None:
    # a second database made the way the fixture makes them, beside this test's
    other = f"yardopt_{uuid.uuid4().hex}"
    admin = create_engine(postgres_url, isolation_level="AUTOCOMMIT")
    with admin.connect() as connection:
        connection.execute(text(f'create database "{other}"'))
    first = create_engine(postgres_empty_url)
    second = create_engine(postgres_url.rsplit("/", 1)[0] + "/" + other)
    try:
        with first.begin() as connection:
            connection.execute(text("create table moves (id integer)"))
            connection.execute(text("insert into moves values (1)"))
        with second.connect() as connection:
            tables = connection.execute(
                text("select count(*) from pg_tables where schemaname = 'public'")
            ).scalar_one()
        with first.connect() as connection:
            moves = connection.execute(text("select count(*) from moves")).scalar_one()
    finally:
        first.dispose()
        second.dispose()
        with admin.connect() as connection:
            connection.execute(text(f'drop database if exists "{other}" with (force)'))
        admin.dispose()
    assert (moves, tables) == (1, 0)
    assert postgres_empty_url != postgres_url
