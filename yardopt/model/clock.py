"""Clock times: an instance's ``start`` and times given as date-times.

Inside yardopt every time is seconds from the instance's start (a float). A planner
thinks in clock times, so an instance may say when its day starts (``start:
2026-05-04T06:00``, with an offset such as ``+02:00`` or a ``timezone:
Europe/Berlin``), and every time field (releases, due times, train arrivals and
departures, event times, ``--now``) may then be given as an ISO 8601 date-time
(``2026-05-04T07:30``) or a time of day (``07:30``, on the start's date; a time of day
before the start is on the next day) instead of seconds. Schedules, work orders and
reports show clock times where the instance has a start.

The rules where a wall clock is not a line (``docs/instance-format.md``, "Times"):

- a time without an offset is read in the start's zone; one the clock skips there
  (02:30 on the night summer time begins) is refused, naming the jump, and one it
  shows twice (02:30 on the night summer time ends) is refused unless written with
  the offset that picks one (``02:30+02:00`` the first, ``02:30+01:00`` the second);
- a time with an offset is that instant; against a start without an offset or zone it
  is refused (which wall clock the start is on is unknown);
- a start lies in the years :data:`FIRST_YEAR` to :data:`LAST_YEAR`, and every time
  within :data:`~yardopt.model.checks.MAX_TIME` of it, so every conversion (Python's
  and pandas' date-times) stays in range;
- times are kept to the microsecond (``HH:MM:SS.ffffff``), so written back as seconds
  they read the same.
"""

from __future__ import annotations

import datetime as dt
import re
from typing import Any
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from yardopt.errors import ModelError
from yardopt.model.checks import MAX_TIME, finite, plan_time

#: The years an instance's start may lie in: a typing error beyond them (year 1, 9999)
#: would otherwise overflow the date-times schedules are shown in (pandas stops at 2262).
FIRST_YEAR, LAST_YEAR = 1970, 2200

_TIME_OF_DAY = re.compile(
    r"""^([0-9]{1,2}):([0-9]{2})        # HH:MM
    (?::([0-9]{2})(?:\.([0-9]+))?)?     # :SS, its fraction
    (Z|z|[+-][0-9]{2}(?::?[0-9]{2})?)?$  # an offset: Z, +02:00, +0200, +02""",
    re.VERBOSE,
)
_DAY = dt.timedelta(days=1)
_NO_START_OFFSET = (
    "has an offset but the start has none (give start an offset or a timezone, or write "
    "the time without one)"
)


def zone(name: Any, path: str) -> dt.tzinfo:
    """The IANA time zone ``name`` (``Europe/Berlin``, ``UTC``)."""
    if not isinstance(name, str) or not name.strip():
        raise ModelError(path, f"must be a time zone name such as Europe/Berlin, got {name!r}")
    try:
        return ZoneInfo(name.strip())
    except (ZoneInfoNotFoundError, ValueError):
        raise ModelError(path, f"unknown time zone {name!r} (IANA names: Europe/Berlin)") from None


def parse_start(value: Any, path: str, tz: dt.tzinfo | None = None) -> dt.datetime:
    """An instance's start: an ISO 8601 date-time (text or a YAML timestamp), in ``tz``
    when it carries no offset of its own.

    Raises
    ------
    ModelError
        Not a date-time, outside the years :data:`FIRST_YEAR` to :data:`LAST_YEAR`, or a
        wall-clock time ``tz`` skips or shows twice (without the offset that picks one).
    """
    if isinstance(value, dt.datetime):
        moment = value
    elif isinstance(value, dt.date):
        moment = dt.datetime(value.year, value.month, value.day)
    elif isinstance(value, str):
        try:
            moment = dt.datetime.fromisoformat(value.strip())
        except ValueError:
            raise ModelError(
                path, f"must be a date-time such as 2026-05-04T06:00, got {value!r}"
            ) from None
    else:
        raise ModelError(path, f"must be a date-time such as 2026-05-04T06:00, got {value!r}")
    _in_years(moment, path)
    if moment.tzinfo is None:
        return moment if tz is None else _localise(moment, tz, path)
    _refuse_skipped(moment.replace(tzinfo=None), moment.tzinfo, path)
    # in the instance's zone too: 1970-01-01T00:00+01:00 is 1969 on UTC's clock
    return moment if tz is None else _in_years(moment.astimezone(tz), path)


