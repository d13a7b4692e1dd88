"""The terminal's layout: what its parts refuse, where a place is in space, and which
train a wagon belongs to."""

from __future__ import annotations

import dataclasses

import pytest

from yardopt import Block, Flatcar, Lane, ModelError, Place, Slot, Terminal, Track, Train
from yardopt.model.terminal import CHASSIS_HEIGHT, CONTAINER_HEIGHT, DECK_HEIGHT


def _car(ident="W1", x=10.0, length=14.6, train=None):
    return Flatcar(ident, x, length, (Slot("A", 3.0), Slot("B", 11.0)), train)


def _terminal(**changes):
    base = Terminal(
        rails_length=200.0,
        tracks=(Track("T1", y=4.0, flatcars=(_car("W1", train="TR1"), _car("W2", x=30.0))),),
        lanes=(Lane("L1", y=20.0),),
        blocks=(Block("B1", x=50.0, y=25.0, bays=4, rows=3, tiers=2),),
        trains=(Train("TR1", "T1", 100.0, 900.0),),
    )
    return dataclasses.replace(base, **changes)


def test_defaults_are_the_standard_heights():
    assert Track("T1", y=0.0).deck_height == DECK_HEIGHT == 1.2
    assert Lane("L1", y=0.0).chassis_height == CHASSIS_HEIGHT == 1.5
    assert Terminal(rails_length=10.0).container_height == CONTAINER_HEIGHT == 2.591


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("flatcar W1 slot A", (13.0, 4.0, 1.2 + 2.591)),
        ("flatcar W2 slot B", (41.0, 4.0, 1.2 + 2.591)),
        ("lane L1 x 40", (40.0, 20.0, 1.5 + 2.591)),
        ("block B1 bay 2 row 3 tier 1", (50.0 + 1.5 * 6.5, 25.0 + 2.5 * 2.8, 2.591)),
        ("point x 1 y 2 z 3", (1.0, 2.0, 3.0)),
    ],
)
def test_locate_gives_the_spreader_where_it_engages_the_box(text, expected):
    assert _terminal().locate(Place.parse(text)) == pytest.approx(expected)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("flatcar W9 slot A", "no flatcar 'W9' in the terminal"),
        ("flatcar W1 slot C", "flatcar W1 has no slot 'C' (A, B)"),
        ("lane L2 x 4", "no truck lane 'L2' in the terminal"),
        ("lane L1 x 250", "x = 250 m lies off the rails (0 to 200 m)"),
        ("block B2 bay 1 row 1 tier 1", "no yard block 'B2' in the terminal"),
        ("block B1 bay 5 row 1 tier 1", "block B1 has bays 1 to 4, got 5"),
        ("block B1 bay 1 row 1 tier 3", "block B1 has tiers 1 to 2, got 3"),
    ],
)
def test_locate_refuses_places_the_terminal_lacks(text, message):
    with pytest.raises(ModelError) as caught:
        _terminal().locate(Place.parse(text))
    assert str(caught.value) == message


