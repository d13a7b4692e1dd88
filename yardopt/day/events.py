"""What happens during the day: events that change the plan's facts, and how they apply.

An event says, at ``time`` (when the planner learns it), that a fact of the day has
changed. :func:`apply_events` turns a day's instance and the events known by ``now``
into the day as it stands then (:class:`DayState`), which :func:`yardopt.day.replanning.replan`
plans the rest of. The kinds (``docs/replanning.md``), each with the fields it takes
(:data:`TAKES`; any other is refused):

``truck_arrival``
    ``move`` (or ``truck``: every move of that truck) arrives at ``at`` (default: the
    event's time) instead of its appointment.
``cancel``
    ``move`` will not be done (its truck does not come).
``train_arrival`` / ``train_departure``
    ``train`` arrives / leaves at ``at``.
``new_move``
    a move to add: ``move`` (its id), ``container``, ``from``, ``to`` and optionally
    ``size_ft``, ``weight``, ``release``, ``due``, ``truck``, ``cranes``, ``not_before``.
``crane_down``
    ``crane`` is out of service from ``at`` (default: the event's time) until ``until``;
    a move it has already picked it finishes first.
``crane_up``
    ``crane`` is back in service at the event's time (ends its outage early or late).
``move_delay``
    ``move`` takes ``extra`` seconds longer than planned (a stuck twistlock): it must
    be under way.

Events come as a CSV file (a header row ``time,kind,...`` with the fields above as
columns, empty cells for fields an event does not use) or a JSON list of objects with
the same keys, read as strictly as instance files (no key or column given twice, no
nesting too deep, no row cut short); :func:`read_events` reads either, with one-line
errors naming the file, the row and the field. Reading and applying are linear in the
number of events (100,000 in well under a second).
"""

from __future__ import annotations

import csv
import datetime as dt
import math
import os
import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import pandas as pd

from yardopt.day.event_fields import (
    FIELD_SET,
    FIELDS,
    IDS,
    KINDS,
    MOVE_FIELDS,
    NUMBERS,
    TAKEN,
    TAKES,
    TIMES,
    quick_rows,
)
from yardopt.errors import InvalidArgument, ModelError
from yardopt.io.atomic import regular_file
from yardopt.io.instance_file import load_document, move_to_dict, parse_move
from yardopt.io.instance_file.document import collector_paused
from yardopt.model import Instance, Move, clock
from yardopt.model.checks import MAX_TIME, plan_time

#: An event's fields its own checks leave to others (the kind is checked first, the
#: new move by :class:`Move`).
_UNCHECKED = frozenset(("kind", "new", "source"))
#: A new move's fields as its event names them (a move's own errors name its fields).
_AS_EVENT = {"id": "move", "origin": "from", "destination": "to"}
#: Characters of a value quoted in a message: a 5 MB cell must not become a 5 MB line.
_SHOWN = 60


