"""Clock times: an instance's start, times as date-times or times of day."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import yardopt
from yardopt.errors import ModelError
from yardopt.io.instance_file import instance_to_dict, parse_instance
from yardopt.model import clock

DATA = Path(__file__).parent / "data"
BERLIN = clock.zone("Europe/Berlin", "timezone")
START = dt.datetime(2026, 5, 4, 6, 0, tzinfo=BERLIN)


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (90, 90.0),
        ("90.5", 90.5),
        ("06:05", 300.0),
        ("06:05:30", 330.0),
        ("05:00", 23 * 3600.0),  # before the start: the next morning
        ("2026-05-04T07:00", 3600.0),
        ("2026-05-04T07:00+02:00", 3600.0),
        ("2026-05-04T05:00Z", 3600.0),  # 05:00 UTC is 07:00 in Berlin (summer time)
        (dt.datetime(2026, 5, 5, 6, 0), 86400.0),
        ("2026-05-03T06:00", -86400.0),
    ],
)
def test_seconds_from_the_start(value, expected):
    assert clock.seconds(value, "f", START) == pytest.approx(expected)


def test_summer_time_ends_inside_a_day():
    start = dt.datetime(2026, 10, 25, 0, 0, tzinfo=BERLIN)  # clocks go back at 03:00
    assert clock.seconds("2026-10-25T12:00", "f", start) == 13 * 3600.0


@pytest.mark.parametrize(
    ("value", "start", "says"),
    [
        ("7 o'clock", START, "must be a time"),
        ("25:99", START, "not a time of day"),
        ("2026-05-04T07:00", None, "needs the instance's start"),
        (True, START, "must be a time"),
        ([1], START, "must be a time"),
    ],
)
def test_bad_times_are_one_line_errors(value, start, says):
    with pytest.raises(ModelError, match=says) as err:
        clock.seconds(value, "moves[0].release", start)
    assert "moves[0].release" in str(err.value) and "\n" not in str(err.value)


def test_unknown_time_zone_is_named():
    with pytest.raises(ModelError, match="unknown time zone 'Mars/Olympus'"):
        clock.zone("Mars/Olympus", "timezone")


@given(st.floats(min_value=-86400 * 30, max_value=86400 * 400, allow_nan=False))
def test_clock_text_round_trips(offset):
    shown = clock.at(START, offset).isoformat()
    assert clock.seconds(shown, "f", START) == pytest.approx(offset, abs=1e-5)


def test_instance_file_with_clock_times_reads_and_writes_back():
    instance = yardopt.read_instance(DATA / "clock_day.yaml")
    assert instance.start == START
    assert [m.release for m in instance.moves] == [300.0, 630.0, 900.0]
    assert instance.moves[2].due == 2400.0
    train = instance.terminal.trains[0]
    assert (train.arrival, train.departure) == (0.0, 4200.0)
    data = instance_to_dict(instance)
    assert (data["start"], data["timezone"]) == ("2026-05-04T06:00:00", "Europe/Berlin")
    assert parse_instance(data) == instance


def test_timezone_needs_a_start():
    data = instance_to_dict(yardopt.read_instance(DATA / "small.yaml"))
    data["timezone"] = "Europe/Berlin"
    with pytest.raises(ModelError, match="timezone: needs start"):
        parse_instance(data)


def test_schedule_and_work_orders_in_clock_time():
    from yardopt.report import work_orders

    instance = yardopt.read_instance(DATA / "clock_day.yaml")
    result = yardopt.solve(instance, "nearest")
    schedule = result.schedule
    for column in clock.CLOCK_COLUMNS:
        seconds = schedule[column].dropna()
        clocks = schedule[f"{column}_clock"].dropna()
        assert list(clocks) == [clock.at(START, s) for s in seconds]
    orders = work_orders(result, instance)["RMG1"]
    first = schedule.sort_values("seq").iloc[0]
    assert orders["start"].iloc[0] == clock.at(START, first["pick"]).strftime("%H:%M:%S")
    assert set(orders["track"]) <= {"T1", ""} and "T1" in set(orders["track"])


def test_no_start_no_clock_columns():
    result = yardopt.solve(yardopt.read_instance(DATA / "small.yaml"), "nearest")
    assert not any(c.endswith("_clock") for c in result.schedule.columns)


def test_time_of_day_reads_the_wall_clock_on_a_summer_time_day():
    start = dt.datetime(2026, 3, 29, 0, 0, tzinfo=BERLIN)  # 02:00 -> 03:00
    assert clock.seconds("04:00", "f", start) == 3 * 3600.0


def test_replan_with_clock_times(tmp_path):
    from cli import main

    day = str(DATA / "clock_day.yaml")
    plan, new = tmp_path / "plan.csv", tmp_path / "new.csv"
    assert main(["solve", day, "--out", str(plan), "-q"]) == 0
    events = tmp_path / "events.csv"
    events.write_text("time,kind,move\n2026-05-04T06:04,cancel,M3\n")
    args = ["replan", day, "--plan", str(plan), "--events", str(events), "--out", str(new)]
    assert main([*args, "--now", "06:05", "-q"]) == 0
    import pandas as pd

    schedule = pd.read_csv(new)
    assert "M3" not in set(schedule["move"]) and len(schedule) == 2
    assert schedule["pick_clock"].str.startswith("2026-05-04 06:").all()
    assert main([*args, "--now", "noon", "-q"]) == 2


@pytest.mark.parametrize(
    ("offset", "shown"),
    [(0, "00:00:00"), (3725.4, "01:02:05"), (90000, "25:00:00"), (-61, "-00:01:01"),
     (float("nan"), "")],
)  # fmt: skip
def test_times_without_a_start_read_from_zero(offset, shown):
    assert clock.text(offset) == shown