def test_a_wagon_knows_its_train_and_track():
    terminal = _terminal()
    assert terminal.train_at(Place.parse("flatcar W1 slot A")).id == "TR1"
    assert terminal.train_at(Place.parse("flatcar W2 slot A")) is None
    assert terminal.train_at(Place.parse("lane L1 x 3")) is None
    assert terminal.track_at(Place.parse("flatcar W2 slot B")) == "T1"
    assert terminal.track_at(Place.parse("flatcar W9 slot B")) is None


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"rails_length": 0.0}, "rails_length: must be > 0, got 0"),
        ({"rails_length": 2e4}, "rails_length: 20000 m is outside what a terminal has"),
        ({"safety_distance": -1.0}, "safety_distance: must be >= 0"),
        ({"container_height": 0.0}, "container_height: must be > 0"),
        ({"tracks": (Track("T1", 1.0), Track("T1", 5.0))}, "tracks[1].id: id 'T1' is used twice"),
        ({"lanes": (Lane("L1", 1.0), Lane("L1", 5.0))}, "lanes[1].id: id 'L1' is used twice"),
        (
            {
                "tracks": (
                    Track("T1", 1.0, flatcars=(_car("W1"),)),
                    Track("T2", 5.0, flatcars=(_car("W1"),)),
                )
            },
            "tracks[1].flatcars[0].id: flatcar id 'W1' is used twice",
        ),
        (
            {"tracks": (Track("T1", 1.0, flatcars=(_car("W1", x=190.0),)),), "trains": ()},
            "tracks[0].flatcars[0].x: flatcar W1 ends at 204.6 m, beyond the rails (200 m)",
        ),
        (
            {"blocks": (Block("B1", x=180.0, y=25.0, bays=4, rows=1, tiers=1),)},
            "blocks[0].bays: block B1 ends at 206 m, beyond the rails (200 m)",
        ),
        ({"trains": (Train("TR1", "T9", 0.0, 10.0),)}, "trains[0].track: no track 'T9'"),
        ({"trains": ()}, "tracks[0].flatcars[0].train: no train 'TR1'"),
        (
            {
                "tracks": (Track("T1", 1.0, flatcars=(_car("W1", train="TR1"),)), Track("T2", 5.0)),
                "trains": (Train("TR1", "T2", 0.0, 10.0),),
            },
            "tracks[0].flatcars[0].train: train TR1 stands on track T2, not T1",
        ),
        (
            {
                "tracks": (
                    Track(
                        "T1", 1.0, flatcars=(_car("W1", train="A"), _car("W2", x=20.0, train="B"))
                    ),
                ),
                "trains": (Train("A", "T1", 0.0, 100.0), Train("B", "T1", 50.0, 200.0)),
            },
            "tracks[0]: trains A and B stand on the same stretch of track T1 at the same time",
        ),
    ],
)
def test_terminal_refuses_a_layout_that_cannot_be(changes, message):
    with pytest.raises(ModelError) as caught:
        _terminal(**changes)
    assert str(caught.value).startswith(message)


def test_two_trains_may_share_a_stretch_one_after_the_other():
    terminal = _terminal(
        tracks=(Track("T1", 1.0, flatcars=(_car("W1", train="A"), _car("W2", x=20.0, train="B"))),),
        trains=(Train("A", "T1", 0.0, 100.0), Train("B", "T1", 100.0, 200.0)),
    )
    assert [t.id for t in terminal.trains] == ["A", "B"]


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: Slot("A", -1.0), "offset: must be >= 0"),
        (lambda: Flatcar("W1", 0.0, 10.0, ()), "slots: a flatcar needs at least one slot"),
        (lambda: Flatcar("W1", 0.0, 10.0, (Slot("A", 11.0),)), "slots[0].offset: 11 m lies beyond"),
        (lambda: Flatcar("W1", 0.0, 10.0, (Slot("A", 1.0), Slot("A", 2.0))), "slots[1].id: id 'A'"),
        (lambda: Flatcar("W1", 0.0, 10.0, (Slot("A", 1.0),), "T R"), "train: must not contain"),
        (lambda: Train("TR1", "T1", 50.0, 50.0), "departure: 50 s is not after the arrival 50 s"),
        (lambda: Train("TR1", "T1", 0.0, 2e9), "departure: 2e+09 s is more than"),
        (lambda: Track("T1", float("inf")), "y: must be finite"),
        (lambda: Lane("L1", 1.0, chassis_height=-1.0), "chassis_height: must be >= 0"),
        (lambda: Block("B1", 0.0, 0.0, bays=0, rows=1, tiers=1), "bays: must be a whole number"),
        (lambda: Block("B1", 0.0, 0.0, 1, 1, 1, row_pitch=0.0), "row_pitch: must be > 0"),
    ],
)
def test_layout_parts_refuse_bad_fields(build, message):
    with pytest.raises(ModelError) as caught:
        build()
    assert str(caught.value).startswith(message)


def test_flatcar_finds_its_slots():
    car = _car()
    assert car.slot("B") == Slot("B", 11.0)
    assert car.slot("C") is None
