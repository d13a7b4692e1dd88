"""The ``terminal`` and ``cranes`` sections read into the model: defaults, both slot
forms, train times as clock times, and errors naming the section's path."""

from __future__ import annotations

import datetime as dt

import pytest

from yardopt import Reach
from yardopt.errors import ModelError
from yardopt.io.instance_file.sections import read_crane, read_terminal

TERMINAL = {
    "rails_length": 200,
    "tracks": [
        {"id": "T1", "y": 4, "flatcars": [
            {"id": "W1", "x": 10, "length": 14, "slots": ["A", "B"], "train": "TR1"},
            {"id": "W2", "x": 30, "length": 14.6, "slots": {"A": 7.3}},
        ]},
    ],
    "lanes": [{"id": "L1", "y": 20}],
    "blocks": [{"id": "B1", "x": 50, "y": 25, "bays": 4, "rows": 3, "tiers": 2.0}],
    "trains": [{"id": "TR1", "track": "T1", "arrival": "07:00", "departure": 9000}],
}  # fmt: skip
CRANE = {
    "id": "RMG1",
    "start": {"x": 20, "y": 10},
    "gantry": {"speed": 1.92, "acceleration": 0.1},
    "trolley": {"speed": 1.67, "acceleration": 0.3},
    "hoist": {"speed_loaded": 0.5, "speed_empty": 1.0, "acceleration": 0.2},
    "travel_height": 12,
}


def test_the_terminal_section_reads_both_slot_forms_and_clock_times():
    start = dt.datetime(2026, 5, 4, 6, tzinfo=dt.UTC)
    terminal = read_terminal(TERMINAL, start)
    w1, w2 = terminal.tracks[0].flatcars
    # a list of names spreads the slots evenly over the deck
    assert [(s.id, s.offset) for s in w1.slots] == [("A", 3.5), ("B", 10.5)]
    assert [(s.id, s.offset) for s in w2.slots] == [("A", 7.3)] and w2.train is None
    assert terminal.tracks[0].deck_height == 1.2 and terminal.lanes[0].chassis_height == 1.5
    assert terminal.blocks[0].tiers == 2 and isinstance(terminal.blocks[0].tiers, int)
    assert (terminal.trains[0].arrival, terminal.trains[0].departure) == (3600.0, 9000.0)
    assert terminal.safety_distance is None and terminal.container_height == 2.591


def _wagon(slots):
    return {"id": "W", "x": 0, "length": 5, "slots": slots}


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"rails_length": None}, "terminal.rails_length: is required"),
        ({"gates": []}, "terminal.gates: unknown field"),
        ({"tracks": {}}, "terminal.tracks: must be a list, got dict"),
        ({"tracks": [{"id": "T1"}]}, "terminal.tracks[0].y: is required"),
        ({"tracks": [{"id": "T1", "y": 1, "flatcars": [_wagon(3)]}]},
         "terminal.tracks[0].flatcars[0].slots: must be a list, got int"),
        ({"tracks": [{"id": "T1", "y": 1, "flatcars": [_wagon({"A": 9})]}]},
         "terminal.tracks[0].flatcars[0].slots[0].offset: 9 m lies beyond"),
        ({"lanes": [{"id": "L1", "y": "far"}]}, "terminal.lanes[0].y: must be a number, got 'far'"),
        ({"blocks": [{"id": "B1", "x": 0, "y": 0, "bays": 1.5, "rows": 1, "tiers": 1}]},
         "terminal.blocks[0].bays: must be a whole number, got 1.5"),
        ({"trains": [{"id": "TR1", "track": "T1", "arrival": 5}]},
         "terminal.trains[0].departure: is required"),
        ({"trains": [{"id": "TR1", "track": "T1", "arrival": 500, "departure": 100}]},
         "terminal.trains[0].departure: 100 s is not after the arrival 500 s"),
        ({"safety_distance": "wide"}, "terminal.safety_distance: must be a number"),
    ],
)  # fmt: skip
def test_a_bad_terminal_section_names_the_path(changes, message):
    with pytest.raises(ModelError) as caught:
        read_terminal({**TERMINAL, **changes}, dt.datetime(2026, 5, 4, 6, tzinfo=dt.UTC))
    assert str(caught.value).startswith(message)


def test_without_a_start_a_time_of_day_is_seconds_from_0():
    with pytest.raises(ModelError, match="9000 s is not after the arrival 25200 s"):
        read_terminal(TERMINAL)


def test_a_crane_without_reach_or_start_height_gets_the_defaults():
    terminal = read_terminal(TERMINAL, dt.datetime(2026, 5, 4, 6, tzinfo=dt.UTC))
    crane = read_crane(CRANE, "cranes[0]", terminal)
    assert crane.start == (20.0, 10.0, 12.0)
    assert crane.reach == Reach(0.0, 200.0, 3.0, 34.4)
    assert crane.motion == "zv" and crane.empty_swing_limit_deg is None
    given = read_crane(
        {**CRANE, "reach": {"x": [0, 150], "y": [0, 30]}, "motion": "kinematic", "capacity": 35},
        "cranes[0]",
        terminal,
    )
    assert given.reach == Reach(0.0, 150.0, 0.0, 30.0)
    assert given.motion == "kinematic" and given.capacity == 35.0


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"hoist": None}, "cranes[2].hoist: is required"),
        ({"start": {"x": 1}}, "cranes[2].start.y: is required"),
        ({"gantry": {"speed": 1.0}}, "cranes[2].gantry.acceleration: is required"),
        ({"trolley": {"speed": 0, "acceleration": 0.3}}, "cranes[2].trolley.speed: must be > 0"),
        ({"hoist": {"speed_loaded": 1, "speed_empty": 1, "acceleration": "x"}},
         "cranes[2].hoist.acceleration: must be a number"),
        ({"reach": {"x": [0, 10, 20], "y": [0, 1]}}, "cranes[2].reach.x: must be [min, max]"),
        ({"reach": {"x": [10, 0], "y": [0, 30]}}, "cranes[2].reach.x: x range [10, 0] is empty"),
        ({"motion": 3}, "cranes[2].motion: unknown profile family '3'"),
        ({"lock_time": "slow"}, "cranes[2].lock_time: must be a number"),
        ({"hold": {}}, "cranes[2].hold: unknown field"),
    ],
)  # fmt: skip
def test_a_bad_crane_names_the_path(changes, message):
    terminal = read_terminal(TERMINAL, dt.datetime(2026, 5, 4, 6, tzinfo=dt.UTC))
    with pytest.raises(ModelError) as caught:
        read_crane({**CRANE, **changes}, "cranes[2]", terminal)
    assert str(caught.value).startswith(message)
