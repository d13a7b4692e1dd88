"""Hypothesis over events files: random and mutated CSV rows and JSON documents (kinds,
times, ids, nesting) read as events or refused with one line, never another exception;
the CSV rows read column by column and those read one by one give the same events."""

from __future__ import annotations

import csv
import io
import json
import math
import tempfile
from pathlib import Path
from unittest import mock

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from yardopt.day import events as module
from yardopt.day.events import FIELDS, KINDS, Event, read_events
from yardopt.errors import YardoptError

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])

CELLS = st.one_of(
    st.sampled_from(["", " ", "0", "10", "600.5", "-5", "1e12", "1e9", "nan", "inf", "-0",
                     "06:20", "25:99", "2026-05-04T07:30", "1_000", "0x10", "9" * 401,
                     "RMG1", "G0001", "TR01", "TRK00001", " G1 ", "lane L1 x 200",
                     "block B1 bay 5 row 1 tier 3", "ABCU1234560", "=1+1", '"', "\x00"]),
    st.sampled_from(list(KINDS)),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**20), max_value=10**20).map(str),
    st.text(max_size=12),
)  # fmt: skip
COLUMNS = st.lists(
    st.one_of(st.sampled_from(FIELDS), st.sampled_from(["colour", "", " time"])),
    min_size=1,
    max_size=8,
)


def _write(text: str | bytes, suffix: str) -> Path:
    folder = Path(tempfile.mkdtemp())
    path = folder / f"events{suffix}"
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return path


def _outcome(path: Path) -> tuple[Event, ...] | str:
    """The events read, or the one-line error; anything else fails the test."""
    try:
        events = read_events(path)
    except YardoptError as err:
        message = str(err)
        assert "\n" not in message and len(message) < 2000, message
        return message
    assert all(isinstance(e, Event) for e in events)
    return events


def _one_by_one(path: Path) -> tuple[Event, ...] | str:
    """As :func:`_outcome`, every row read on its own (no column-wise reading)."""
    with mock.patch.object(module, "quick_rows", lambda names, records: [None] * len(records)):
        return _outcome(path)


def _same(a: tuple[Event, ...] | str, b: tuple[Event, ...] | str) -> None:
    assert type(a) is type(b), (a, b)
    if isinstance(a, str):
        assert a == b
        return
    assert isinstance(b, tuple)
    assert a == b
    assert [e.source for e in a] == [e.source for e in b]
    # the same fields, of the same types (10 and 10.0 compare equal)
    assert [[type(getattr(e, f)) for f in ("time", "at", "until", "extra")] for e in a] == [
        [type(getattr(e, f)) for f in ("time", "at", "until", "extra")] for e in b
    ]


def _csv(columns: list[str], rows: list[list[str]]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer)
    writer.writerow(columns)
    writer.writerows(rows)
    return buffer.getvalue()


@SETTINGS
@given(columns=COLUMNS, data=st.data())
def test_random_csv_rows_read_or_refused_in_one_line_alike_both_ways(columns, data):
    rows = data.draw(
        st.lists(st.lists(CELLS, min_size=len(columns), max_size=len(columns)), max_size=12)
    )
    path = _write(_csv(columns, rows), ".csv")
    _same(_outcome(path), _one_by_one(path))


PLAIN = st.fixed_dictionaries(
    {"time": st.floats(0, 1e9).map(lambda t: f"{t:g}"), "kind": st.sampled_from(list(KINDS))},
    optional={
        name: st.one_of(st.sampled_from(["RMG1", "G0001", "TR01", "", "  "]), CELLS)
        for name in ("move", "truck", "train", "crane", "at", "until", "extra")
    },
)


@SETTINGS
@given(rows=st.lists(PLAIN, max_size=20))
def test_plausible_csv_events_read_alike_column_wise_and_one_by_one(rows):
    columns = ["time", "kind", "move", "truck", "train", "crane", "at", "until", "extra"]
    path = _write(_csv(columns, [[r.get(c, "") for c in columns] for r in rows]), ".csv")
    _same(_outcome(path), _one_by_one(path))


@SETTINGS
@given(
    rows=st.lists(PLAIN, min_size=1, max_size=6),
    cuts=st.lists(st.tuples(st.integers(0, 10_000), st.binary(max_size=3)), max_size=4),
)
def test_mutated_csv_files_read_or_refused_in_one_line(rows, cuts):
    columns = ["time", "kind", "move", "truck", "train", "crane", "at", "until", "extra"]
    text = bytearray(_csv(columns, [[r.get(c, "") for c in columns] for r in rows]).encode())
    for at, insert in cuts:
        at %= len(text) + 1
        text[at : at + 1] = insert
    path = _write(bytes(text), ".csv")
    _same(_outcome(path), _one_by_one(path))


JSON_VALUES = st.recursive(
    st.one_of(
        st.none(),
        st.booleans(),
        st.integers(min_value=-(10**500), max_value=10**500),
        st.floats(allow_nan=False, allow_infinity=False),
        st.sampled_from(list(KINDS)),
        st.sampled_from(["RMG1", "G0001", "TR01", "06:20", "1e12", ""]),
        st.text(max_size=8),
    ),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner),
    max_leaves=12,
)
JSON_EVENT = st.dictionaries(st.sampled_from([*FIELDS, "colour"]), JSON_VALUES, max_size=6)


@SETTINGS
@given(document=st.one_of(st.lists(st.one_of(JSON_EVENT, JSON_VALUES), max_size=8), JSON_VALUES))
def test_random_json_documents_read_or_refused_in_one_line(document):
    _outcome(_write(json.dumps(document), ".json"))


@SETTINGS
@given(depth=st.integers(1, 5000), inner=st.sampled_from(["[]", "{}", '"x"', "1"]))
def test_json_nested_at_any_depth_is_read_or_refused_in_one_line(depth, inner):
    nested = "[" * depth + inner + "]" * depth
    for text in (nested, f'[{{"time": 1, "kind": "cancel", "move": {nested}}}]'):
        _outcome(_write(text, ".json"))


@SETTINGS
@given(text=st.text(max_size=200))
def test_any_text_as_json_or_csv_is_read_or_refused_in_one_line(text):
    for suffix in (".json", ".csv"):
        _outcome(_write(text, suffix))


def test_a_column_wise_row_is_the_event_one_by_one():
    path = _write("time,kind,crane,at,until\n10,crane_down,RMG1,20,30\n", ".csv")
    with mock.patch.object(module, "_event", side_effect=AssertionError("read one by one")):
        (quick,) = _outcome(path)
    (slow,) = _one_by_one(path)
    assert quick == slow and quick.source == slow.source and not math.isnan(quick.time)
    assert quick == Event(10, "crane_down", crane="RMG1", at=20, until=30)
