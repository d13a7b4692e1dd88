"""Bring a terminal operating system's export into yardopt: a mapping file says which
column is which field, how its place codes read and how its times are written.

A TOS (Navis N4, Tideworks, CARGOTEC's and the rail terminals' own) exports the day's
work orders as CSV with its own column names (``CNTR_NO``, ``FROM_POS``), its own
place codes (``B1-03-02-1`` for block B1, bay 3, row 2, tier 1) and local date-times.
:func:`import_instance` reads such an export with a :class:`Mapping` (a small YAML
file, see ``instances/tos/mapping.yaml``) onto a terminal file (an instance file
without moves: the layout, the cranes, the trains and the day's ``start``), and gives
an ordinary :class:`~yardopt.model.Instance`. The export's other columns are kept as
each move's :attr:`~yardopt.model.Move.metadata` and come back as schedule columns.

Every error names the export's file, its row (the header is row 1) and column.
"""

from __future__ import annotations

import csv
import datetime as dt
import re
from collections.abc import Mapping as MappingABC
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from yardopt.errors import ModelError
from yardopt.io.atomic import regular_file
from yardopt.io.instance_file import (
    MOVE_COLUMNS,
    TIME_FIELDS,
    load_document,
    move_to_dict,
    parse_instance,
    parse_move,
)
from yardopt.model import Instance, Move, clock

#: Fields a mapping's ``columns`` may name (a moves CSV's columns), and those it must.
FIELDS = MOVE_COLUMNS
REQUIRED = ("id", "container", "from", "to")
#: Weight units the export may use, in tonnes.
WEIGHT_UNITS = {"t": 1.0, "kg": 0.001, "lb": 0.00045359237}
#: Largest export read (rows): a day of a large terminal is a few thousand.
MAX_ROWS = 1_000_000


@dataclass(frozen=True)
class PlaceRule:
    """A place code pattern (named groups) and the yardopt place text it becomes."""

    match: re.Pattern[str]
    place: str


@dataclass(frozen=True)
class Mapping:
    """How one TOS's export reads: see the module docstring and
    ``instances/tos/mapping.yaml``.

    Attributes
    ----------
    columns
        yardopt field -> the export's column.
    places
        Place code rules, tried in order; a code no rule matches is taken as yardopt
        place text (``block B1 bay 3 row 2 tier 1``).
    time_format
        A :func:`datetime.datetime.strptime` format for the export's date-times
        (``None``: ISO 8601, times of day or seconds, as instance files take them).
    weight_unit
        ``t``, ``kg`` or ``lb``.
    keep
        The columns kept as move metadata (``None``: every column not mapped).
    delimiter
        The CSV's separator (``None``: guessed from the header among ``,;`` and tab).
    """

    columns: MappingABC[str, str]
    places: tuple[PlaceRule, ...] = ()
    time_format: str | None = None
    weight_unit: str = "t"
    keep: tuple[str, ...] | None = None
    delimiter: str | None = None
    source: str = "mapping"


def read_mapping(path: str | Path) -> Mapping:
    """A mapping file (YAML); errors name the file and the field."""
    path = regular_file(path)
    data = load_document(path)
    return parse_mapping(data, str(path))


