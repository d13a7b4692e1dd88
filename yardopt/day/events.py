"""What happens during the day: events that change the plan's facts, and how they apply.

An event says, at ``time`` (when the planner learns it), that a fact of the day has
changed. :func:`apply_events` turns a day's instance and the events known by ``now``
into the day as it stands then (:class:`DayState`), which :func:`yardopt.day.replanning.replan`
plans the rest of. The kinds (``docs/replanning.md``):

``truck_arrival``
    ``move`` (or ``truck``: every move of that truck) arrives at ``at`` (default: the
    event's time) instead of its appointment.
``cancel``
    ``move`` will not be done (its truck does not come).
``train_arrival`` / ``train_departure``
    ``train`` arrives / leaves at ``at``.
``new_move``
    a move to add: ``move`` (its id), ``container``, ``from``, ``to`` and optionally
    ``size_ft``, ``weight``, ``release``, ``due``, ``truck``, ``cranes``.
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
the same keys; :func:`read_events` reads either, with one-line errors naming the file,
the row and the field.
"""

from __future__ import annotations

import datetime as dt
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import pandas as pd

from yardopt.errors import ModelError
from yardopt.io.atomic import regular_file
from yardopt.io.instance_file import MOVE_COLUMNS, move_to_dict, parse_move
from yardopt.model import Instance, Move, clock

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
_MOVE_FIELDS = tuple(c for c in MOVE_COLUMNS if c != "id")
#: Every column an events file may have.
FIELDS = (
    "time", "kind", "move", "truck", "train", "crane", "at", "until", "extra",
    *(c for c in _MOVE_FIELDS if c != "truck"),
)  # fmt: skip
_NUMBERS = ("time", "at", "until", "extra", "size_ft", "weight", "release", "due")
#: Of those, the times (seconds, or a clock time when the instance has a start).
_TIMES = ("time", "at", "until", "release", "due")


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
        if self.kind not in KINDS:
            raise ModelError("kind", f"unknown event {self.kind!r} (one of {', '.join(KINDS)})")
        for name in ("time", "at", "until", "extra"):
            value = getattr(self, name)
            if value is not None and (
                isinstance(value, bool) or not isinstance(value, int | float)
                or not math.isfinite(value) or value < 0
            ):  # fmt: skip
                raise ModelError(name, f"must be a number >= 0, got {value!r}")
        if self.kind == "truck_arrival" and (self.move is None) == (self.truck is None):
            raise ModelError("move", "a truck_arrival names a move or a truck (one of them)")
        for name in KINDS[self.kind]:
            if name in ("container", "from", "to"):
                continue  # in ``new``
            if getattr(self, name) is None:
                raise ModelError(name, f"is required for a {self.kind} event")
        if self.kind == "new_move" and self.new is None:
            raise ModelError("move", "a new_move event needs the move's fields")
        if self.kind == "crane_down" and self.until is not None and self.until <= self.begins:
            raise ModelError("until", f"{self.until:g} s is not after the outage begins")

    @property
    def begins(self) -> float:
        """When the change takes effect: ``at`` where the kind has one, else ``time``."""
        return self.at if self.at is not None and self.kind != "move_delay" else self.time

    @property
    def where(self) -> str:
        return self.source or f"event at {self.time:g} s ({self.kind})"


def event_from_mapping(
    raw: Mapping[str, Any], source: str = "", start: dt.datetime | None = None
) -> Event:
    """An event from one row or object (keys :data:`FIELDS`); errors name ``source``.
    Times may be clock times against the instance's ``start`` (:mod:`yardopt.model.clock`)."""
    unknown = [k for k in raw if k not in FIELDS]
    if unknown:
        raise ModelError(unknown[0], f"unknown field (allowed: {', '.join(FIELDS)})", source)
    values = {k: v for k, v in raw.items() if v is not None and not _blank(v)}
    for key in ("time", "kind"):
        if key not in values:
            raise ModelError(key, "is required", source)
    for key in _NUMBERS:
        if key in values:
            if key in _TIMES:
                try:
                    values[key] = clock.seconds(values[key], key, start)
                except ModelError as err:
                    raise ModelError(key, err.problem, source) from None
            values[key] = _number(values[key], key, source)
    try:
        if values["kind"] == "new_move":
            if "move" not in values:
                raise ModelError("move", "is required for a new_move event")
            move = {k: values.pop(k) for k in list(values) if k in _MOVE_FIELDS}
            move["id"] = values["move"]
            values["new"] = parse_move(move, "")
        else:
            extra = sorted(k for k in values if k in _MOVE_FIELDS and k != "truck")
            if extra:
                raise ModelError(
                    extra[0], f"only a new_move event has this field ({values['kind']})"
                )
        for key in ("move", "truck", "train", "crane", "kind"):
            if key in values:
                values[key] = str(values[key]).strip()
        return Event(source=source, **values)
    except ModelError as err:
        raise ModelError(err.field.lstrip("."), err.problem, source) from None


def _blank(value: Any) -> bool:
    return isinstance(value, str) and not value.strip()


def _number(value: Any, key: str, source: str) -> float:
    if isinstance(value, bool):
        raise ModelError(key, f"must be a number, got {value!r}", source)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ModelError(key, f"must be a number, got {value!r}", source) from None
    if not math.isfinite(number):
        raise ModelError(key, f"must be finite, got {value!r}", source)
    return number