@dataclass(frozen=True)
class Event:
    """One change to the day, learnt at ``time`` (s); see the module docstring.

    ``new`` holds the move a ``new_move`` event adds; ``source`` says where the event
    came from, for messages (e.g. ``events.csv row 4``).
    """

    time: float
    kind: str
    move: str | None = None
    truck: str | None = None
    train: str | None = None
    crane: str | None = None
    at: float | None = None
    until: float | None = None
    extra: float | None = None
    new: Move | None = None
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        # one pass over the fields that are set (100,000 events are read in a re-plan's
        # second: this runs for each)
        kind = self.kind
        if not isinstance(kind, str) or kind not in KINDS:
            raise ModelError("kind", f"unknown event {shown(kind)} (one of {', '.join(KINDS)})")
        taken = TAKEN[kind]
        for name, value in self.__dict__.items():
            if value is None or name in _UNCHECKED:
                continue
            if name not in taken:
                raise ModelError(name, _not_taken(kind, name))
            if name in IDS:
                if not isinstance(value, str) or not value.strip():
                    raise ModelError(name, f"must be a non-empty text, got {shown(value)}")
            elif (
                isinstance(value, bool) or not isinstance(value, int | float)
                or not 0 <= value <= MAX_TIME
            ):  # fmt: skip
                raise _bad_time(name, value)
        self._check_kind()

    def _check_kind(self) -> None:
        """The fields this kind needs, and the ones that go together."""
        if self.kind == "truck_arrival" and (self.move is None) == (self.truck is None):
            raise ModelError("move", "a truck_arrival names a move or a truck (one of them)")
        for name in KINDS[self.kind]:
            if name in ("container", "from", "to"):
                continue  # in ``new``
            if getattr(self, name) is None:
                raise ModelError(name, f"is required for a {self.kind} event")
        if self.kind == "new_move":
            if not isinstance(self.new, Move):
                raise ModelError("move", "a new_move event needs the move's fields")
            if self.new.id != self.move:
                problem = f"is {shown(self.move)} but the new move's id {shown(self.new.id)}"
                raise ModelError("move", problem)
        elif self.new is not None:
            raise ModelError("new", f"only a new_move event adds a move ({self.kind})")
        if self.kind == "crane_down" and self.until is not None and self.until <= self.begins:
            raise ModelError("until", f"{self.until:g} s is not after the outage begins")

    @property
    def begins(self) -> float:
        """When the change takes effect: ``at`` where the kind has one, else ``time``."""
        return self.at if self.at is not None and self.kind != "move_delay" else self.time

    @property
    def where(self) -> str:
        return self.source or f"event at {self.time:g} s ({self.kind})"


