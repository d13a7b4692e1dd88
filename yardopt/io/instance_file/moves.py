"""Moves in instance files: one move's mapping read and written, and the moves CSV (a
task list beside the instance file, one move a row) read and written."""

from __future__ import annotations

import csv
import datetime as dt
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from yardopt.errors import ModelError
from yardopt.io.atomic import regular_file
from yardopt.io.cells import csv_text, restored_frame
from yardopt.io.instance_file.fields import build, integer, mapping, number, text, written
from yardopt.model import Move, Place, clock

#: The moves CSV's columns (besides ``meta.<name>`` ones), in the order it is written.
MOVE_COLUMNS = (
    "id",
    "container",
    "from",
    "to",
    "size_ft",
    "weight",
    "release",
    "due",
    "truck",
    "cranes",
    "not_before",
)

#: Moves CSV columns ``meta.<name>`` hold the move's own fields (``Move.metadata``).
META = "meta."

#: Move fields holding a time (seconds, or a clock time against the instance's start).
TIME_FIELDS = ("release", "due", "not_before")


# ------------------------------------------------------------------ reading


def parse_move(raw: Mapping[str, Any], path: str, start: dt.datetime | None = None) -> Move:
    """A move from its mapping (the fields of an instance file's ``moves`` entry);
    errors name ``path``; clock times are read against ``start``."""
    m = mapping(
        raw,
        path,
        ("id", "container", "from", "to"),
        ("size_ft", "weight", "release", "due", "truck", "cranes", "not_before", "metadata"),
    )
    options = _move_options(m, path, start)
    return build(
        path,
        Move,
        id=text(m["id"], f"{path}.id"),
        container=text(m["container"], f"{path}.container"),
        origin=_place(m["from"], f"{path}.from"),
        destination=_place(m["to"], f"{path}.to"),
        **options,
    )


def _move_options(m: dict[str, Any], p: str, start: dt.datetime | None) -> dict[str, Any]:
    """The optional fields a move's mapping gives, as :class:`Move` takes them."""
    options: dict[str, Any] = {}
    if m.get("size_ft") is not None:
        options["size_ft"] = integer(m["size_ft"], f"{p}.size_ft")
    if m.get("weight") is not None:
        options["weight"] = number(m["weight"], f"{p}.weight")
    for key in TIME_FIELDS:
        if m.get(key) is not None:
            options[key] = clock.seconds(m[key], f"{p}.{key}", start)
    if m.get("truck") is not None:
        options["truck"] = text(m["truck"], f"{p}.truck")
    if m.get("metadata") is not None:
        meta = m["metadata"]
        if not isinstance(meta, Mapping):
            raise ModelError(f"{p}.metadata", "must be a mapping of field: text")
        options["metadata"] = tuple(
            (str(k), "" if v is None else text(v, f"{p}.metadata.{k}")) for k, v in meta.items()
        )
    if m.get("cranes") is not None:
        cranes = m["cranes"]
        if isinstance(cranes, str):  # "RMG1 RMG2", as a CSV cell holds it
            cranes = cranes.split()
        if not isinstance(cranes, list) or not cranes:
            raise ModelError(f"{p}.cranes", "must be a list of crane ids")
        options["cranes"] = tuple(text(c, f"{p}.cranes") for c in cranes)
    return options


def _place(value: Any, path: str) -> Place:
    try:
        if isinstance(value, str):
            return Place.parse(value)
        if isinstance(value, Mapping):
            return Place.from_mapping(dict(value))
    except ModelError as err:
        raise err.within(path) from None
    raise ModelError(path, f"must be a place like 'flatcar W07 slot A', got {value!r}")


def inside(base: Path, relative: Path) -> Path:
    """The moves file, which must lie in the instance's folder or below it: an instance
    file from elsewhere must not make yardopt read (and quote in its errors) any file
    the user can read, such as ``/proc/self/environ`` or ``../../secrets``."""
    path = base / relative
    if not path.resolve().is_relative_to(base.resolve()):
        raise ModelError(
            "moves_csv",
            "must name a file in the instance's folder or below it (copy the CSV there)",
        )
    return path


