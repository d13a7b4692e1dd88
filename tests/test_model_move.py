"""Moves: their kind and truck role, their own fields, and the moves they refuse."""

from __future__ import annotations

import pytest

from yardopt import ModelError, Move, Place
from yardopt.model.move import CONTAINER_SIZES


def _move(origin="lane L1 x 40", destination="flatcar W1 slot A", **options):
    return Move("M1", "C1", Place.parse(origin), Place.parse(destination), **options)


@pytest.mark.parametrize(
    ("origin", "destination", "kind", "role"),
    [
        ("lane L1 x 40", "flatcar W1 slot A", "truck->flatcar", 1),
        ("flatcar W1 slot A", "lane L1 x 40", "flatcar->truck", 2),
        ("block B1 bay 1 row 1 tier 1", "flatcar W1 slot A", "yard->flatcar", 0),
        ("flatcar W1 slot A", "block B1 bay 1 row 1 tier 1", "flatcar->yard", 0),
        ("point x 1 y 2 z 3", "lane L1 x 40", "point->truck", 2),
        ("lane L1 x 10", "lane L2 x 40", "truck->truck", 1),
    ],
)
def test_kind_and_truck_role(origin, destination, kind, role):
    move = _move(origin, destination)
    assert move.kind == kind and move.truck_role == role


def test_metadata_and_cranes_are_kept_as_tuples():
    move = _move(metadata={"vessel": "MSC 1", "bay": 7}, cranes=["RMG1"])  # type: ignore[arg-type]
    assert move.metadata == (("vessel", "MSC 1"), ("bay", "7"))
    assert move.cranes == ("RMG1",)
    assert hash(move) == hash(_move(metadata=(("vessel", "MSC 1"), ("bay", "7")), cranes=("RMG1",)))


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"metadata": (("a", "1"), ("a", "2"))}, "metadata: a field is given twice"),
        ({"not_before": -1.0}, "not_before: must be >= 0"),
        ({"cranes": ("RMG 1",)}, "cranes: must not contain spaces"),
        ({"size_ft": 30}, f"size_ft: must be one of {CONTAINER_SIZES}, got 30"),
        ({"weight": 0.0}, "weight: must be > 0"),
        ({"release": -5.0}, "release: must be >= 0"),
        ({"due": 0.0}, "due: must be > 0"),
        ({"release": 2e9}, "release: 2e+09 s is more than"),
        ({"not_before": 2e9}, "not_before: 2e+09 s is more than"),
        ({"release": 50.0, "due": 40.0}, "due: due 40 s is before release 50 s"),
        ({"truck": ""}, "truck: must be a non-empty text"),
    ],
)
def test_bad_fields_are_refused(options, message):
    with pytest.raises(ModelError) as caught:
        _move(**options)
    assert str(caught.value).startswith(message)


def test_a_box_must_go_somewhere():
    with pytest.raises(ModelError, match=r"destination: same as the origin \(lane L1 x 40\)"):
        _move("lane L1 x 40", "lane L1 x 40")
    with pytest.raises(ModelError, match="container: must be a non-empty text"):
        Move("M1", "", Place.parse("lane L1 x 4"), Place.parse("flatcar W1 slot A"))
