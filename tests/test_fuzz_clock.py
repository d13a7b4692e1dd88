"""Hypothesis over clock times: any text (or value) in any time field gives seconds in
range or a one-line ModelError naming the field, never another exception; valid clock
times, with and without offsets, in zones drawn from the system's, read as the instant
they name (or are refused where the zone's clock shows them twice); and an instance file
with clock times, read, written and read back, keeps every time to the microsecond."""

from __future__ import annotations

import datetime as dt
import json
import re
import zoneinfo
from pathlib import Path

import pandas as pd
import pytest
import yaml
from hypothesis import HealthCheck, assume, event, example, given, settings
from hypothesis import strategies as st

from yardopt.errors import ModelError
from yardopt.io.instance_file import (
    instance_to_dict,
    parse_instance,
    read_instance,
    write_instance,
)
from yardopt.model import clock
from yardopt.model.checks import MAX_TIME

DATA = Path(__file__).parent / "data"
#: Every time field an instance file, an events file and the command line have.
FIELDS = (
    "moves[0].release",
    "moves[0].due",
    "moves[0].not_before",
    "terminal.trains[0].arrival",
    "terminal.trains[0].departure",
    "time",
    "at",
    "until",
    "--now",
)
#: Zones whose clocks change oddly: by half an hour, backwards in winter (Dublin's
#: summer time is its standard time), by a day (Apia), at midnight, by two hours (Troll).
ODD = (
    "Europe/Berlin",
    "America/New_York",
    "Australia/Lord_Howe",
    "Europe/Dublin",
    "Africa/Casablanca",
    "Pacific/Apia",
    "Pacific/Kiritimati",
    "Asia/Kathmandu",
    "America/St_Johns",
    "Antarctica/Troll",
    "America/Santiago",
    "UTC",
)
#: A sample of the system's zones (every 15th, and the odd ones): all ~600 would only be
#: slower, not more thorough.
ZONES = sorted(set(sorted(zoneinfo.available_timezones())[::15]) | set(ODD))


def _changes(name: str, year: int) -> list[dt.datetime]:
    """The wall-clock times (naive) at which ``name``'s clock changes in ``year``."""
    tz = zoneinfo.ZoneInfo(name)
    out, hour = [], dt.timedelta(hours=1)
    moment = dt.datetime(year, 1, 1, tzinfo=dt.UTC)
    before = moment.astimezone(tz).utcoffset()
    while moment.year == year:
        moment += hour
        now = moment.astimezone(tz).utcoffset()
        if now != before:
            out.append((moment - hour).astimezone(tz).replace(tzinfo=None))
            before = now
    return out


#: Starts a few hours before a change of the clock, where skipped and doubled times lie.
CHANGES = [(name, wall) for name in ODD for wall in _changes(name, 2026)]


@st.composite
def starts(draw: st.DrawFn) -> dt.datetime | None:
    """None, a naive start, one with a fixed offset, or one in a zone (often just before
    its clock changes)."""
    kind = draw(st.sampled_from(["none", "naive", "fixed", "zone", "change"]))
    if kind == "none":
        return None
    if kind == "change":
        name, wall = draw(st.sampled_from(CHANGES))
        wall -= dt.timedelta(minutes=draw(st.integers(0, 6 * 60)))
        tz: dt.tzinfo | None = zoneinfo.ZoneInfo(name)
    else:
        wall = draw(st.datetimes(dt.datetime(1970, 1, 2), dt.datetime(2199, 12, 30)))
        minutes = draw(st.integers(-14 * 60, 14 * 60))
        tz = {"naive": None, "fixed": dt.timezone(dt.timedelta(minutes=minutes))}.get(
            kind, zoneinfo.ZoneInfo(draw(st.sampled_from(ZONES)))
        )
    try:
        return clock.parse_start(wall.isoformat(), "start", tz)
    except ModelError:  # skipped or doubled there: drawn again
        assume(False)
        raise


def micros_between(low_hours: int, high_hours: int) -> st.SearchStrategy[int]:
    """A time in microseconds between two whole hours, drawn by its parts (Hypothesis
    draws a wide integer mostly small: a change of the clock hours away would be missed)."""
    return st.builds(
        lambda h, m, s, us: ((h * 60 + m) * 60 + s) * 10**6 + us,
        st.integers(low_hours, high_hours - 1),
        st.integers(0, 59),
        st.integers(0, 59),
        st.one_of(st.just(0), st.integers(0, 999_999)),
    )