def _whole_rows(path: Path) -> None:
    """Every row as long as the header: a file cut mid-row (a copy interrupted) would
    otherwise load with the last move's cells missing, defaulted without a word."""
    with path.open(newline="", encoding="utf-8") as handle:
        rows = csv.reader(handle)
        header = next(rows, None)
        for line, row in enumerate(rows, start=2):
            if row and header is not None and len(row) != len(header):
                raise ModelError(
                    f"row {line}",
                    f"has {len(row)} cells, the header {len(header)} (a line cut short?)",
                    str(path),
                )


def read_moves_csv(path: Path, start: dt.datetime | None = None) -> list[Move]:
    """The moves of a moves CSV; errors name the file and the row."""
    frame = _moves_frame(path)
    moves = []
    for row_no, row in enumerate(frame.to_dict("records")):
        raw = _row_fields(row, row_no, path)
        try:
            moves.append(parse_move(raw, f"row {row_no + 2}", start))
        except ModelError as err:
            raise err.in_file(str(path)) from None
    return moves


def _moves_frame(path: Path) -> pd.DataFrame:
    """The CSV's cells as texts, its columns checked."""
    if path.exists():
        regular_file(path, "moves_csv")
    try:
        _whole_rows(path)
        frame = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
        frame = restored_frame(frame)  # the apostrophe the writer put before a formula
    except FileNotFoundError:
        raise ModelError("moves_csv", f"file {path} does not exist") from None
    except pd.errors.EmptyDataError:
        raise ModelError("", "is empty (a header row and one move a row)", str(path)) from None
    except (pd.errors.ParserError, UnicodeDecodeError, csv.Error) as err:
        raise ModelError("", f"not a readable CSV file: {err}".splitlines()[0], str(path)) from None
    unknown = [c for c in frame.columns if c not in MOVE_COLUMNS and not c.startswith(META)]
    if unknown:
        raise ModelError(
            unknown[0],
            f"unknown column (allowed: {', '.join(MOVE_COLUMNS)}, and {META}<name> for your "
            "own fields)",
            str(path),
        )
    return frame


def _row_fields(row: dict[str, str], row_no: int, path: Path) -> dict[str, Any]:
    """One row as a move's mapping: empty cells left out, numbers read, ``meta.``
    columns gathered into ``metadata``."""
    raw: dict[str, Any] = {}
    meta = {k[len(META) :]: v.strip() for k, v in row.items() if k.startswith(META)}
    if meta:
        raw["metadata"] = meta
    for key, cell in row.items():
        cell = cell.strip()
        if not cell or key.startswith(META):
            continue
        if key in ("size_ft", "weight"):
            try:
                raw[key] = float(cell)
            except ValueError:
                raise ModelError(
                    f"row {row_no + 2}.{key}", f"must be a number, got {cell!r}", str(path)
                ) from None
        else:
            raw[key] = cell
    return raw


# ------------------------------------------------------------------ writing


def move_to_dict(move: Move) -> dict[str, Any]:
    """A move's fields as an instance file writes them (places as text)."""
    row: dict[str, Any] = {
        "id": move.id,
        "container": move.container,
        "from": move.origin.label,
        "to": move.destination.label,
        "size_ft": move.size_ft,
        "weight": written(move.weight),
    }
    for key in TIME_FIELDS:
        if getattr(move, key) is not None:
            row[key] = written(getattr(move, key))
    if move.truck is not None:
        row["truck"] = move.truck
    if move.cranes:
        row["cranes"] = " ".join(move.cranes)
    if move.metadata:
        row["metadata"] = dict(move.metadata)
    return row


def moves_csv_text(moves: Iterable[Move]) -> str:
    """The moves CSV of ``moves``: the columns of :data:`MOVE_COLUMNS`, then a
    ``meta.<name>`` column for each of the moves' own fields, in order of appearance."""
    rows = []
    for move in moves:
        row = move_to_dict(move)
        row.update({f"{META}{k}": v for k, v in row.pop("metadata", {}).items()})
        rows.append(row)
    extra = list(dict.fromkeys(k for row in rows for k in row if k.startswith(META)))
    frame = pd.DataFrame(rows, columns=[*MOVE_COLUMNS, *extra])
    # ids and fields from a terminal's export may begin like a formula: inert for a
    # spreadsheet, read back as they were (yardopt.io.cells)
    return csv_text(frame)