def _in_years(moment: dt.datetime, path: str) -> dt.datetime:
    """``moment``, if its year is :data:`FIRST_YEAR` to :data:`LAST_YEAR`."""
    if not FIRST_YEAR <= moment.year <= LAST_YEAR:
        raise ModelError(
            path,
            f"{_shown(moment)} is not in the years {FIRST_YEAR} to {LAST_YEAR} "
            "(a typing error in the year?)",
        )
    return moment


def start_of(document: Any) -> dt.datetime | None:
    """The ``start`` (and ``timezone``) of an instance file's parsed mapping, if any."""
    tz = zone(document["timezone"], "timezone") if document.get("timezone") is not None else None
    if document.get("start") is None:
        if tz is not None:
            raise ModelError("timezone", "needs start: (the date-time of the instance's time 0)")
        return None
    return parse_start(document["start"], "start", tz)


def start_fields(start: dt.datetime) -> dict[str, str]:
    """``start`` (and ``timezone``) as an instance file writes them, read back the same:
    the wall clock and the zone's name, with the offset where the zone shows that wall
    time twice (the night summer time ends)."""
    name = getattr(start.tzinfo, "key", None)
    if not name:
        return {"start": iso(start)}
    wall = start.replace(tzinfo=None)
    twice = wall.replace(tzinfo=start.tzinfo, fold=0).utcoffset() != (
        wall.replace(tzinfo=start.tzinfo, fold=1).utcoffset()
    )
    return {"start": iso(start) if twice else iso(wall), "timezone": name}


def seconds(value: Any, path: str, start: dt.datetime | None) -> float:
    """A time field as seconds from ``start``: a number of seconds, a date-time (text or
    timestamp) or a time of day ``HH:MM[:SS[.ffffff]]`` with an optional offset (on the
    start's date, or the next day when earlier than the start; without a start, from 0).

    Raises
    ------
    ModelError
        One line naming ``path``: not a time, not finite, more than
        :data:`~yardopt.model.checks.MAX_TIME` from the start, a date-time or an offset
        without a start to read it against, or a wall-clock time the start's zone skips
        or shows twice (the module docstring's rules).
    """
    offset = _seconds(value, path, start)
    finite(offset, path)
    plan_time(offset, path)
    return offset


def _seconds(value: Any, path: str, start: dt.datetime | None) -> float:
    if isinstance(value, bool):
        raise ModelError(path, f"must be a time (seconds or a date-time), got {value!r}")
    if isinstance(value, int | float):
        try:
            return float(value)
        except OverflowError:  # a whole number beyond a float's range
            raise ModelError(path, f"is more than {MAX_TIME:,.0f} s from the start") from None
    if isinstance(value, str):
        text = value.strip()
        try:
            return float(text)
        except ValueError:
            pass
        match = _TIME_OF_DAY.match(text)
        if match:
            return _time_of_day(match, value, path, start)
        try:
            value = dt.datetime.fromisoformat(text)
        except ValueError:
            raise ModelError(
                path, f"must be a time (seconds, HH:MM or a date-time), got {value!r}"
            ) from None
    if isinstance(value, dt.date) and not isinstance(value, dt.datetime):
        value = dt.datetime(value.year, value.month, value.day)
    if isinstance(value, dt.datetime):
        if start is None:
            raise ModelError(
                path, "a date-time needs the instance's start (start: 2026-05-04T06:00)"
            )
        return _between(start, value, path)
    raise ModelError(path, f"must be a time (seconds or a date-time), got {value!r}")


