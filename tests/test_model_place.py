"""Places: their text and mapping forms, and the places they refuse."""

from __future__ import annotations

import pytest

from yardopt import ModelError, Place
from yardopt.model.place import PLACE_ROLE


@pytest.mark.parametrize(
    ("text", "kind", "coords"),
    [
        ("flatcar W07 slot A", "flatcar", {"ref": "W07", "slot": "A"}),
        ("lane L1 x 132.5", "lane", {"ref": "L1", "x": 132.5}),
        ("block B1 bay 3 row 2 tier 1", "block", {"ref": "B1", "bay": 3, "row": 2, "tier": 1}),
        ("point x 10 y 5 z 4.1", "point", {"x": 10.0, "y": 5.0, "z": 4.1}),
    ],
)
def test_place_text_round_trips(text, kind, coords):
    place = Place.parse(text)
    assert place.kind == kind
    for key, value in coords.items():
        assert getattr(place, key) == value
    assert Place.parse(place.label) == place


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("", "must not be empty"),
        ("crane RMG1", "unknown place kind"),
        ("flatcar", "needs a flatcar id"),
        ("flatcar W01", "needs 'slot'"),
        ("lane L1 x", "key value"),
        ("lane L1 x far", "must be a number"),
        ("block B1 bay 0 row 1 tier 1", "whole number >= 1"),
        ("lane L1 slot A", "takes x, not 'slot'"),
    ],
)
def test_bad_place_texts(text, fragment):
    with pytest.raises(ModelError, match=fragment):
        Place.parse(text)


def test_text_form_reads_kind_and_keys_in_any_case():
    assert Place.parse("LANE L1 X 5") == Place("lane", "L1", x=5.0)
    assert Place.parse("block B1 tier 2 row 1 bay 4") == Place("block", "B1", bay=4, row=1, tier=2)


def test_a_place_that_is_not_a_text_is_refused():
    with pytest.raises(ModelError, match="must be a text like 'flatcar W07 slot A', got 7"):
        Place.parse(7)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("data", "expected"),
    [
        ({"flatcar": "W07", "slot": "A"}, Place("flatcar", "W07", slot="A")),
        ({"flatcar": 7, "slot": 2}, Place("flatcar", "7", slot="2")),
        ({"lane": "L1", "x": 40}, Place("lane", "L1", x=40)),
        (
            {"block": "B1", "bay": 1, "row": 2, "tier": 3},
            Place("block", "B1", bay=1, row=2, tier=3),
        ),
        ({"x": 1.0, "y": 2.0, "z": 3.0}, Place("point", x=1.0, y=2.0, z=3.0)),
    ],
)
def test_mapping_form(data, expected):
    assert Place.from_mapping(data) == expected


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"flatcar": "W1", "lane": "L1"}, "a place names one of flatcar, lane, block"),
        (
            {"lane": "L1", "x": 4, "slot": "A"},
            "slot: unknown field for a lane place (allowed: lane, x)",
        ),
        ({"x": 1, "y": 2, "z": 3, "bay": 1}, "bay: unknown field for a point place"),
        ({"lane": "L1"}, "x: a lane place needs 'x'"),
    ],
)
def test_bad_mappings(data, message):
    with pytest.raises(ModelError) as caught:
        Place.from_mapping(data)
    assert message in str(caught.value)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"kind": "crane", "ref": "R1"}, "unknown place kind 'crane'"),
        ({"kind": "point", "ref": "P1", "x": 1.0, "y": 1.0, "z": 1.0}, "a point takes no id"),
        ({"kind": "lane", "ref": "L1", "x": 1.0, "y": 2.0}, "y: a lane place takes no 'y'"),
        ({"kind": "lane", "ref": "L 1", "x": 1.0}, "lane: must not contain spaces"),
        ({"kind": "lane", "ref": "L1", "x": float("nan")}, "x: must be finite"),
        ({"kind": "flatcar", "ref": "W1", "slot": ""}, "slot: must be a non-empty text"),
    ],
)
def test_bad_places_are_refused_when_built(kwargs, message):
    with pytest.raises(ModelError, match=message):
        Place(**kwargs)


def test_role_and_label():
    assert {kind: Place.parse(text).role for kind, text in [
        ("flatcar", "flatcar W1 slot A"), ("lane", "lane L1 x 3"),
        ("block", "block B1 bay 1 row 1 tier 1"), ("point", "point x 1 y 2 z 3"),
    ]} == PLACE_ROLE  # fmt: skip
    assert str(Place("lane", "L1", x=3.0)) == "lane L1 x 3"
    assert Place("point", x=1.25, y=2.0, z=3.0).label == "point x 1.25 y 2 z 3"
