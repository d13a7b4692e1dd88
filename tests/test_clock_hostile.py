"""Clock times against hostile input: YAML 1.1's base-60 and octal numbers in every time
field, wall-clock times the zone skips or shows twice, offsets against a start without
one, and starts (and times) outside the years a date-time can hold."""

from __future__ import annotations

import datetime as dt
import json
from pathlib import Path

import pytest

from yardopt.errors import ModelError
from yardopt.io.instance_file import (
    instance_to_dict,
    parse_instance,
    read_instance,
    write_instance,
)
from yardopt.model import clock

DATA = Path(__file__).parent / "data"
DAY = (DATA / "clock_day.yaml").read_text()  # starts 2026-05-04T06:00, Europe/Berlin
BERLIN = clock.zone("Europe/Berlin", "timezone")
SPRING = dt.datetime(2026, 3, 29, 0, 0, tzinfo=BERLIN)  # 02:00 -> 03:00
AUTUMN = dt.datetime(2026, 10, 25, 0, 0, tzinfo=BERLIN)  # 03:00 -> 02:00
NAIVE = dt.datetime(2026, 5, 4, 6, 0)
IN_UTC = NAIVE.replace(tzinfo=dt.UTC)


def _read(tmp_path: Path, text: str, suffix: str = ".yaml"):
    path = tmp_path / f"day{suffix}"
    path.write_text(text)
    return read_instance(path)


def _m3(instance):
    return instance.moves[2]


def _train(instance):
    return instance.terminal.trains[0]


M3_TIMES = "release: 900, due: 2026-05-04 06:40:00"
TRAIN_TIMES = 'arrival: "2026-05-04T06:00", departure: "07:10"'


# (where the time goes, the time as a planner types it, the field read back, its
# seconds): every time field the format has
UNQUOTED = [
    (M3_TIMES, "release: {}", "12:30", lambda i: _m3(i).release, 6.5 * 3600),
    (M3_TIMES, "release: {}", "7:05", lambda i: _m3(i).release, 3900.0),  # no leading 0
    (M3_TIMES, "release: {}", "12:30:00.25", lambda i: _m3(i).release, 6.5 * 3600 + 0.25),
    (M3_TIMES, "release: {}", "0700", lambda i: _m3(i).release, 700.0),  # not octal 448
    (M3_TIMES, "release: 900, due: {}", "13:45:00", lambda i: _m3(i).due, 7.75 * 3600),
    (M3_TIMES, "due: {}", "1:30:00+01:00", lambda i: _m3(i).due, 20.5 * 3600),
    (M3_TIMES, "not_before: {}", "07:30:15.5", lambda i: _m3(i).not_before, 5415.5),
    (TRAIN_TIMES, "arrival: {}, departure: '07:10'", "6:10", lambda i: _train(i).arrival,
     600.0),
    (TRAIN_TIMES, "arrival: 0, departure: {}", "13:45:00", lambda i: _train(i).departure,
     7.75 * 3600),
]  # fmt: skip


@pytest.mark.parametrize(("old", "new", "value", "field", "expected"), UNQUOTED)
def test_unquoted_clock_times_are_clock_times_in_every_field(
    tmp_path, old, new, value, field, expected
):
    assert old in DAY
    assert field(_read(tmp_path, DAY.replace(old, new.format(value)))) == expected
    # quoted, it reads the same
    assert field(_read(tmp_path, DAY.replace(old, new.format(f'"{value}"')))) == expected


@pytest.mark.parametrize(
    ("new", "says"),
    [
        ("release: 1:30.5", "moves[2].release: must be a time (seconds, HH:MM or a date-time), "
         "got '1:30.5'"),  # YAML 1.1's 90.5
        ("release: -1:30", "moves[2].release: must be a time"),  # YAML 1.1's -90
        ("release: 190:20:30", "moves[2].release: must be a time"),  # YAML 1.1's 685,230
        ("release: 12:75", "moves[2].release: not a time of day: '12:75'"),
        ("release: .nan", "moves[2].release: must be finite, got nan"),
        ("release: !!int 12:30", "'12:30' is not read as a number (YAML 1.1 would read it"),
        ("release: !!float 1:30.5", "not valid YAML: line 32: '1:30.5' is not read"),
        ("release: 900, weight: 020", "moves[2].weight: must be a number, got '020'"),
    ],
)  # fmt: skip
def test_what_yaml_1_1_would_turn_into_another_number_is_refused(tmp_path, new, says):
    with pytest.raises(ModelError) as caught:
        _read(tmp_path, DAY.replace("release: 900", new))
    assert says in str(caught.value) and "\n" not in str(caught.value)
    assert str(caught.value).startswith(str(tmp_path / "day.yaml"))