def parse_mapping(data: Any, source: str = "mapping") -> Mapping:
    """A :class:`Mapping` from its parsed YAML/JSON mapping."""
    if not isinstance(data, MappingABC):
        raise ModelError("", "must be a mapping with columns: ...", source)
    allowed = {"columns", "places", "time_format", "weight_unit", "keep", "delimiter"}
    for key in data:
        if key not in allowed:
            raise ModelError(
                str(key), f"unknown field (allowed: {', '.join(sorted(allowed))})", source
            )
    columns = data.get("columns")
    if not isinstance(columns, MappingABC):
        raise ModelError("columns", "is required: yardopt field -> the export's column", source)
    for key, column in columns.items():
        if key not in FIELDS:
            raise ModelError(
                f"columns.{key}", f"not a move field (one of {', '.join(FIELDS)})", source
            )
        if not isinstance(column, str) or not column.strip():
            raise ModelError(f"columns.{key}", f"must name a column, got {column!r}", source)
    for key in REQUIRED:
        if key not in columns:
            raise ModelError(f"columns.{key}", "is required", source)
    rules = []
    raw_places = data.get("places") or []
    if not isinstance(raw_places, list):
        raise ModelError("places", "must be a list of {match, place}", source)
    for i, rule in enumerate(raw_places):
        where = f"places[{i}]"
        if not isinstance(rule, MappingABC) or set(rule) != {"match", "place"}:
            raise ModelError(where, "must be {match: <regular expression>, place: <text>}", source)
        try:
            pattern = re.compile(str(rule["match"]))
        except re.error as err:
            raise ModelError(f"{where}.match", f"not a regular expression: {err}", source) from None
        names = set(pattern.groupindex)
        wanted = set(re.findall(r"{(\w+)}", str(rule["place"])))
        if wanted - names:
            missing = sorted(wanted - names)[0]
            raise ModelError(
                f"{where}.place", f"uses {{{missing}}}, which match does not name", source
            )
        rules.append(PlaceRule(pattern, str(rule["place"])))
    unit = str(data.get("weight_unit", "t"))
    if unit not in WEIGHT_UNITS:
        raise ModelError(
            "weight_unit", f"must be one of {', '.join(WEIGHT_UNITS)}, got {unit!r}", source
        )
    keep = data.get("keep")
    if keep is not None:
        if not isinstance(keep, list) or not all(isinstance(k, str) for k in keep):
            raise ModelError("keep", "must be a list of column names", source)
        keep = tuple(keep)
    time_format = data.get("time_format")
    if time_format is not None and not isinstance(time_format, str):
        raise ModelError("time_format", "must be a strptime format such as %d.%m.%Y %H:%M", source)
    delimiter = data.get("delimiter")
    if delimiter is not None and (not isinstance(delimiter, str) or len(delimiter) != 1):
        raise ModelError("delimiter", f"must be one character, got {delimiter!r}", source)
    return Mapping(dict(columns), tuple(rules), time_format, unit, keep, delimiter, source)


def _place(code: str, mapping: Mapping) -> tuple[str, bool]:
    """The place text of a code, and whether a rule matched it (else the code itself,
    read as place text)."""
    for rule in mapping.places:
        found = rule.match.match(code)
        if found:
            groups = {
                k: (str(int(v)) if v is not None and v.isdigit() else (v or ""))
                for k, v in found.groupdict().items()
            }
            return rule.place.format(**groups), True
    return code, False


def _time(text: str, mapping: Mapping, start: dt.datetime | None, field: str) -> float:
    if mapping.time_format is None:
        return clock.seconds(text, field, start)
    try:
        moment = dt.datetime.strptime(text, mapping.time_format)
    except ValueError:
        try:  # seconds are still seconds
            return float(text)
        except ValueError:
            pass
        raise ModelError(
            field, f"{text!r} does not match time_format {mapping.time_format!r}"
        ) from None
    return clock.seconds(moment, field, start)


