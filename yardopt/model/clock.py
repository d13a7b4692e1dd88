"""Clock times: an instance's ``start`` and times given as date-times.

Inside yardopt every time is seconds from the instance's start (a float). A planner
thinks in clock times, so an instance may say when its day starts (``start:
2026-05-04T06:00``, with an offset such as ``+02:00`` or a ``timezone:
Europe/Berlin``), and every time field (releases, due times, train arrivals and
departures, event times, ``--now``) may then be given as an ISO 8601 date-time
(``2026-05-04T07:30``) or a time of day (``07:30``, on the start's date; a time of day
before the start is on the next day) instead of seconds. Schedules, work orders and
reports show clock times where the instance has a start.
"""

from __future__ import annotations

import datetime as dt
import math
import re
from typing import Any
from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

from yardopt.errors import ModelError

_TIME_OF_DAY = re.compile(r"^(\d{1,2}):(\d{2})(?::(\d{2}(?:\.\d+)?))?$")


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
    when it carries no offset of its own."""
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
    if tz is not None:
        moment = moment.replace(tzinfo=tz) if moment.tzinfo is None else moment.astimezone(tz)
    return moment


def start_of(document: Any) -> dt.datetime | None:
    """The ``start`` (and ``timezone``) of an instance file's parsed mapping, if any."""
    tz = zone(document["timezone"], "timezone") if document.get("timezone") is not None else None
    if document.get("start") is None:
        if tz is not None:
            raise ModelError("timezone", "needs start: (the date-time of the instance's time 0)")
        return None
    return parse_start(document["start"], "start", tz)


def seconds(value: Any, path: str, start: dt.datetime | None) -> float:
    """A time field as seconds from ``start``: a number of seconds, a date-time (text or
    timestamp) or a time of day ``HH:MM[:SS]`` (on the start's date, or the next day
    when earlier than the start; without a start, from 0)."""
    if isinstance(value, bool):
        raise ModelError(path, f"must be a time (seconds or a date-time), got {value!r}")
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, str):
        text = value.strip()
        try:
            return float(text)
        except ValueError:
            pass
        match = _TIME_OF_DAY.match(text)
        if match:
            h, m, s = int(match[1]), int(match[2]), float(match[3] or 0)
            if h > 47 or m >= 60 or s >= 60:
                raise ModelError(path, f"not a time of day: {value!r}")
            of_day = 3600.0 * h + 60.0 * m + s
            if start is None:
                return of_day
            # on the start's wall clock (a time of day means what the clock shows)
            midnight = start.replace(hour=0, minute=0, second=0, microsecond=0, tzinfo=None)
            moment = midnight + dt.timedelta(seconds=of_day)
            if moment < start.replace(tzinfo=None):
                moment += dt.timedelta(days=1)
            return _between(start, moment.replace(tzinfo=start.tzinfo), path)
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


def _between(start: dt.datetime, moment: dt.datetime, path: str) -> float:
    if (moment.tzinfo is None) != (start.tzinfo is None):
        # a naive time is read in the start's zone; an aware one against a naive start
        # is taken as meant for the start's wall clock
        moment = (
            moment.replace(tzinfo=start.tzinfo)
            if moment.tzinfo is None
            else moment.replace(tzinfo=None)
        )
    if start.tzinfo is not None:
        # in UTC: Python subtracts two times of one zone on the wall clock, which is an
        # hour off across a change to or from summer time
        moment, start = moment.astimezone(dt.UTC), start.astimezone(dt.UTC)
    offset = (moment - start).total_seconds()
    if not math.isfinite(offset):
        raise ModelError(path, f"not a usable date-time: {moment!r}")
    return offset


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
    return start.isoformat(timespec="seconds")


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