def _one_line(err: ModelError, field: str) -> None:
    assert str(err).startswith(f"{field}: ") and "\n" not in str(err)


TIMEISH = st.text(alphabet="0123456789:+-.TZ zWe", max_size=30)
VALUES = st.one_of(
    st.text(max_size=40),
    TIMEISH,
    st.from_regex(
        r"\A[0-9]{1,3}:[0-9]{1,3}(:[0-9]{1,3}(\.[0-9]{0,9})?)?([+-][0-9]{2}:?[0-9]{2}|Z)?\Z"
    ),
    st.floats(),
    st.integers(min_value=-(10**400), max_value=10**400),
    st.booleans(),
    st.none(),
    st.datetimes(),
    st.datetimes(timezones=st.sampled_from([zoneinfo.ZoneInfo(z) for z in ZONES])),
    st.dates(),
    st.lists(st.integers(), max_size=2),
)


@settings(max_examples=400, deadline=None)
@given(value=VALUES, start=starts(), field=st.sampled_from(FIELDS))
def test_any_value_is_seconds_in_range_or_one_line(value, start, field):
    try:
        seconds = clock.seconds(value, field, start)
    except ModelError as err:
        _one_line(err, field)
        event("refused")
        return
    event("read")
    assert isinstance(seconds, float) and abs(seconds) <= MAX_TIME


@settings(max_examples=200, deadline=None)
@given(value=VALUES, tz=st.sampled_from([None, *ZONES]))
# the first instant of 1970 an hour east of the instance's zone is 1969 there (found by CI)
@example(
    value=dt.datetime(1970, 1, 1, tzinfo=zoneinfo.ZoneInfo("Africa/Kinshasa")), tz="Africa/Abidjan"
)
def test_any_start_is_a_date_time_in_range_or_one_line(value, tz):
    try:
        start = clock.parse_start(value, "start", None if tz is None else zoneinfo.ZoneInfo(tz))
    except ModelError as err:
        _one_line(err, "start")
        return
    assert clock.FIRST_YEAR <= start.replace(tzinfo=None).year <= clock.LAST_YEAR
    clock.with_clock(pd.DataFrame({"end": [0.0, MAX_TIME]}), start)  # pandas holds it


def _twice(wall: dt.datetime, tz: dt.tzinfo | None) -> bool:
    """Whether the clock of ``tz`` shows ``wall`` twice (the hour summer time ends)."""
    if tz is None:
        return False
    first = wall.replace(tzinfo=tz, fold=0)  # a time from astimezone may carry fold=1
    return first.utcoffset() != first.replace(fold=1).utcoffset()


def _forms(start: dt.datetime | None, micros: int) -> list[tuple[str, bool]]:
    """The ways a planner may write the time ``micros`` after ``start``, each with
    whether it is written without an offset in a zone (so a doubled time is refused)."""
    offset = micros / 1e6
    if start is None:
        if micros < 0 or micros >= 48 * 3600 * 10**6:
            return []
        return [(_of_day(dt.timedelta(0), offset), True)]
    moment = clock.at(start, offset)
    wall = moment.replace(tzinfo=None)
    forms = [(wall.isoformat(), True)]
    if moment.tzinfo is not None:
        forms.append((moment.isoformat(), False))
    days = (wall.date() - start.date()).days
    if micros >= 0 and days in (0, 1):
        of_day = _of_day(wall - dt.datetime.combine(wall.date(), dt.time()), days * 86400)
        forms.append((of_day, True))
        if moment.tzinfo is not None:
            forms.append((of_day + _offset(moment), False))
    return forms


def _offset(moment: dt.datetime) -> str:
    """``+05:45``: ``moment``'s offset as a time of day carries it."""
    minutes = round((moment.utcoffset() or dt.timedelta(0)).total_seconds() / 60)
    sign = "-" if minutes < 0 else "+"
    return f"{sign}{abs(minutes) // 60:02d}:{abs(minutes) % 60:02d}"