def _time_of_day(match: re.Match[str], value: str, path: str, start: dt.datetime | None) -> float:
    """``HH:MM[:SS[.f]][offset]`` as seconds (the microsecond the finest: whole
    microseconds over 10**6 read back the same when written as seconds)."""
    h, m, s = int(match[1]), int(match[2]), int(match[3] or 0)
    if h > 47 or m >= 60 or s >= 60:
        raise ModelError(path, f"not a time of day: {value!r}")
    fraction = match[4] or ""
    micro = round(float(f"0.{fraction}") * 1e6) if fraction else 0
    of_day = dt.timedelta(hours=h, minutes=m, seconds=s, microseconds=micro)
    offset = _offset_of(match[5], value, path)
    if offset is not None and start is None:
        raise ModelError(
            path,
            f"{value.strip()!r} has an offset, which needs the instance's start "
            "(start: 2026-05-04T06:00+02:00, or with a timezone)",
        )
    if offset is not None and start is not None and start.tzinfo is None:
        raise ModelError(path, f"{value.strip()!r} {_NO_START_OFFSET}")
    if start is None:
        return of_day.total_seconds()
    wall = start.replace(hour=0, minute=0, second=0, microsecond=0, tzinfo=None)
    if offset is not None:
        # that instant on the start's date, the next day's when before the start
        moment = wall.replace(tzinfo=offset) + of_day
        if moment < start:
            moment += _DAY
        return _between(start, moment, path)
    # on the start's wall clock (a time of day means what the clock shows)
    moment = wall + of_day
    if moment < start.replace(tzinfo=None):
        moment += _DAY
    return _between(start, moment, path)


def _offset_of(text: str | None, value: str, path: str) -> dt.timezone | None:
    """A time of day's offset (``Z``, ``+02:00``, ``+0200``, ``+02``), if it has one."""
    if not text:
        return None
    if text in ("Z", "z"):
        return dt.UTC
    digits = text[1:].replace(":", "")
    hours, minutes = int(digits[:2]), int(digits[2:] or 0)
    if hours > 23 or minutes >= 60:
        raise ModelError(path, f"not an offset from UTC: {value!r}")
    sign = -1 if text[0] == "-" else 1
    return dt.timezone(sign * dt.timedelta(hours=hours, minutes=minutes))


def _between(start: dt.datetime, moment: dt.datetime, path: str) -> float:
    """Seconds from ``start`` to ``moment`` (elapsed: across a change of the clock)."""
    if start.tzinfo is None:
        if moment.tzinfo is not None:
            # the start's wall clock is in no known zone: the offset cannot be honoured,
            # and dropping it would move the time by the offset without a word
            raise ModelError(path, f"{_shown(moment)} {_NO_START_OFFSET}")
        return _elapsed(moment - start, path)
    # far from the start, the zone conversions below may leave Python's years (1..9999)
    _elapsed(moment.replace(tzinfo=None) - start.replace(tzinfo=None), path, slack=2 * _DAY)
    if moment.tzinfo is None:
        moment = _localise(moment, start.tzinfo, path)
    else:
        _refuse_skipped(moment.replace(tzinfo=None), moment.tzinfo, path)
    # in UTC: Python subtracts two times of one zone on the wall clock, which is an
    # hour off across a change to or from summer time
    return _elapsed(moment.astimezone(dt.UTC) - start.astimezone(dt.UTC), path)


def _elapsed(delta: dt.timedelta, path: str, slack: dt.timedelta = dt.timedelta(0)) -> float:
    """``delta`` in seconds, refused beyond :data:`MAX_TIME` (plus ``slack``)."""
    value = delta.total_seconds()
    if abs(value) > MAX_TIME + slack.total_seconds():
        plan_time(value, path)
    return value


def _localise(wall: dt.datetime, tz: dt.tzinfo, path: str) -> dt.datetime:
    """The naive ``wall`` clock time in ``tz``; refused where ``tz``'s clock skips it or
    shows it twice (which of the two is meant, only an offset says)."""
    first, second = wall.replace(tzinfo=tz, fold=0), wall.replace(tzinfo=tz, fold=1)
    if first.utcoffset() == second.utcoffset():
        return first
    _refuse_skipped(wall, tz, path)
    frm, to = _jump(wall, tz)
    raise ModelError(
        path,
        f"{_shown(wall)} happens twice in {_zone_name(tz)} (the clock goes back from "
        f"{frm} to {to}): write it with its offset, {_offset_text(first)} for the first "
        f"or {_offset_text(second)} for the second",
    )


