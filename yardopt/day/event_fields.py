"""What each kind of event takes, and an events table's columns checked whole.

:mod:`yardopt.day.events` builds and applies events; the fields each kind takes and
needs are here, with :func:`quick_rows`, which checks a CSV file's rows column by
column (reading 100,000 events one by one took seconds of a re-plan's second): a row
it finds plainly valid is an event's fields, any other is read one by one, so the
errors are named by one reader only.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from yardopt.io.instance_file import MOVE_COLUMNS
from yardopt.model import MAX_TIME

#: Event kinds and the fields each needs (besides ``time`` and ``kind``).
KINDS: dict[str, tuple[str, ...]] = {
    "truck_arrival": (),
    "cancel": ("move",),
    "train_arrival": ("train", "at"),
    "train_departure": ("train", "at"),
    "new_move": ("move", "container", "from", "to"),
    "crane_down": ("crane", "until"),
    "crane_up": ("crane",),
    "move_delay": ("move", "extra"),
}
#: The fields of a new move (as the moves of an instance file's CSV, but its id: ``move``).
MOVE_FIELDS = tuple(c for c in MOVE_COLUMNS if c != "id")
#: The fields each kind takes besides ``time`` and ``kind`` (a field it does not take is
#: refused: a ``cancel`` with an ``extra`` is a row meant as something else).
TAKES: dict[str, tuple[str, ...]] = {
    "truck_arrival": ("move", "truck", "at"),
    "cancel": ("move",),
    "train_arrival": ("train", "at"),
    "train_departure": ("train", "at"),
    "new_move": ("move", *MOVE_FIELDS),
    "crane_down": ("crane", "at", "until"),
    "crane_up": ("crane",),
    "move_delay": ("move", "extra"),
}
TAKEN = {kind: frozenset(("time", "kind", *fields)) for kind, fields in TAKES.items()}
#: Every column an events file may have.
FIELDS = (
    "time", "kind", "move", "truck", "train", "crane", "at", "until", "extra",
    *(c for c in MOVE_FIELDS if c != "truck"),
)  # fmt: skip
FIELD_SET = frozenset(FIELDS)
#: The fields holding times (seconds, or a clock time when the instance has a start).
TIMES = frozenset(("time", "at", "until", "release", "due", "not_before"))
#: The fields holding numbers: the times and these.
NUMBERS = frozenset(("extra", "size_ft", "weight", *TIMES))
#: The ids an event names (texts).
IDS = frozenset(("move", "truck", "train", "crane"))

#: A bit per field, for the fields a row gives (:func:`quick_rows`).
_BIT = {name: 1 << i for i, name in enumerate(FIELDS)}
#: Per kind but ``new_move`` (whose move the model checks), the bits of the fields it
#: takes and of those it needs.
_QUICK_KINDS = {
    kind: (
        sum(_BIT[f] for f in ("time", "kind", *TAKES[kind])),
        sum(_BIT[f] for f in ("time", "kind", *KINDS[kind])),
    )
    for kind in KINDS
    if kind != "new_move"
}
_QUICK_NUMBERS = ("time", "at", "until", "extra")


def quick_rows(
    names: list[str], records: list[tuple[int, list[str]]]
) -> list[dict[str, Any] | None]:
    """Per row, the fields of its event when the row is plainly valid (a kind but
    ``new_move``, the fields it takes and needs, times in seconds in range, an outage
    that ends after it begins), checked column by column; ``None`` for a row to read
    one by one (a clock time, a new move, an error to name).

    The rules are those of :class:`yardopt.day.events.Event`'s own checks, on whole
    columns (``tests/test_fuzz_events.py`` checks both ways read every file alike)."""
    n = len(records)
    if not n or not {"time", "kind"} <= set(names) or not set(names) <= FIELD_SET:
        return [None] * n
    cells = zip(*(cells for _, cells in records), strict=True)
    columns = {
        name: list(map(str.strip, column)) for name, column in zip(names, cells, strict=True)
    }
    given = np.zeros(n, dtype=np.int64)
    for name, column in columns.items():
        given |= np.fromiter(map(bool, column), bool, n).astype(np.int64) * _BIT[name]
    kinds = np.array(columns["kind"], dtype=object)
    fine = np.zeros(n, dtype=bool)
    for kind, (takes, needs) in _QUICK_KINDS.items():
        fine |= (kinds == kind) & (given & ~takes == 0) & (given & needs == needs)
    numbers = {}
    for name in _QUICK_NUMBERS:
        if name in columns:
            values = np.fromiter(map(_seconds_or_nan, columns[name]), float, n)
            has = given & _BIT[name] != 0
            fine &= ~has | ((values >= 0) & (values <= MAX_TIME))  # NaN: one by one
            numbers[name] = values
    one_of = (given & _BIT["move"] != 0) != (given & _BIT["truck"] != 0)
    fine &= (kinds != "truck_arrival") | one_of
    if "until" in numbers:
        begins = numbers["time"]
        if "at" in numbers:
            begins = np.where(given & _BIT["at"] != 0, numbers["at"], begins)
        fine &= (kinds != "crane_down") | (numbers["until"] > begins)
    return _quick_fields(columns, numbers, given, fine)


def _seconds_or_nan(cell: str) -> float:
    """A cell as seconds, or NaN (blank, a clock time, not a number: read one by one)."""
    if not cell:
        return math.nan
    try:
        return float(cell)
    except ValueError:
        return math.nan


def _quick_fields(
    columns: dict[str, list[str]],
    numbers: dict[str, np.ndarray],
    given: np.ndarray,
    fine: np.ndarray,
) -> list[dict[str, Any] | None]:
    """The rows :func:`quick_rows` found plainly valid as their events' fields, built
    a group of rows giving the same fields at a time (a handful of groups)."""
    out: list[dict[str, Any] | None] = [None] * len(fine)
    values: dict[str, Any] = {name: numbers[name] for name in numbers}
    values |= {name: np.array(columns[name], dtype=object) for name in (*IDS, "kind")
               if name in columns}  # fmt: skip
    for pattern in np.unique(given[fine]).tolist():
        rows = np.flatnonzero(fine & (given == pattern))
        names = [name for name in FIELDS if pattern & _BIT[name]]
        picked = [values[name][rows].tolist() for name in names]
        for row, fields in zip(rows.tolist(), zip(*picked, strict=True), strict=True):
            out[row] = dict(zip(names, fields, strict=True))
    return out