def shown(value: Any) -> str:
    """``value`` as a message quotes it: its ``repr``, cut short; a nested list or a
    number of thousands of digits (whose ``repr`` Python refuses) is described."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"a whole number of about {int(value.bit_length() * 0.30103)} digits"
    if isinstance(value, list | dict | tuple):
        return f"a {'list' if isinstance(value, list | tuple) else 'mapping'}"
    text = repr(value) if isinstance(value, str | int | float | bool) else type(value).__name__
    return text if len(text) <= _SHOWN else f"{text[: _SHOWN - 4]}...{text[-1]}"


def _bad_time(name: str, value: Any) -> ModelError:
    """Why a time (or ``extra``) of an event is refused: beyond :data:`MAX_TIME` no plan
    can hold it (it was refused later as a crane's ``hold.until``)."""
    if isinstance(value, int | float) and not isinstance(value, bool) and value > MAX_TIME:
        try:
            plan_time(value, name)
        except ModelError as err:
            return err
    return ModelError(name, f"must be a number >= 0, got {shown(value)}")


def _not_taken(kind: str, name: str) -> str:
    if (name in MOVE_FIELDS and name != "truck") or name == "new":
        return f"only a new_move event has this field ({kind})"
    return f"a {kind} event does not take this field (it takes {', '.join(TAKES[kind])})"


def event_from_mapping(
    raw: Mapping[str, Any], source: str = "", start: dt.datetime | None = None
) -> Event:
    """An event from one row or object (keys :data:`FIELDS`); errors name ``source``.
    Times may be clock times against the instance's ``start`` (:mod:`yardopt.model.clock`).

    Raises
    ------
    ModelError
        Naming ``source`` and the field: an unknown field, one the kind does not take,
        a value that is not what the field holds.
    """
    try:
        return _event(raw, source, start)
    except ModelError as err:
        raise ModelError(err.field, err.problem, source or None) from None


def _event(raw: Any, source: str, start: dt.datetime | None) -> Event:
    """:func:`event_from_mapping` with errors naming the field alone."""
    if not isinstance(raw, Mapping):
        raise ModelError("", f"must be an object with time, kind, ..., got {shown(raw)}")
    values: dict[str, Any] = {}
    for key, value in raw.items():
        if key not in FIELD_SET:
            raise ModelError(_key(key), f"unknown field (allowed: {', '.join(FIELDS)})")
        if value is None or (type(value) is str and not value.strip()):
            continue
        values[key] = value
    kind = values.pop("kind", None)
    if kind is None or "time" not in values:
        raise ModelError("kind" if kind is None else "time", "is required")
    kind = kind.strip() if isinstance(kind, str) else kind
    if not isinstance(kind, str) or kind not in KINDS:
        raise ModelError("kind", f"unknown event {shown(kind)} (one of {', '.join(KINDS)})")
    taken = TAKEN[kind]
    for key, value in values.items():
        if key not in taken:
            raise ModelError(key, _not_taken(kind, key))
        if key in IDS:
            values[key] = value.strip() if type(value) is str else _text(value, key)
        elif key in NUMBERS:
            values[key] = _number(value, key, start)
    if kind == "new_move":
        values["new"] = _new_move(values)
    values["kind"], values["source"] = kind, source
    # the fields given, set at once and then checked (Event.__post_init__): a frozen
    # dataclass's __init__ sets its eleven fields one by one, half the time of reading
    # an events file; the fields not given read their defaults from the class
    event: Event = object.__new__(Event)
    event.__dict__.update(values)
    event.__post_init__()
    return event


def _new_move(values: dict[str, Any]) -> Move:
    """The move a ``new_move`` event adds (its fields taken out of ``values``)."""
    if "move" not in values:
        raise ModelError("move", "is required for a new_move event")
    move = {k: values.pop(k) for k in list(values) if k in MOVE_FIELDS}
    move["id"] = values["move"]
    try:
        return parse_move(move, "")
    except ModelError as err:
        name, dot, rest = err.field.lstrip(".").partition(".")
        name = _AS_EVENT.get(name, name)
        raise ModelError(f"{name}{dot}{rest}", err.problem) from None


def _key(key: Any) -> str:
    """A field's name as an error names it (a column without a name, a key cut short)."""
    text = key if isinstance(key, str) else shown(key)
    if not text.strip():
        return "(a column without a name)"
    # a name with a line break or another control character is quoted: one line
    plain = text.isprintable() and len(text) <= _SHOWN
    return text if plain else shown(text)


def _number(value: Any, key: str, start: dt.datetime | None) -> float:
    """A number field as a float: seconds (or a clock time, for a time field)."""
    kind = type(value)
    if kind is str or kind is float or kind is int:
        try:
            number = float(value)  # the common case: seconds
        except OverflowError:  # a whole number of hundreds of digits
            raise ModelError(key, f"must be a finite number, got {shown(value)}") from None
        except ValueError:
            number = _not_seconds(value, key, start)
    elif key in TIMES and isinstance(value, dt.date):
        number = _not_seconds(value, key, start)
    else:
        raise ModelError(key, f"must be a number, got {shown(value)}")
    if not math.isfinite(number):
        raise ModelError(key, f"must be finite, got {shown(value)}")
    return number


def _not_seconds(value: Any, key: str, start: dt.datetime | None) -> float:
    """A time written as a clock time or a date-time; a number field refuses it."""
    if key not in TIMES:
        raise ModelError(key, f"must be a number, got {shown(value)}")
    try:
        return clock.seconds(value, key, start)
    except ModelError as err:
        raise ModelError(key, _shortened(err.problem)) from None
    except (ValueError, OverflowError):  # a date-time out of range, should clock let one by
        raise ModelError(
            key, f"must be a time (seconds, HH:MM or a date-time), got {shown(value)}"
        ) from None


def _shortened(problem: str) -> str:
    """A message from elsewhere with the value it quotes cut short."""
    return problem if len(problem) <= 3 * _SHOWN else f"{problem[: 3 * _SHOWN]}..."


def _text(value: Any, key: str) -> str:
    """An id: a text, or a whole number written as one (``7``)."""
    if isinstance(value, str):
        return value.strip()
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() <= 200:
        return str(value)
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return str(int(value))
    raise ModelError(key, f"must be a text, got {shown(value)}")


def read_events(
    path: str | os.PathLike[str], start: dt.datetime | None = None
) -> tuple[Event, ...]:
    """Events from a ``.csv`` or ``.json`` file, in the file's order; times are seconds,
    or clock times against ``start`` (the instance's :attr:`~yardopt.model.Instance.start`).

    JSON is read as instance files are (:func:`yardopt.io.instance_file.load_document`:
    no key given twice, no nesting too deep); a CSV file's header names each column
    once and every row has as many cells as the header.

    Raises
    ------
    ModelError
        One line naming the file, the row (CSV: counting the header as row 1; JSON: the
        list index) and the field.
    """
    path = regular_file(Path(path))
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".json"):
        raise ModelError("", "events must be a .csv or .json file", str(path))
    with collector_paused():  # the events hold no cycles either
        return _csv_events(path, start) if suffix == ".csv" else _json_events(path, start)