def _refuse_skipped(wall: dt.datetime, tz: dt.tzinfo, path: str) -> None:
    """Refuse ``wall`` if the clock of ``tz`` never shows it (it jumps over it)."""
    first = wall.replace(tzinfo=tz, fold=0)
    if first.utcoffset() == first.replace(fold=1).utcoffset():
        return
    if first.astimezone(dt.UTC).astimezone(tz).replace(tzinfo=None) == wall:
        return
    frm, to = _jump(wall, tz)
    raise ModelError(
        path,
        f"{_shown(wall)} does not exist in {_zone_name(tz)}: the clock jumps from {frm} "
        f"to {to} there (give a time after the jump, or with its offset)",
    )


def _jump(wall: dt.datetime, tz: dt.tzinfo) -> tuple[str, str]:
    """The change of ``tz``'s clock next to ``wall``: what the clock showed just before
    and what it shows from then (``2026-03-29 02:00`` and ``03:00``)."""
    offsets = [wall.replace(tzinfo=tz, fold=f).utcoffset() or dt.timedelta(0) for f in (0, 1)]
    low = (wall - max(offsets)).replace(tzinfo=dt.UTC)
    span = int((max(offsets) - min(offsets)).total_seconds())
    before = low.astimezone(tz).utcoffset()
    lo, hi = 0, span  # the first second from ``low`` on which the offset is another
    while lo < hi:
        mid = (lo + hi) // 2
        if (low + dt.timedelta(seconds=mid)).astimezone(tz).utcoffset() != before:
            hi = mid
        else:
            lo = mid + 1
    change = low + dt.timedelta(seconds=lo)
    after = change.astimezone(tz).utcoffset() or dt.timedelta(0)
    shown_before = (change + (before or dt.timedelta(0))).replace(tzinfo=None)
    shown_after = (change + after).replace(tzinfo=None)
    return f"{shown_before.date()} {_hm(shown_before)}", _hm(shown_after)


def _hm(moment: dt.datetime) -> str:
    return moment.strftime("%H:%M:%S" if moment.second else "%H:%M")


def _shown(moment: dt.datetime) -> str:
    """A date-time as messages show it (to the minute where that is exact)."""
    exact = moment.second == 0 and moment.microsecond == 0
    return moment.isoformat(timespec="minutes" if exact else "auto")


def _zone_name(tz: dt.tzinfo) -> str:
    return str(getattr(tz, "key", None) or tz)


def _offset_text(moment: dt.datetime) -> str:
    """``+02:00``: the offset of an aware ``moment``."""
    total = int((moment.utcoffset() or dt.timedelta(0)).total_seconds())
    sign = "-" if total < 0 else "+"
    total = abs(total)
    text = f"{sign}{total // 3600:02d}:{total % 3600 // 60:02d}"
    return text + (f":{total % 60:02d}" if total % 60 else "")


def at(start: dt.datetime, offset: float) -> dt.datetime:
    """The clock time ``offset`` seconds after ``start`` (in the start's zone; elapsed
    time, so a change to or from summer time moves the clock, not the offset)."""
    if start.tzinfo is None:
        return start + dt.timedelta(seconds=float(offset))
    return (start.astimezone(dt.UTC) + dt.timedelta(seconds=float(offset))).astimezone(start.tzinfo)


def text(offset: float) -> str:
    """A time without a start as a planner reads it: ``HH:MM:SS`` from 0 (hours run on
    past 24; blank for NaN)."""
    if offset != offset:
        return ""
    whole = round(offset)
    sign = "-" if whole < 0 else ""
    whole = abs(whole)
    return f"{sign}{whole // 3600:02d}:{whole % 3600 // 60:02d}:{whole % 60:02d}"


def iso(start: dt.datetime) -> str:
    """``start`` as instance files write it."""
    return start.isoformat(timespec="microseconds" if start.microsecond else "seconds")


#: Schedule columns (seconds) that get a clock-time twin ``<name>_clock``.
CLOCK_COLUMNS = ("release", "due", "start", "pick", "end")


def with_clock(schedule: Any, start: dt.datetime) -> Any:
    """``schedule`` (a DataFrame) with a ``<column>_clock`` date-time beside each of
    :data:`CLOCK_COLUMNS` (seconds from ``start``); blank where the time is."""
    import pandas as pd

    out = schedule.copy()
    origin = pd.Timestamp(start)
    for column in CLOCK_COLUMNS:
        if column in out:
            values = pd.to_numeric(out[column], errors="coerce")
            out[f"{column}_clock"] = origin + pd.to_timedelta(values, unit="s")
    return out