def read_events(path: str | Path, start: dt.datetime | None = None) -> tuple[Event, ...]:
    """Events from a ``.csv`` or ``.json`` file, in the file's order; times are seconds,
    or clock times against ``start`` (the instance's :attr:`~yardopt.model.Instance.start`).

    Raises
    ------
    ModelError
        One line naming the file, the row (CSV: counting the header as row 1; JSON: the
        list index) and the field.
    """
    path = regular_file(path)
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise ModelError("", f"not valid JSON: {err}".splitlines()[0], str(path)) from None
        if not isinstance(data, list):
            raise ModelError("", "must be a JSON list of events", str(path))
        rows: Iterable[tuple[str, Any]] = ((f"[{i}]", row) for i, row in enumerate(data))
    elif path.suffix.lower() == ".csv":
        try:
            frame = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
            raise ModelError(
                "", f"not a readable CSV file: {err}".splitlines()[0], str(path)
            ) from None
        rows = ((f"row {i + 2}", row) for i, row in enumerate(frame.to_dict("records")))
    else:
        raise ModelError("", "events must be a .csv or .json file", str(path))
    events = []
    for where, row in rows:
        if not isinstance(row, Mapping):
            raise ModelError(where, "must be an object with time, kind, ...", str(path))
        try:
            event = event_from_mapping(row, start=start)
        except ModelError as err:
            field = f"{where}.{err.field}" if err.field else where
            raise ModelError(field, err.problem, str(path)) from None
        events.append(replace(event, source=f"{path.name} {where}"))
    return tuple(events)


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
            row.update({k: fields.get(k) for k in _MOVE_FIELDS})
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


def apply_events(instance: Instance, events: Sequence[Event], now: float) -> DayState:
    """The day at ``now``: ``instance`` with every event dated at or before ``now``
    applied, in time order (events after ``now`` are not known yet).

    Raises
    ------
    ModelError
        Naming the event, when it refers to something the day does not have or would
        make the day inconsistent (two trains on one track at once, a slot filled twice).
    """
    known = sorted((e for e in events if e.time <= now), key=lambda e: e.time)
    moves = {m.id: m for m in instance.moves}
    trains = {t.id: t for t in instance.terminal.trains}
    cranes = {c.id for c in instance.cranes}
    outages: list[list[Any]] = []
    delays: dict[str, float] = {}
    notes: list[str] = []
    cancelled: list[str] = []
    for e in known:
        try:
            _apply(e, moves, trains, cranes, outages, delays, notes, cancelled)
        except ModelError as err:
            raise ModelError(err.field, err.problem, e.where) from None
    try:
        terminal = replace(
            instance.terminal, trains=tuple(trains.get(t.id, t) for t in instance.terminal.trains)
        )
    except ModelError as err:
        raise ModelError(err.field, f"{err.problem} (after the events up to {now:g} s)") from None
    for move_id, why in _after_departure(terminal, moves.values()):
        notes.append(why)
        del moves[move_id]
        cancelled.append(move_id)
    try:
        day = replace(instance, terminal=terminal, moves=tuple(moves.values()))
    except ModelError as err:
        raise ModelError(err.field, f"{err.problem} (after the events up to {now:g} s)") from None
    return DayState(
        instance=day,
        now=float(now),
        outages=tuple((str(c), float(a), float(b)) for c, a, b in outages),
        delays=delays,
        notes=tuple(notes),
        later=sum(1 for e in events if e.time > now),
        cancelled=tuple(cancelled),
    )


def _apply(
    e: Event,
    moves: dict[str, Move],
    trains: dict[str, Any],
    cranes: set[str],
    outages: list[list[Any]],
    delays: dict[str, float],
    notes: list[str],
    cancelled: list[str],
) -> None:
    def move_named(move_id: str | None) -> Move:
        if move_id not in moves:
            raise ModelError("move", f"no move {move_id!r} in the day")
        return moves[str(move_id)]

    if e.kind == "truck_arrival":
        arrival = e.begins
        chosen = [move_named(e.move)] if e.move is not None else [
            m for m in moves.values() if m.truck == e.truck
        ]  # fmt: skip
        if not chosen:
            raise ModelError("truck", f"no move with truck {e.truck!r} in the day")
        for m in chosen:
            if m.due is not None and arrival > m.due:
                del moves[m.id]
                cancelled.append(m.id)
                notes.append(
                    f"move {m.id}: its truck arrives at {arrival:g} s, after the move is due "
                    f"at {m.due:g} s: dropped from the plan (rebook the box)"
                )
            else:
                moves[m.id] = replace(m, release=arrival)
    elif e.kind == "cancel":
        move_named(e.move)
        del moves[str(e.move)]
        cancelled.append(str(e.move))
    elif e.kind in ("train_arrival", "train_departure"):
        if e.train not in trains:
            raise ModelError("train", f"no train {e.train!r} in the day")
        train = trains[str(e.train)]
        key = "arrival" if e.kind == "train_arrival" else "departure"
        trains[str(e.train)] = replace(train, **{key: float(e.begins)})
    elif e.kind == "new_move":
        assert e.new is not None
        if e.new.id in moves:
            raise ModelError("move", f"move {e.new.id} is already in the day")
        moves[e.new.id] = e.new
    elif e.kind in ("crane_down", "crane_up"):
        if e.crane not in cranes:
            raise ModelError("crane", f"no crane {e.crane!r} in the day")
        if e.kind == "crane_down":
            outages.append([e.crane, e.begins, e.until])
        else:
            active = [o for o in outages if o[0] == e.crane and o[1] <= e.time < o[2]]
            if not active:
                notes.append(f"crane {e.crane} is back at {e.time:g} s (it was not out of service)")
            for outage in active:
                outage[2] = e.time
    elif e.kind == "move_delay":
        move_named(e.move)
        delays[str(e.move)] = delays.get(str(e.move), 0.0) + float(e.extra or 0.0)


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
