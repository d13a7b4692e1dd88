"""Events files read as strictly as instance files, fields an event kind does not take
refused, errors of the day after the events naming the event's row and field, and
100,000 events read and applied in linear time."""

from __future__ import annotations

import json
import time
from dataclasses import replace

import pytest

import yardopt
from tests.conftest import DATA
from yardopt.day.events import (
    Event,
    apply_events,
    as_events,
    event_from_mapping,
    events_frame,
    read_events,
)
from yardopt.errors import InvalidArgument, ModelError


@pytest.fixture(scope="module")
def day():
    return yardopt.read_instance(DATA / "day_small.yaml")


def _one_line(caught: pytest.ExceptionInfo[ModelError], *needles: str) -> str:
    message = str(caught.value)
    assert "\n" not in message and len(message) < 400, message
    for needle in needles:
        assert needle in message, message
    return message


JSON_INVALID = [
    ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
    ('[{"time": ' + "9" * 401 + ', "kind": "cancel", "move": "G1"}]', "[0].time"),
    ('[{"time": ' + "9" * 5001 + ', "kind": "cancel", "move": "G1"}]', "thousands of digits"),
    ('[{"time": 10, "time": 20, "kind": "cancel", "move": "G1"}]', "given twice"),
    ('[{"time": 10, "kind": ["cancel"], "move": "G1"}]', "[0].kind"),
    # found by tests/test_fuzz_events.py: a key with a line break made a two-line error
    ('[{"0\\n": null}]', "[0].'0\\n': unknown field"),
    ('[{"time": 10, "kind": "cancel", "move": {"id": "G1"}}]', "[0].move: must be a text"),
    ('[{"time": 10, "kind": "cancel", "move": ' + "[" * 900 + "]" * 900 + "}]", "[0].move"),
    ('[{"time": true, "kind": "cancel", "move": "G1"}]', "[0].time"),
    ('[{"time": [1], "kind": "cancel", "move": "G1"}]', "[0].time"),
    ('[{"time": 10, "kind": "cancel", "move": "' + "G" * 100_000 + '", "x": 1}]', "[0].x"),
]


@pytest.mark.parametrize(("text", "needle"), JSON_INVALID)
def test_json_events_are_read_as_strictly_as_instance_files(tmp_path, text, needle):
    path = tmp_path / "events.json"
    path.write_text(text)
    with pytest.raises(ModelError) as caught:
        read_events(path)
    _one_line(caught, str(path), needle)


CSV_INVALID = [
    ("time,kind,move,extra\n10,cancel,G1,5\n", "row 2.extra", "does not take"),
    ("time,kind,crane,at\n10,crane_up,RMG1,5\n", "row 2.at", "does not take"),
    ("time,kind,move,until\n10,move_delay,G1,5\n", "row 2.until", "does not take"),
    ("time,kind,train,at,crane\n10,train_arrival,TR01,5,RMG1\n", "row 2.crane", "does not take"),
    ("time,kind,crane,until\n10,crane_down,RMG1,1e12\n", "row 2.until", "1,000,000,000 s"),
    ("time,kind,move\n1e12,cancel,G1\n", "row 2.time", "1,000,000,000 s"),
    ("time,kind,move\n" + "9" * 401 + ",cancel,G1\n", "row 2.time", "finite"),
    ("time,kind,move,time\n10,cancel,G1,20\n", "time", "given twice"),
    ("time,kind,move\n10,cancel\n", "row 2", "a line cut short"),
    ("time,kind,move\n10,cancel,G1,x\n", "row 2", "cells"),
    ("time,kind,move\n\n\n10,cancel,G1\n10,nope,G1\n", "row 5.kind", "unknown event"),
    ("", "", "is empty"),
    ("time,kind,move\n10,cancel," + "G" * 10_000 + "X\n", "", ""),
]


@pytest.mark.parametrize(("text", "field", "problem"), CSV_INVALID)
def test_csv_events_refuse_with_file_row_and_field(tmp_path, day, text, field, problem):
    path = tmp_path / "events.csv"
    path.write_text(text)
    if not problem:  # a long id is read (and refused by the day, quoted short)
        (event,) = read_events(path)
        with pytest.raises(ModelError) as caught:
            apply_events(day, [event], 100)
        _one_line(caught, "events.csv row 2", "no move")
        return
    with pytest.raises(ModelError) as caught:
        read_events(path)
    _one_line(caught, str(path), field, problem)


def test_blank_lines_keep_the_row_numbers_of_the_file(tmp_path):
    path = tmp_path / "events.csv"
    path.write_text("time,kind,move\n\n10,cancel,G1\n")
    (event,) = read_events(path)
    assert event.source == "events.csv row 3"