def _rows(path: Path, mapping: Mapping) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The header, and each non-blank row with its number in the file (header: 1)."""
    try:
        text = path.read_text(encoding="utf-8-sig")  # Excel writes a byte-order mark
    except UnicodeDecodeError as err:
        raise ModelError(
            "", f"not UTF-8 text (save the export as UTF-8): {err}".splitlines()[0], str(path)
        ) from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise ModelError("", "is empty (a header row and one work order a row)", str(path))
    delimiter = mapping.delimiter or max(",;\t", key=lambda d: lines[0].count(d))
    reader = csv.reader(lines, delimiter=delimiter)
    try:
        header = [h.strip() for h in next(reader)]
        rows: list[tuple[int, list[str]]] = []
        for number, row in enumerate(reader, start=2):
            if not any(cell.strip() for cell in row):
                continue
            if len(row) != len(header):
                raise ModelError(
                    f"row {number}", f"has {len(row)} cells, the header {len(header)}", str(path)
                )
            if len(rows) >= MAX_ROWS:
                raise ModelError("", f"more than {MAX_ROWS:,} rows", str(path))
            rows.append((number, [cell.strip() for cell in row]))
    except csv.Error as err:
        raise ModelError("", f"not a readable CSV file: {err}", str(path)) from None
    if len(set(header)) != len(header):
        twice = next(h for h in header if header.count(h) > 1)
        raise ModelError(twice, "column appears twice in the header", str(path))
    return header, rows


def import_moves(
    path: str | Path, mapping: Mapping, start: dt.datetime | None = None
) -> tuple[Move, ...]:
    """The export's work orders as moves (times against ``start``).

    Raises
    ------
    ModelError
        Naming the export, the row and the column (a mapped column missing from the
        header names the mapping's field).
    """
    return tuple(move for _, move in _numbered_moves(regular_file(path), mapping, start))


def _columns_of(mapping: Mapping) -> dict[str, str]:
    """yardopt's field names (the file's and the model's) -> the export's column."""
    names = dict(mapping.columns)
    names.update(origin=mapping.columns["from"], destination=mapping.columns["to"])
    return names


def _in_export(field: str, number: int, names: dict[str, str]) -> str:
    """A move's error field (``row 5.origin.slot``, ``container``) as the export's
    row and column (``row 5.FROM_POS``)."""
    row = f"row {number}"
    rest = field[len(row) + 1 :] if field.startswith(row + ".") else field
    if rest == row:
        rest = ""
    column = names.get(rest.split(".")[0])
    if column is not None:
        return f"{row}.{column}"
    return f"{row}.{rest}" if rest else row


def _numbered_moves(
    path: Path, mapping: Mapping, start: dt.datetime | None
) -> list[tuple[int, Move]]:
    header, rows = _rows(path, mapping)
    for key, column in mapping.columns.items():
        if column not in header:
            raise ModelError(
                f"columns.{key}",
                f"column {column!r} is not in {path.name}'s header",
                mapping.source,
            )
    mapped = set(mapping.columns.values())
    keep = [h for h in header if h not in mapped] if mapping.keep is None else list(mapping.keep)
    for column in keep:
        if column not in header:
            raise ModelError(
                "keep", f"column {column!r} is not in {path.name}'s header", mapping.source
            )
    index = {h: i for i, h in enumerate(header)}
    names = _columns_of(mapping)
    scale = WEIGHT_UNITS[mapping.weight_unit]
    moves = []
    for number, row in rows:
        raw: dict[str, Any] = {}
        unmatched: set[str] = set()  # columns whose place code no rule matched
        try:
            for key, column in mapping.columns.items():
                cell = row[index[column]]
                if not cell:
                    continue
                where = f"row {number}.{column}"
                if key in ("from", "to"):
                    raw[key], matched = _place(cell, mapping)
                    if not matched and mapping.places:
                        unmatched.add(column)
                elif key in TIME_FIELDS:
                    raw[key] = _time(cell, mapping, start, where)
                elif key in ("size_ft", "weight"):
                    try:
                        value = float(cell.replace(",", ".") if cell.count(",") == 1 else cell)
                    except ValueError:
                        raise ModelError(where, f"must be a number, got {cell!r}") from None
                    raw[key] = value * scale if key == "weight" else value
                else:
                    raw[key] = cell
            raw["metadata"] = {c: row[index[c]] for c in keep}
            moves.append((number, parse_move(raw, f"row {number}")))
        except ModelError as err:
            field = _in_export(err.field, number, names)
            problem = err.problem
            if field.split(".", 1)[-1] in unmatched:
                problem += " (and no rule of the mapping's places matches it)"
            raise ModelError(field, problem, str(path)) from None
    if not moves:
        raise ModelError("", "has a header but no work orders", str(path))
    return moves


def import_instance(
    export: str | Path,
    mapping: Mapping | str | Path,
    terminal: str | Path,
    *,
    name: str | None = None,
) -> Instance:
    """An instance: the terminal file's layout, cranes, trains and start, with the
    export's work orders as its moves.

    Parameters
    ----------
    export
        The TOS's CSV export.
    mapping
        A :class:`Mapping` or the path of its YAML file.
    terminal
        An instance file (YAML or JSON) whose moves, if any, are replaced.
    name
        The instance's name (default: the export's file name).
    """
    if not isinstance(mapping, Mapping):
        mapping = read_mapping(mapping)
    terminal = regular_file(terminal)
    data = load_document(terminal)
    if not isinstance(data, MappingABC):
        raise ModelError("", "must be an instance file (terminal, cranes, ...)", str(terminal))
    data = {k: v for k, v in data.items() if k not in ("moves", "moves_csv")}
    try:
        start = clock.start_of(data)
    except ModelError as err:
        raise err.in_file(str(terminal)) from None
    numbered = _numbered_moves(regular_file(export), mapping, start)
    data["name"] = name or Path(export).stem
    data["moves"] = [move_to_dict(m) for _, m in numbered]
    try:
        return parse_instance(data, base=terminal.parent)
    except ModelError as err:
        # moves[i] is the export's i-th work order; anything else is the terminal file's
        found = re.match(r"moves\[(\d+)\]\.?(.*)", err.field)
        if found is None:
            raise (err if err.source else err.in_file(str(terminal))) from None
        number = numbered[int(found[1])][0]
        field = _in_export(found[2], number, _columns_of(mapping))
        raise ModelError(field, err.problem, str(export)) from None
