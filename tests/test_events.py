"""Events: reading them (one-line errors naming file, row and field) and applying them."""

from __future__ import annotations

import json

import pytest

import yardopt
from tests.conftest import DATA
from yardopt.day.events import Event, apply_events, events_frame, read_events
from yardopt.errors import ModelError


@pytest.fixture(scope="module")
def day():
    return yardopt.read_instance(DATA / "day_small.yaml")


def _truck_move(day):
    return next(m for m in day.moves if m.origin.kind == "lane" and m.truck)


def _write_csv(tmp_path, text, name="events.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_csv_and_json_read_the_same_events(tmp_path, day):
    move = _truck_move(day)
    rows = [
        {"time": 600, "kind": "truck_arrival", "move": move.id, "at": 900},
        {"time": 700, "kind": "crane_down", "crane": day.cranes[0].id, "at": 800, "until": 1400},
        {"time": 900, "kind": "train_departure", "train": "TR01", "at": 7000},
    ]
    csv = _write_csv(tmp_path, events_frame([Event(**r) for r in rows]).to_csv(index=False))
    js = tmp_path / "events.json"
    js.write_text(json.dumps(rows))
    assert read_events(csv) == read_events(js)
    assert [e.kind for e in read_events(csv)] == ["truck_arrival", "crane_down", "train_departure"]
    assert read_events(csv)[0].source == "events.csv row 2"


def test_new_move_event_round_trips_through_a_table(tmp_path, day):
    text = (
        "time,kind,move,container,from,to,release\n"
        "1000,new_move,X1,ABCU1234560,lane L1 x 200,block B1 bay 5 row 1 tier 3,1200\n"
    )
    (event,) = read_events(_write_csv(tmp_path, text))
    assert event.new is not None and event.new.id == "X1" and event.new.release == 1200
    again = _write_csv(tmp_path, events_frame([event]).to_csv(index=False), "again.csv")
    assert read_events(again)[0].new == event.new


INVALID = [
    ("time,kind\n10,explode\n", "row 2.kind", "unknown event"),
    ("time,kind,move\n,cancel,G1\n", "row 2.time", "is required"),
    ("time,kind,move\nsoon,cancel,G1\n", "row 2.time", "must be a time"),
    ("time,kind,move\n-5,cancel,G1\n", "row 2.time", ">= 0"),
    ("time,kind,crane\n10,crane_down,RMG1\n", "row 2.until", "is required"),
    ("time,kind,crane,at,until\n10,crane_down,RMG1,50,40\n", "row 2.until", "not after"),
    ("time,kind,train\n10,train_arrival,TR01\n", "row 2.at", "is required"),
    ("time,kind,move,truck\n10,truck_arrival,G1,T1\n", "row 2.move", "one of them"),
    ("time,kind,move,colour\n10,cancel,G1,red\n", "row 2.colour", "unknown field"),
    ("time,kind,move,weight\n10,cancel,G1,20\n", "row 2.weight", "only a new_move"),
    ("time,kind,move,extra\n10,move_delay,G1,inf\n", "row 2.extra", "finite"),
]


@pytest.mark.parametrize(("text", "field", "problem"), INVALID)
def test_invalid_events_name_file_row_and_field(tmp_path, text, field, problem):
    path = _write_csv(tmp_path, text)
    with pytest.raises(ModelError) as caught:
        read_events(path)
    message = str(caught.value)
    assert "\n" not in message and str(path) in message
    assert field in message and problem in message


@pytest.mark.parametrize(
    ("name", "content", "problem"),
    [
        ("e.json", "{not json", "not valid JSON"),
        ("e.json", '{"time": 1}', "JSON list"),
        ("e.json", "[3]", "must be an object"),
        ("e.txt", "time,kind\n", ".csv or .json"),
    ],
)
def test_unreadable_event_files(tmp_path, name, content, problem):
    path = tmp_path / name
    path.write_text(content)
    with pytest.raises(ModelError, match=problem):
        read_events(path)


def test_missing_file():
    with pytest.raises(ModelError, match="no such file"):
        read_events("/nonexistent/events.csv")


def test_events_after_now_are_not_applied(day):
    move = _truck_move(day)
    late = Event(5000, "cancel", move=move.id)
    state = apply_events(day, [late], now=4000)
    assert move.id in {m.id for m in state.instance.moves} and state.later == 1
    state = apply_events(day, [late], now=5000)
    assert move.id not in {m.id for m in state.instance.moves}
    assert state.cancelled == (move.id,)


def test_truck_arrival_moves_the_release_and_a_train_its_window(day):
    move = _truck_move(day)
    train = day.terminal.trains[0]
    events = [
        Event(100, "truck_arrival", move=move.id, at=float(move.release) + 900),
        Event(100, "train_departure", train=train.id, at=train.departure + 600),
    ]
    state = apply_events(day, events, now=100)
    moved = state.instance.moves[state.instance.move_index(move.id)]
    assert moved.release == pytest.approx(float(move.release) + 900)
    assert state.instance.terminal.trains[0].departure == pytest.approx(train.departure + 600)


def test_a_truck_after_its_train_leaves_drops_the_move_with_a_note(day):
    move = next(m for m in day.moves if m.origin.kind == "lane" and m.destination.kind == "flatcar")
    train = day.terminal.train_at(move.destination)
    event = Event(0, "truck_arrival", move=move.id, at=train.departure + 60)
    state = apply_events(day, [event], 0)
    assert move.id not in {m.id for m in state.instance.moves}
    assert move.id in state.cancelled
    assert any(move.id in note and "rebook" in note for note in state.notes)


def test_crane_outage_ends_early_when_the_crane_is_back(day):
    crane = day.cranes[0].id
    events = [
        Event(100, "crane_down", crane=crane, until=2000),
        Event(900, "crane_up", crane=crane),
    ]
    state = apply_events(day, events, now=1000)
    assert state.outages == ((crane, 100.0, 900.0),)


@pytest.mark.parametrize(
    ("event", "field"),
    [
        (Event(0, "cancel", move="NOPE"), "move"),
        (Event(0, "train_arrival", train="NOPE", at=10), "train"),
        (Event(0, "crane_down", crane="NOPE", until=10), "crane"),
        (Event(0, "truck_arrival", truck="NOPE"), "truck"),
    ],
)
def test_events_naming_what_the_day_lacks(day, event, field):
    with pytest.raises(ModelError, match=field):
        apply_events(day, [event], 0)


def test_delays_add_up(day):
    move = day.moves[0].id
    events = [
        Event(10, "move_delay", move=move, extra=30),
        Event(20, "move_delay", move=move, extra=15),
    ]
    assert apply_events(day, events, 50).delays == {move: 45.0}