def _json_events(path: Path, start: dt.datetime | None) -> tuple[Event, ...]:
    """A JSON events file's events, one object at a time."""
    rows = _json_rows(path)
    events = []
    name = path.name
    try:
        for where, row in rows:
            events.append(_read_row(row, name, where, path, start))
    except RecursionError:  # a row's value nested past what Python can walk
        raise ModelError("", "nested too deeply to be events", str(path)) from None
    return tuple(events)


def _read_row(row: Any, name: str, where: str, path: Path, start: dt.datetime | None) -> Event:
    """One row of an events file read on its own; errors name the file, row and field."""
    try:
        return _event(row, f"{name} {where}", start)
    except ModelError as err:
        field = f"{where}.{err.field}" if err.field else where
        raise ModelError(field, err.problem, str(path)) from None


def _csv_events(path: Path, start: dt.datetime | None) -> tuple[Event, ...]:
    """A CSV events file's events: the rows plainly valid built from their checked
    columns (:func:`quick_rows`), the others read one by one."""
    names, records = _csv_table(path)
    events = []
    name = path.name
    new = object.__new__
    for (number, cells), given in zip(records, quick_rows(names, records), strict=True):
        if given is None:
            row = dict(zip(names, cells, strict=True))
            events.append(_read_row(row, name, f"row {number}", path, start))
            continue
        given["source"] = f"{name} row {number}"
        event = new(Event)
        object.__setattr__(event, "__dict__", given)  # its fields checked: no __init__
        events.append(event)
    return tuple(events)


def _json_rows(path: Path) -> Iterator[tuple[str, Any]]:
    """A JSON events file's objects, each with its place in the list (``[3]``)."""
    try:
        data = load_document(path)
    except ModelError as err:  # said of instances there
        if "nested too deeply" in err.problem:
            raise ModelError("", "nested too deeply to be events", str(path)) from None
        if "digits" in err.problem:  # Python refuses to read a number that long
            raise ModelError(
                "", "not valid JSON: a number of thousands of digits", str(path)
            ) from None
        raise
    if not isinstance(data, list):
        raise ModelError("", "must be a JSON list of events", str(path))
    return ((f"[{i}]", row) for i, row in enumerate(data))


#: Line breaks and runs of spaces in the csv module's messages (an error is one line).
_CSV_ERROR = re.compile(r"\s+")


