"""The frozen model: validated on construction, immutable, built by the builder."""

from __future__ import annotations

import dataclasses

import pytest

from yardopt import AxisLimits, InstanceBuilder, ModelError, Place


def _builder() -> InstanceBuilder:
    b = InstanceBuilder("demo", rails_length=200)
    b.add_track("T1", y=4.0)
    b.add_flatcar("T1", "W01", x=10, length=14.6, slots={"A": 7.3})
    b.add_flatcar("T1", "W02", x=30, length=14.6, slots={"A": 7.3})
    b.add_lane("L1", y=20.0)
    b.add_crane("RMG1", start=(0, 10, 12))
    return b


def test_builder_builds_a_valid_instance():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A", release=10.0)
    inst = b.build()
    assert inst.n_moves == 1 and inst.has_release_times
    assert inst.picks.shape == (1, 3) and not inst.picks.flags.writeable
    assert inst.moves[0].kind == "truck->flatcar"


def test_model_is_immutable():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A")
    inst = b.build()
    with pytest.raises(dataclasses.FrozenInstanceError):
        inst.name = "other"  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        inst.moves[0].release = 3.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        inst.picks[0, 0] = 1.0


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


def test_explicit_coordinates_are_allowed():
    b = _builder()
    b.add_move("M1", "C1", "point x 50 y 12 z 3", "flatcar W02 slot A")
    inst = b.build()
    assert tuple(inst.picks[0]) == (50.0, 12.0, 3.0)


def test_axis_limits_reject_non_numbers_and_bools():
    with pytest.raises(ModelError, match="speed: must be a number"):
        AxisLimits(True, 1.0)  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="acceleration: must be finite"):
        AxisLimits(1.0, float("inf"))


def test_crane_can_serve_respects_reach():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A")
    inst = b.build()
    assert inst.crane_can_serve(inst.cranes[0], 0)