def test_a_byte_order_mark_and_spaces_are_read(tmp_path):
    path = tmp_path / "events.csv"
    path.write_bytes("\ufefftime, kind ,move\n10, cancel , G1 \n".encode())
    assert read_events(path) == (Event(10, "cancel", move="G1"),)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"time": 1, "kind": "cancel", "move": "G1", "extra": 5.0}, "extra"),
        ({"time": 1, "kind": "crane_up", "crane": "RMG1", "until": 5.0}, "until"),
        ({"time": 1, "kind": "cancel", "move": "G1", "truck": "T1"}, "truck"),
        ({"time": 1e12, "kind": "cancel", "move": "G1"}, "time"),
        ({"time": 1, "kind": "crane_down", "crane": "RMG1", "until": 1e12}, "until"),
        ({"time": 1, "kind": "cancel", "move": 7}, "move"),
        ({"time": 1, "kind": "cancel", "move": "  "}, "move"),
        ({"time": "1", "kind": "cancel", "move": "G1"}, "time"),
        ({"time": 1, "kind": ["cancel"]}, "kind"),
    ],
)
def test_events_built_in_python_are_checked_the_same(kwargs, field):
    with pytest.raises(ModelError) as caught:
        Event(**kwargs)
    assert caught.value.field == field


def test_new_move_errors_of_the_day_name_the_events_row_and_field(tmp_path, day):
    taken = day.moves[0]
    rows = [
        f"10,new_move,X1,{taken.container},lane L1 x 200,block B1 bay 5 row 1 tier 3,",
        "10,new_move,X1,ABCU1234560,lane L1 x 200,block B9 bay 5 row 1 tier 3,",
        "10,new_move,X1,ABCU1234560,lane L1 x 200,block B1 bay 5 row 1 tier 3,RMG9",
    ]
    for row, field in zip(rows, ("container", "to", "cranes"), strict=True):
        path = tmp_path / "events.csv"
        path.write_text("time,kind,move,container,from,to,cranes\n" + row + "\n")
        try:
            events = read_events(path)
        except ModelError as err:  # a place the terminal lacks may be refused on reading
            assert "row 2" in str(err) and field in str(err)
            continue
        with pytest.raises(ModelError) as caught:
            apply_events(day, events, 100)
        assert caught.value.source == "events.csv row 2"
        assert caught.value.field == field


def test_a_cancelled_moves_work_order_goes_with_it(day):
    move = day.moves[0]
    with_order = replace(day, work_orders=((move.id, day.cranes[0].id),))
    state = apply_events(with_order, [Event(0, "cancel", move=move.id)], 0)
    assert state.instance.work_orders == ()


def test_as_events_takes_a_file_events_or_mappings(tmp_path, day):
    path = tmp_path / "events.json"
    rows = [{"time": 10, "kind": "cancel", "move": "G1"}]
    path.write_text(json.dumps(rows))
    event = Event(10, "cancel", move="G1")
    assert as_events(path) == as_events(str(path)) == as_events(rows) == as_events([event])
    for bad in (rows[0], 5, {event}, b"events.csv", [3]):
        with pytest.raises(InvalidArgument, match="events"):
            as_events(bad)
    with pytest.raises(ModelError, match=r"events\[1\]: move"):
        as_events([event, {"time": 1, "kind": "cancel"}])


def test_mapping_errors_name_their_source():
    with pytest.raises(ModelError) as caught:
        event_from_mapping({"time": 1, "kind": "cancel", "move": "G1", "extra": 2}, "here")
    assert str(caught.value).startswith("here: extra:")


def _many(day, n):
    """``n`` events over a day: cranes back (notes), trucks arriving by truck, trains
    leaving, and events after the re-plan."""
    trucks = [m for m in day.moves if m.truck and m.release is not None]
    train = day.terminal.trains[-1]
    crane = day.cranes[0].id
    events = []
    for i in range(n):
        t = float(i % 3000)
        if i % 4 == 0:
            events.append(Event(t, "crane_up", crane=crane))
        elif i % 4 == 1:
            m = trucks[i % len(trucks)]
            events.append(Event(t, "truck_arrival", truck=m.truck, at=m.release))
        elif i % 4 == 2:
            events.append(Event(t, "train_departure", train=train.id, at=train.departure))
        else:
            events.append(Event(5000.0 + i, "cancel", move=day.moves[0].id))
    return events


def test_reading_and_applying_is_linear(tmp_path, day):
    seconds = []
    for n in (5_000, 40_000):
        path = tmp_path / f"e{n}.csv"
        events_frame(_many(day, n)).to_csv(path, index=False)
        began = time.process_time()
        state = apply_events(day, read_events(path), 3600)
        seconds.append(time.process_time() - began)
        assert state.later == n // 4 and len(state.notes) == n // 4
    # 8 times the events: far less than 64 times the time (quadratic), with room for
    # a busy machine
    assert seconds[1] < 20 * seconds[0] + 0.5, seconds