def _of_day(since_midnight: dt.timedelta, extra: float) -> str:
    """``HH:MM:SS.ffffff`` of ``since_midnight`` plus ``extra`` seconds (hours past 24)."""
    total = round((since_midnight.total_seconds() + extra) * 10**6)
    seconds, micro = divmod(total, 10**6)
    return f"{seconds // 3600:02d}:{seconds % 3600 // 60:02d}:{seconds % 60:02d}.{micro:06d}"


@settings(max_examples=400, deadline=None)
@given(
    start=starts(),
    micros=st.one_of(
        micros_between(-72, 72), micros_between(0, 8)
    ),  # 8 h: across the start's change
)
def test_valid_clock_times_read_as_the_instant_they_name(start, micros):
    expected = micros / 1e6
    for text, wall_clock in _forms(start, micros):
        zone = None if start is None else start.tzinfo
        wall = clock.at(start, expected).replace(tzinfo=None) if start is not None else None
        if wall_clock and wall is not None and _twice(wall, zone):
            event("a wall-clock time shown twice, refused")
            with pytest.raises(ModelError, match=r"happens twice .* write it with its offset"):
                clock.seconds(text, "moves[0].release", start)
            continue
        assert clock.seconds(text, "moves[0].release", start) == expected, text


# ------------------------------------------------------------------ a file and back


def _day_without_times() -> dict:
    data = instance_to_dict(read_instance(DATA / "clock_day.yaml"))
    for move in data["moves"]:
        for key in ("release", "due", "not_before"):
            move.pop(key, None)
    return data


DAY = _day_without_times()
#: (the list it is in, the entry, the field) for every time field of an instance file.
SLOTS = (
    (("moves",), 2, "release"),
    (("moves",), 2, "due"),
    (("moves",), 2, "not_before"),
    (("terminal", "trains"), 0, "arrival"),
    (("terminal", "trains"), 0, "departure"),
)


@st.composite
def days(draw: st.DrawFn) -> tuple[dict, list[float]]:
    """A day's mapping with every time field a clock time (in a form drawn for each), and
    the seconds each should read as."""
    start = draw(starts())
    assume(start is not None)
    pairs = st.lists(st.one_of(micros_between(0, 48), micros_between(0, 8)), min_size=2, max_size=2,
                     unique=True)  # fmt: skip
    release, due = sorted(draw(pairs))
    arrival, departure = sorted(draw(pairs))
    not_before = draw(micros_between(0, 48))
    micros = [release, due, not_before, arrival, departure]
    data = json.loads(json.dumps(DAY))
    data.pop("timezone")
    data.update(clock.start_fields(start))
    for (keys, index, key), value in zip(SLOTS, micros, strict=True):
        wall = clock.at(start, value / 1e6).replace(tzinfo=None)
        forms = [t for t, bare in _forms(start, value) if not (bare and _twice(wall, start.tzinfo))]
        entry = data
        for k in keys:
            entry = entry[k]
        entry[index][key] = draw(st.sampled_from(forms))
    return data, [m / 1e6 for m in micros]


def _times(instance) -> list[float]:
    move, train = instance.moves[2], instance.terminal.trains[0]
    return [move.release, move.due, move.not_before, train.arrival, train.departure]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(day=days(), suffix=st.sampled_from([".yaml", ".json"]))
def test_clock_times_written_and_read_back_keep_their_seconds(tmp_path_factory, day, suffix):
    data, expected = day
    folder = tmp_path_factory.mktemp("day")
    path = folder / f"clock{suffix}"
    if suffix == ".json":
        path.write_text(json.dumps(data))
    else:  # clock times unquoted, as a planner types them
        text = yaml.safe_dump(data, sort_keys=False)
        path.write_text(re.sub(r"'([0-9][0-9:T.+\-]*)'", r"\1", text))
    first = read_instance(path)
    assert _times(first) == expected
    for written in (".yaml", ".json"):
        write_instance(first, folder / f"back{written}")
        back = read_instance(folder / f"back{written}")
        assert _times(back) == expected
        assert back.start == first.start and back.start.utcoffset() == first.start.utcoffset()
        assert back == first
    assert parse_instance(instance_to_dict(first)) == first
