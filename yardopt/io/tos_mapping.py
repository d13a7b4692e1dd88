"""A TOS export's mapping file: which column is which move field, how its place codes,
numbers and date-times read (:mod:`yardopt.io.tos` reads the export with it).

A mapping comes from a file someone else wrote, so every part of it is data, never
code: a place template is literal text and plain ``{name}`` fields (no format specs,
attributes or indexes, which :meth:`str.format` would evaluate), a place pattern is
matched by RE2 in time linear in the code's length (Python's backtracking ``re`` can
take hours on ``^(a+)+$``), and a number is read in the marks the mapping states.
"""

from __future__ import annotations

import datetime as dt
import math
import re
import string
from collections.abc import Mapping as MappingABC
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import re2

from yardopt.errors import ModelError
from yardopt.io.atomic import regular_file
from yardopt.io.instance_file import MOVE_COLUMNS, load_document

#: Fields a mapping's ``columns`` may name (a moves CSV's columns), and those it must.
FIELDS = MOVE_COLUMNS
REQUIRED = ("id", "container", "from", "to")
#: Weight units the export may use, in tonnes.
WEIGHT_UNITS = {"t": 1.0, "kg": 0.001, "lb": 0.00045359237}
#: Decimal marks a mapping may state, and thousands marks (``""``: none).
DECIMAL_MARKS = (".", ",")
THOUSANDS_MARKS = ("", ",", ".", " ", "'", "\u00a0", "\u202f")
#: Longest place pattern and template (characters): a rule is a line, not a program.
MAX_RULE = 1000
#: strptime's directives (Python 3.11); any other ``%x`` is a mistake in the mapping,
#: not a cell that fails to match.
TIME_DIRECTIVES = frozenset("aAbBcdfGHIjmMpSuUVwWxXyYzZ%")
#: The mapping's keys.
KEYS = (
    "columns",
    "places",
    "time_format",
    "weight_unit",
    "decimal",
    "thousands",
    "keep",
    "delimiter",
)


@dataclass(frozen=True)
class PlaceRule:
    """A place code pattern (named groups) and the yardopt place text it becomes.

    Attributes
    ----------
    match
        The pattern, compiled by RE2 (linear-time matching).
    place
        The template as the mapping writes it.
    parts
        The template read: each piece of literal text and the group that follows it
        (``None`` after the last piece).
    """

    match: re2._Regexp[str]
    place: str
    parts: tuple[tuple[str, str | None], ...]

    def apply(self, code: str) -> str | None:
        """The place text of ``code``, or ``None`` when the pattern does not match it.
        Digits-only group values lose their leading zeros (``03`` is bay 3)."""
        found = self.match.match(code)
        if found is None:
            return None
        groups = found.groupdict()
        out = []
        for literal, name in self.parts:
            out.append(literal)
            if name is not None:
                value = groups.get(name) or ""
                # as text, not int(): int() refuses 5,000 digits and reads "²" as a digit
                out.append(value.lstrip("0") or "0" if _ASCII_DIGITS.fullmatch(value) else value)
        return "".join(out)