def test_moves_csv_times_are_clock_times(tmp_path):
    (tmp_path / "day.moves.csv").write_text(
        "id,container,from,to,release,due,not_before\n"
        "M9,C9,lane L1 x 60,lane L1 x 80,12:30,13:45:00,07:30:15.5\n"
    )
    text = DAY[: DAY.index("moves:")] + "moves_csv: day.moves.csv\n"
    move = _read(tmp_path, text).moves[0]
    assert (move.release, move.due, move.not_before) == (23400.0, 27900.0, 5415.5)


def test_json_numbers_and_texts_read_as_yaml_ones(tmp_path):
    instance = read_instance(DATA / "clock_day.yaml")
    data = instance_to_dict(instance)
    data["moves"][2]["release"] = "12:30"
    del data["moves"][2]["due"]
    data["terminal"]["trains"][0]["departure"] = "13:45:00"
    read = _read(tmp_path, json.dumps(data), ".json")
    assert (_m3(read).release, _train(read).departure) == (23400.0, 27900.0)
    data["moves"][2]["release"] = float("nan")  # Python's json writes NaN, and reads it
    with pytest.raises(ModelError, match=r"moves\[2\]\.release: must be finite, got nan$"):
        _read(tmp_path, json.dumps(data), ".json")


# ------------------------------------------------------------------ the wall clock


@pytest.mark.parametrize(
    ("value", "start", "expected"),
    [
        ("01:59", SPRING, 7140.0),
        ("03:00", SPRING, 7200.0),  # the jump: 02:00 is 03:00
        ("2026-03-29T02:30+01:00", SPRING, 9000.0),  # an instant, said with its offset
        ("02:30+02:00", AUTUMN, 9000.0),  # the first 02:30
        ("02:30+01:00", AUTUMN, 12600.0),  # the second one
        ("2026-10-25T02:30:00+01:00", AUTUMN, 12600.0),
        ("03:00", AUTUMN, 14400.0),  # the day has 25 hours
        ("07:00", NAIVE, 3600.0),
        ("2026-05-04T07:00", NAIVE, 3600.0),
        ("07:00+05:00", NAIVE.replace(tzinfo=dt.timezone(dt.timedelta(hours=2))), 22 * 3600.0),
        ("2026-05-04T07:00+05:00", IN_UTC, -4 * 3600.0),
        ("07:30Z", IN_UTC, 5400.0),
    ],
)
def test_clock_times_that_exist_once(value, start, expected):
    assert clock.seconds(value, "moves[0].release", start) == expected


@pytest.mark.parametrize(
    ("value", "start", "says"),
    [
        ("02:30", SPRING, "2026-03-29T02:30 does not exist in Europe/Berlin: the clock jumps "
         "from 2026-03-29 02:00 to 03:00 there"),
        ("2026-03-29T02:59:59", SPRING, "does not exist in Europe/Berlin"),
        (dt.datetime(2026, 3, 29, 2, 30), SPRING, "does not exist"),  # a YAML timestamp
        (dt.datetime(2026, 3, 29, 2, 30, tzinfo=BERLIN), SPRING, "does not exist"),
        ("02:30", AUTUMN, "2026-10-25T02:30 happens twice in Europe/Berlin (the clock goes "
         "back from 2026-10-25 03:00 to 02:00): write it with its offset, +02:00 for the "
         "first or +01:00 for the second"),
        ("2026-10-25T02:00", AUTUMN, "happens twice"),
        ("02:00:00.5", AUTUMN, "happens twice"),
        ("07:00+05:00", NAIVE, "'07:00+05:00' has an offset but the start has none (give "
         "start an offset or a timezone, or write the time without one)"),
        ("2026-05-04T07:00+05:00", NAIVE, "has an offset but the start has none"),
        (dt.datetime(2026, 5, 4, 7, tzinfo=dt.UTC), NAIVE, "has an offset but the start"),
        ("07:00+05:00", None, "has an offset, which needs the instance's start"),
        ("07:00+25:00", AUTUMN, "not an offset from UTC"),
        ("9999-12-31T23:59:59-14:00", AUTUMN, "is more than 1,000,000,000 s"),
        ("0001-01-01T00:00+14:00", AUTUMN, "is more than 1,000,000,000 s"),
        ("0001-01-01", NAIVE, "is more than 1,000,000,000 s"),
        ("1e400", None, "must be finite, got inf"),
        (1e300, None, "is more than 1,000,000,000 s"),
    ],
)  # fmt: skip
def test_clock_times_that_do_not_exist_once_are_refused(value, start, says):
    with pytest.raises(ModelError) as caught:
        clock.seconds(value, "moves[0].release", start)
    assert str(caught.value).startswith("moves[0].release: ")
    assert says in str(caught.value) and "\n" not in str(caught.value)