def _csv_table(path: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """A CSV events file's column names and its rows' cells, each row with its number
    in the file (the header is row 1); blank lines are skipped.

    Raises
    ------
    ModelError
        Not readable as CSV, empty, a column named twice, or a row not as wide as the
        header (a line cut short).
    """
    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:
            lines = list(csv.reader(handle, skipinitialspace=True))
    except (csv.Error, UnicodeDecodeError) as err:
        problem = _CSV_ERROR.sub(" ", f"not a readable CSV file: {err}")
        raise ModelError("", _shortened(problem), str(path)) from None
    rows = [(number, cells) for number, cells in enumerate(lines, start=1) if cells]
    if not rows:
        raise ModelError("", "is empty (a header row time,kind,... and one event a row)", str(path))
    names = [cell.strip() for cell in rows[0][1]]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ModelError(_key(name), "column given twice", str(path))
    width = len(names)
    for number, cells in rows:
        if len(cells) != width:
            raise ModelError(
                f"row {number}",
                f"has {len(cells)} cells, the header {width} (a line cut short?)",
                str(path),
            )
    return names, rows[1:]


def as_events(events: Any, start: dt.datetime | None = None) -> tuple[Event, ...]:
    """The events a caller gives (:func:`yardopt.replan`'s ``events``): an events file
    (a path or its name as text, read by :func:`read_events`), or a sequence of
    :class:`Event` and mappings of an event's fields (:func:`event_from_mapping`, each
    named ``events[i]`` in its errors).

    Raises
    ------
    InvalidArgument
        ``events`` is none of those (a single mapping, a number, a set).
    ModelError
        An event that is not valid, naming the file and row or ``events[i]``.
    """
    if isinstance(events, str | os.PathLike):
        return read_events(events, start)
    if isinstance(events, Mapping | bytes) or not isinstance(events, Sequence):
        raise InvalidArgument(
            "events must be an events file (a path) or a list of Event or of mappings of "
            f"an event's fields, got {type(events).__name__}"
        )
    out = []
    for i, event in enumerate(events):
        if isinstance(event, Event):
            out.append(event)
        elif isinstance(event, Mapping):
            out.append(event_from_mapping(event, f"events[{i}]", start))
        else:
            raise InvalidArgument(
                f"events[{i}] must be an Event or a mapping of its fields, got "
                f"{type(event).__name__}"
            )
    return tuple(out)


def events_frame(events: Sequence[Event]) -> pd.DataFrame:
    """Events as a table with the columns of an events file (what ``--events`` reads)."""
    rows = []
    for e in events:
        row: dict[str, Any] = {
            "time": e.time,
            "kind": e.kind,
            "move": e.move,
            "truck": e.truck,
            "train": e.train,
            "crane": e.crane,
            "at": e.at,
            "until": e.until,
            "extra": e.extra,
        }
        if e.new is not None:
            fields = move_to_dict(e.new)
            row["move"] = e.new.id
            row.update({k: fields.get(k) for k in MOVE_FIELDS})
        rows.append(row)
    return pd.DataFrame(rows, columns=list(FIELDS))


# ----------------------------------------------------------------- applying


@dataclass(frozen=True)
class DayState:
    """The day as the planner knows it at ``now``.

    Attributes
    ----------
    instance
        Every move still to be done or already done (cancelled ones removed, new ones
        added), with the trucks' and trains' known times.
    outages
        ``(crane, from, until)`` periods out of service known by ``now``.
    delays
        Extra seconds per move that took longer than planned.
    delay_sources
        Per delayed move, where its (last) delay event came from, for messages.
    notes
        One line per thing worth telling the planner (a move dropped, an event ignored).
    later
        How many events are dated after ``now`` (not known yet, so not applied).
    """

    instance: Instance
    now: float
    outages: tuple[tuple[str, float, float], ...] = ()
    delays: Mapping[str, float] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    later: int = 0
    cancelled: tuple[str, ...] = ()
    delay_sources: Mapping[str, str] = field(default_factory=dict)


def apply_events(instance: Instance, events: Sequence[Event], now: float) -> DayState:
    """The day at ``now``: ``instance`` with every event dated at or before ``now``
    applied, in time order (events after ``now`` are not known yet). Linear in the
    number of events: each looks up what it names by id.

    Raises
    ------
    ModelError
        Naming the event (its file, row and field), when it refers to something the day
        does not have or would make the day inconsistent (two trains on one track at
        once, a slot filled twice, a container moved twice).
    """
    known = sorted((e for e in events if e.time <= now), key=lambda e: e.time)
    changes = _Changes(instance)
    for e in known:
        try:
            changes.apply(e)
        except ModelError as err:
            raise ModelError(err.field, err.problem, e.where) from None
    try:
        terminal = replace(instance.terminal, trains=changes.trains_now())
    except ModelError as err:
        raise changes.blamed(err, now) from None
    moves = changes.released()
    for move_id, why in _after_departure(terminal, moves.values()):
        changes.notes.append(why)
        del moves[move_id]
        changes.cancelled.append(move_id)
    try:
        day = replace(
            instance,
            terminal=terminal,
            moves=tuple(moves.values()),
            # a cancelled move's work order goes with it
            work_orders=tuple(w for w in instance.work_orders if w[0] in moves),
        )
    except ModelError as err:
        raise changes.blamed(err, now, terminal) from None
    return DayState(
        instance=day,
        now=float(now),
        outages=tuple((str(c), float(a), float(b)) for c, a, b in changes.outages),
        delays=changes.delays,
        delay_sources=changes.delay_sources,
        notes=tuple(changes.notes),
        later=len(events) - len(known),
        cancelled=tuple(changes.cancelled),
    )


class _Changes:
    """The day's facts as the events change them, each found by its id."""

    def __init__(self, instance: Instance) -> None:
        self.moves = {m.id: m for m in instance.moves}
        self.trucks: dict[str, list[str]] = {}
        for m in instance.moves:
            if m.truck is not None:
                self.trucks.setdefault(m.truck, []).append(m.id)
        #: A truck's arrival per move, applied once at the end (a move rebuilt per
        #: event would check all its fields again each time).
        self.arrivals: dict[str, float] = {}
        self.trains = {t.id: t for t in instance.terminal.trains}
        #: ``[arrival, departure]`` per train an event moved.
        self.train_times: dict[str, list[float]] = {}
        self.cranes = {c.id for c in instance.cranes}
        self.outages: list[list[Any]] = []
        #: Per crane, its outages that may still be running (``until`` after the last
        #: event's time: events come in time order, so an ended one never runs again).
        self.running: dict[str, list[list[Any]]] = {}
        self.delays: dict[str, float] = {}
        self.delay_sources: dict[str, str] = {}
        self.notes: list[str] = []
        self.cancelled: list[str] = []
        #: The last event that changed a move or a train: what the day's own checks
        #: blame when the changed day does not hold together.
        self.changed_move: dict[str, Event] = {}
        self.changed_train: dict[str, Event] = {}
        self.last_train: Event | None = None

    def move_named(self, move_id: str | None) -> Move:
        if move_id not in self.moves:
            raise ModelError("move", f"no move {shown(move_id)} in the day")
        return self.moves[str(move_id)]

    def apply(self, e: Event) -> None:
        """One event; errors name its field."""
        if e.kind == "truck_arrival":
            self._truck(e)
        elif e.kind == "cancel":
            self.move_named(e.move)
            self._drop(str(e.move))
        elif e.kind in ("train_arrival", "train_departure"):
            if e.train not in self.trains:
                raise ModelError("train", f"no train {shown(e.train)} in the day")
            # the times kept, the train rebuilt once at the end (:meth:`trains_now`)
            train = self.trains[str(e.train)]
            times = self.train_times.setdefault(train.id, [train.arrival, train.departure])
            times[e.kind == "train_departure"] = e.begins
            if times[1] <= times[0]:  # as the train's own check says it
                raise ModelError(
                    "departure", f"{times[1]:g} s is not after the arrival {times[0]:g} s"
                )
            self.changed_train[train.id] = self.last_train = e
        elif e.kind == "new_move":
            assert e.new is not None
            if e.new.id in self.moves:
                raise ModelError("move", f"move {e.new.id} is already in the day")
            self.moves[e.new.id] = e.new
            self.changed_move[e.new.id] = e
            if e.new.truck is not None:
                self.trucks.setdefault(e.new.truck, []).append(e.new.id)
        elif e.kind in ("crane_down", "crane_up"):
            self._crane(e)
        elif e.kind == "move_delay":
            self.move_named(e.move)
            self.delays[str(e.move)] = self.delays.get(str(e.move), 0.0) + float(e.extra or 0.0)
            self.delay_sources[str(e.move)] = e.where

    def _drop(self, move_id: str) -> None:
        del self.moves[move_id]
        self.arrivals.pop(move_id, None)
        self.changed_move.pop(move_id, None)
        self.cancelled.append(move_id)

    def _truck(self, e: Event) -> None:
        arrival = e.begins
        if e.move is not None:
            chosen = [self.move_named(e.move)]
        else:
            named = self.trucks.get(str(e.truck), ())
            chosen = [
                self.moves[i] for i in named if i in self.moves and self.moves[i].truck == e.truck
            ]
            if not chosen:
                raise ModelError("truck", f"no move with truck {shown(e.truck)} in the day")
        for m in chosen:
            if m.due is not None and arrival > m.due:
                self._drop(m.id)
                self.notes.append(
                    f"move {m.id}: its truck arrives at {arrival:g} s, after the move is due "
                    f"at {m.due:g} s: dropped from the plan (rebook the box)"
                )
            else:
                self.arrivals[m.id] = arrival
                self.changed_move[m.id] = e

    def _crane(self, e: Event) -> None:
        if e.crane not in self.cranes:
            raise ModelError("crane", f"no crane {shown(e.crane)} in the day")
        crane = str(e.crane)
        if e.kind == "crane_down":
            outage = [crane, e.begins, e.until]
            self.outages.append(outage)
            self.running.setdefault(crane, []).append(outage)
            return
        running = [o for o in self.running.get(crane, ()) if e.time < o[2]]
        active = [o for o in running if o[1] <= e.time]
        if not active:
            self.notes.append(f"crane {crane} is back at {e.time:g} s (it was not out of service)")
        for outage in active:
            outage[2] = e.time
        self.running[crane] = [o for o in running if o[1] > e.time]

    def trains_now(self) -> tuple[Any, ...]:
        """The day's trains with the times the events gave them."""
        out = []
        for train in self.trains.values():
            times = self.train_times.get(train.id)
            if times is not None:
                try:
                    train = replace(train, arrival=times[0], departure=times[1])
                except ModelError as err:
                    where = self.changed_train[train.id].where
                    raise ModelError(err.field, err.problem, where) from None
            out.append(train)
        return tuple(out)

    def released(self) -> dict[str, Move]:
        """The moves, each with its truck's known arrival."""
        moves = self.moves
        for move_id, arrival in self.arrivals.items():
            try:
                moves[move_id] = replace(moves[move_id], release=arrival)
            except ModelError as err:
                raise ModelError(err.field, err.problem, self.changed_move[move_id].where) from None
        return moves

    def blamed(self, err: ModelError, now: float, terminal: Any = None) -> ModelError:
        """The day's own check failing after the events, as the error of the event that
        changed what it names (a new move's container moved twice: that event's row and
        field; a move whose train now comes too late: that train's event), else of the
        events up to ``now``. Without ``terminal``, the trains failed their checks."""
        after = f"{err.problem} (after the events up to {now:g} s)"
        if terminal is None:
            if self.last_train is not None:
                return ModelError("at", err.problem, self.last_train.where)
            return ModelError(err.field, after)
        match = re.match(r"moves\[(\d+)\]\.?(.*)", err.field)
        ids = list(self.moves)
        if not match or int(match[1]) >= len(ids):
            return ModelError(err.field, after)
        move = self.moves[ids[int(match[1])]]
        event = self.changed_move.get(move.id)
        for place in (move.origin, move.destination):
            train = terminal.train_at(place)
            if event is None and train is not None:
                event = self.changed_train.get(train.id)
        if event is None:
            return ModelError(f"move {move.id}", after)
        if event.kind == "new_move":
            return ModelError(_AS_EVENT.get(match[2], match[2]) or "move", err.problem, event.where)
        return ModelError("at", f"move {move.id}: {err.problem}", event.where)


def _after_departure(terminal: Any, moves: Iterable[Move]) -> list[tuple[str, str]]:
    """Moves that can no longer go with their train: released after it leaves (a truck
    arriving too late for its box). They are dropped, to rebook."""
    out = []
    for move in moves:
        release = max(move.release or 0.0, move.not_before or 0.0)
        for place in (move.origin, move.destination):
            train = terminal.train_at(place)
            if train is not None and release > train.departure:
                out.append(
                    (
                        move.id,
                        f"move {move.id}: ready at {release:g} s, after train {train.id} leaves "
                        f"at {train.departure:g} s: dropped from the plan (rebook the box)",
                    )
                )
                break
    return out