_ASCII_DIGITS = re.compile(r"[0-9]+")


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
    decimal
        The numbers' decimal mark (``None``: ``.`` or ``,``).
    thousands
        The numbers' thousands mark (``""``: none; ``None``: not stated, none, and
        with no decimal mark stated either a number that reads two ways, such as
        ``13,200``, is refused).
    names
        A kept column -> the name of its move field, where the mapping renames it.
    """

    columns: MappingABC[str, str]
    places: tuple[PlaceRule, ...] = ()
    time_format: str | None = None
    weight_unit: str = "t"
    keep: tuple[str, ...] | None = None
    delimiter: str | None = None
    source: str = "mapping"
    decimal: str | None = None
    thousands: str | None = None
    names: MappingABC[str, str] = field(default_factory=dict)


def read_mapping(path: str | Path) -> Mapping:
    """A mapping file (YAML); errors name the file and the field."""
    path = regular_file(path)
    data = load_document(path)
    return parse_mapping(data, str(path))


def parse_mapping(data: Any, source: str = "mapping") -> Mapping:
    """A :class:`Mapping` from its parsed YAML/JSON mapping."""
    if not isinstance(data, MappingABC):
        raise ModelError("", "must be a mapping with columns: ...", source)
    for key in data:
        if key not in KEYS:
            raise ModelError(
                str(key), f"unknown field (allowed: {', '.join(sorted(KEYS))})", source
            )
    try:
        columns = _columns(data.get("columns"))
        rules = _rules(data.get("places"))
        unit = str(data.get("weight_unit", "t"))
        if unit not in WEIGHT_UNITS:
            raise ModelError(
                "weight_unit", f"must be one of {', '.join(WEIGHT_UNITS)}, got {unit!r}"
            )
        keep, names = _keep(data.get("keep"))
        time_format = _time_format(data.get("time_format"))
        delimiter = data.get("delimiter")
        if delimiter is not None and (not isinstance(delimiter, str) or len(delimiter) != 1):
            raise ModelError("delimiter", f"must be one character, got {delimiter!r}")
        if delimiter is not None and (
            delimiter == '"' or (delimiter != "\t" and not delimiter.isprintable())
        ):
            # the quote and line breaks are the CSV's own marks
            raise ModelError(
                "delimiter", f"must be a tab or a printable character but '\"', got {delimiter!r}"
            )
        decimal, thousands = _marks(data.get("decimal"), data.get("thousands"))
    except ModelError as err:
        raise err.in_file(source) from None
    return Mapping(
        columns, rules, time_format, unit, keep, delimiter, source, decimal, thousands, names
    )


def _columns(columns: Any) -> dict[str, str]:
    if not isinstance(columns, MappingABC):
        raise ModelError("columns", "is required: yardopt field -> the export's column")
    for key, column in columns.items():
        if key not in FIELDS:
            raise ModelError(f"columns.{key}", f"not a move field (one of {', '.join(FIELDS)})")
        if not isinstance(column, str) or not column.strip():
            raise ModelError(f"columns.{key}", f"must name a column, got {column!r}")
    for key in REQUIRED:
        if key not in columns:
            raise ModelError(f"columns.{key}", "is required")
    return dict(columns)


def _rules(raw: Any) -> tuple[PlaceRule, ...]:
    if raw is None:
        return ()
    if not isinstance(raw, list):
        raise ModelError("places", "must be a list of {match, place}")
    rules = []
    for i, rule in enumerate(raw):
        where = f"places[{i}]"
        if not isinstance(rule, MappingABC) or set(rule) != {"match", "place"}:
            raise ModelError(where, "must be {match: <regular expression>, place: <text>}")
        for key, example in (
            ("match", "^(?P<block>B\\d+)-(?P<bay>\\d+)$"),
            ("place", "block {block} bay {bay}"),
        ):
            if not isinstance(rule[key], str) or not rule[key]:
                raise ModelError(
                    f"{where}.{key}", f"must be a text such as {example!r}, got {rule[key]!r}"
                )
            if len(rule[key]) > MAX_RULE:
                raise ModelError(
                    f"{where}.{key}", f"is {len(rule[key]):,} characters (at most {MAX_RULE:,})"
                )
        pattern = _pattern(rule["match"], f"{where}.match")
        parts = _template(rule["place"], set(pattern.groupindex), f"{where}.place")
        rules.append(PlaceRule(pattern, rule["place"], parts))
    return tuple(rules)


def _pattern(text: str, where: str) -> re2._Regexp[str]:
    """``text`` compiled by RE2, quietly (RE2 logs its errors to stderr by default)."""
    options = re2.Options()
    options.log_errors = False
    try:
        pattern = re2.compile(text, options)
    except re2.error as err:
        reason = err.args[0] if err.args else err
        reason = reason.decode(errors="replace") if isinstance(reason, bytes) else str(reason)
        raise ModelError(
            where,
            f"not a regular expression yardopt matches ({reason}; RE2 syntax: Python's "
            "without backreferences or look-around, so no code takes long to match)",
        ) from None
    # RE2 takes a name twice and keeps one; Python's re refuses, and so do we
    names = re.findall(r"\(\?P?<([A-Za-z_]\w*)>", text)
    twice = next((n for n in names if names.count(n) > 1), None)
    if twice is not None:
        raise ModelError(where, f"names the group {twice!r} twice")
    return pattern


def _template(text: str, groups: set[str], where: str) -> tuple[tuple[str, str | None], ...]:
    """A place template read as literal text and plain ``{name}`` fields, each a named
    group of the rule's pattern: the template is never handed to :meth:`str.format`,
    which would evaluate ``{block.__class__}`` or pad to ``{block:>2000000000}``."""
    named = ", ".join(sorted(groups)) or "none"
    try:
        pieces = list(string.Formatter().parse(text))
    except ValueError as err:
        raise ModelError(
            where, f"not a place template ({err}; write {{{{ and }}}} for a brace)"
        ) from None
    parts: list[tuple[str, str | None]] = []
    for literal, name, spec, conversion in pieces:
        if name is None:
            parts.append((literal, None))
            continue
        written = (
            "{"
            + name
            + (f"!{conversion}" if conversion else "")
            + (f":{spec}" if spec else "")
            + "}"
        )
        if not name.isidentifier() or spec or conversion:
            raise ModelError(
                where,
                f"{written} is not a plain {{name}} field of a named group of "
                f"match ({named}); write {{{{ and }}}} for a brace",
            )
        if name not in groups:
            raise ModelError(where, f"uses {{{name}}}, which match does not name ({named})")
        parts.append((literal, name))
    return tuple(parts)


def _keep(keep: Any) -> tuple[tuple[str, ...] | None, dict[str, str]]:
    """The kept columns, and the names of those the mapping renames
    (``keep: {crane: tos_crane}``)."""
    if keep is None:
        return None, {}
    if isinstance(keep, MappingABC):
        for column, name in keep.items():
            if not isinstance(column, str) or not isinstance(name, str) or not name.strip():
                raise ModelError(f"keep.{column}", f"must be the move field's name, got {name!r}")
        return tuple(keep), {c: n.strip() for c, n in keep.items() if n.strip() != c}
    if not isinstance(keep, list) or not all(isinstance(k, str) for k in keep):
        raise ModelError("keep", "must be a list of column names (or column: name)")
    return tuple(keep), {}


def _time_format(value: Any) -> str | None:
    """A strptime format whose every directive strptime knows: a typo (``%Q``) is the
    mapping's error, not every time cell's."""
    if value is None:
        return None
    if not isinstance(value, str) or not value.strip():
        raise ModelError("time_format", "must be a strptime format such as %d.%m.%Y %H:%M")
    directives = re.findall(r"%(.?)", value)
    for code in directives:
        if code not in TIME_DIRECTIVES:
            shown = f"%{code}" if code else "a lone % at the end"
            raise ModelError(
                "time_format",
                f"{shown} is not a strptime directive "
                "(%d %m %Y %H %M %S ..., %% for a percent sign)",
            )
    if not any(code != "%" for code in directives):
        raise ModelError("time_format", f"{value!r} has no date or time directive (%d, %H, ...)")
    return value


def _marks(decimal: Any, thousands: Any) -> tuple[str | None, str | None]:
    """The decimal mark (``None``: either) and the thousands mark (``""``: none,
    ``None``: not stated); a thousands mark of ``.`` or ``,`` makes the other the
    decimal mark."""
    if decimal is not None and decimal not in DECIMAL_MARKS:
        raise ModelError("decimal", f"must be '.' or ',', got {decimal!r}")
    if thousands is not None and thousands not in THOUSANDS_MARKS:
        raise ModelError(
            "thousands", f"must be one of ',' '.' ' ' \"'\" or '' (none), got {thousands!r}"
        )
    if decimal is not None and decimal == thousands:
        raise ModelError("thousands", f"must differ from the decimal mark {decimal!r}")
    if decimal is None and thousands in DECIMAL_MARKS:
        decimal = "," if thousands == "." else "."
    return decimal, thousands


def read_number(cell: str, mapping: Mapping) -> float:
    """A number cell in the mapping's marks (``13.200,5``, ``13,200``, ``1e3``).

    Raises
    ------
    ModelError
        With no field (the caller names the row and column): not a number in these
        marks, a number that reads two ways (no decimal mark stated and one mark with
        three digits after it: ``13,200`` is 13.2 or 13200), or one too large.
    """
    decimal, thousands = mapping.decimal, mapping.thousands
    whole = "[0-9]+"
    if thousands:
        whole = f"[1-9][0-9]{{0,2}}(?:{re.escape(thousands)}[0-9]{{3}})+|[0-9]+"
    marks = [decimal] if decimal else [m for m in DECIMAL_MARKS if m != thousands]
    found = re.fullmatch(
        rf"([+-]?)({whole})(?:([{re.escape(''.join(marks))}])([0-9]+))?([eE][+-]?[0-9]+)?", cell
    )
    if found is None:
        said = f"decimal mark {decimal!r}" if decimal else "decimal mark '.' or ','"
        said += f", thousands mark {thousands!r}" if thousands else ", no thousands mark"
        raise ModelError(
            "", f"must be a number ({said}: decimal/thousands in the mapping), got {_shown(cell)}"
        )
    sign, digits, mark, fraction, exponent = found.groups()
    # one mark, three digits after it, no more than three before: a grouping or a fraction
    ambiguous = decimal is None and thousands is None and mark and len(fraction) == 3
    if ambiguous and re.fullmatch("[1-9][0-9]{0,2}", digits):
        raise ModelError(
            "",
            f"{cell!r} reads as {float(f'{digits}.{fraction}'):g} or as {digits}{fraction} "
            f"(is {mark!r} the decimal or the thousands mark?): state decimal: or "
            "thousands: in the mapping",
        )
    text = sign + (digits.replace(thousands, "") if thousands else digits)
    value = float(text + (f".{fraction}" if mark else "") + (exponent or ""))
    if not math.isfinite(value):
        raise ModelError("", f"{_shown(cell)} is too large a number")
    return value


def read_time(text: str, mapping: Mapping) -> dt.datetime | str:
    """A time cell in the mapping's ``time_format`` (a datetime), or the text itself
    when the mapping has none or the cell is seconds."""
    if mapping.time_format is None:
        return text
    try:
        return dt.datetime.strptime(text, mapping.time_format)
    except ValueError:
        if re.fullmatch(r"[0-9]+(\.[0-9]+)?", text):  # seconds are still seconds
            return text
        raise ModelError(
            "", f"{_shown(text)} does not match time_format {mapping.time_format!r}"
        ) from None


def _shown(text: str, at_most: int = 40) -> str:
    """``text`` quoted, cut to ``at_most`` characters: an error is one short line."""
    return (
        repr(text)
        if len(text) <= at_most
        else repr(text[:at_most]) + f"... ({len(text):,} characters)"
    )