@pytest.mark.parametrize(
    ("start", "says"),
    [
        ("2026-03-29T02:30", "start: 2026-03-29T02:30 does not exist in Europe/Berlin"),
        ("2026-10-25T02:30", "start: 2026-10-25T02:30 happens twice in Europe/Berlin"),
        ("0001-01-01T00:00", "start: 0001-01-01T00:00 is not in the years 1970 to 2200"),
        ("9999-12-31T23:59", "start: 9999-12-31T23:59 is not in the years 1970 to 2200"),
        ("1969-12-31T23:59", "start: 1969-12-31T23:59 is not in the years 1970 to 2200"),
        ("2201-01-01T00:00+02:00", "start: 2201-01-01T00:00+02:00 is not in the years"),
    ],
)
def test_a_start_off_the_clock_is_one_line(tmp_path, start, says):
    with pytest.raises(ModelError) as caught:
        _read(tmp_path, DAY.replace("start: 2026-05-04T06:00", f"start: {start}"))
    assert f"day.yaml: {says}" in str(caught.value) and "\n" not in str(caught.value)


@pytest.mark.parametrize(
    ("start", "timezone"),
    [("1970-01-01T00:00", "America/New_York"), ("2200-12-31T00:00+14:00", None)],
)
def test_the_years_at_the_ends_solve_and_show_clock_times(start, timezone):
    import yardopt

    data = instance_to_dict(read_instance(DATA / "clock_day.yaml"))  # times in seconds
    data["start"], data["timezone"] = start, timezone
    instance = parse_instance(data)
    schedule = yardopt.solve(instance, "nearest").schedule
    assert schedule["end_clock"].notna().all()
    assert schedule["end_clock"].iloc[-1] == clock.at(instance.start, schedule["end"].iloc[-1])


def test_an_ambiguous_start_is_written_with_the_offset_that_picks_it(tmp_path):
    text = DAY.replace("start: 2026-05-04T06:00", "start: 2026-10-25T02:30+01:00")
    text = text.replace("2026-05-04", "2026-10-25").replace("+02:00", "+01:00")
    instance = _read(tmp_path, text)
    assert instance.start.utcoffset() == dt.timedelta(hours=1)  # the second 02:30
    data = instance_to_dict(instance)
    assert (data["start"], data["timezone"]) == ("2026-10-25T02:30:00+01:00", "Europe/Berlin")
    write_instance(instance, tmp_path / "back.yaml")
    back = read_instance(tmp_path / "back.yaml")
    assert back.start == instance.start and back.start.utcoffset() == instance.start.utcoffset()
    assert back == instance


# ------------------------------------------------------------------ the command line


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [
        ("start: 2026-05-04T06:00", "start: 0001-01-01T00:00", "day.yaml: start: "
         "0001-01-01T00:00 is not in the years 1970 to 2200 (a typing error in the year?)"),
        ("start: 2026-05-04T06:00", "start: 9999-12-31T23:59", "day.yaml: start: "
         "9999-12-31T23:59 is not in the years 1970 to 2200 (a typing error in the year?)"),
        ("release: 900", "release: 1:30.5", "day.yaml: moves[2].release: must be a time "
         "(seconds, HH:MM or a date-time), got '1:30.5'"),
        ("timezone: Europe/Berlin\n", "", "day.yaml: moves[1].release: "
         "2026-05-04T06:10:30+02:00 has an offset but the start has none"),
    ],
)  # fmt: skip
def test_validate_says_one_line_and_exits_2(tmp_path, capsys, old, new, says):
    from cli import main

    path = tmp_path / "day.yaml"
    path.write_text(DAY.replace(old, new))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and "\n" not in err
    assert "internal error" not in err


def test_validate_refuses_a_skipped_time_naming_the_field(tmp_path, capsys):
    from cli import main

    text = DAY.replace("start: 2026-05-04T06:00", "start: 2026-03-29T00:00")
    text = text.replace("2026-05-04", "2026-03-29").replace("release: 900", "release: 02:30")
    path = tmp_path / "day.yaml"
    path.write_text(text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.endswith(
        "day.yaml: moves[2].release: 2026-03-29T02:30 does not exist in Europe/Berlin: the "
        "clock jumps from 2026-03-29 02:00 to 03:00 there (give a time after the jump, or "
        "with its offset)"
    )
