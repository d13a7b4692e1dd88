"""The frozen model: validated on construction, immutable, built by the builder; every
name importable from ``yardopt.model`` as before it was split into modules."""

from __future__ import annotations

import dataclasses
import datetime as dt

import pytest

import yardopt
import yardopt.model
from yardopt import AxisLimits, InstanceBuilder, ModelError, Place
from yardopt.model import builder, checks, crane, instance, move, place, terminal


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


def test_explicit_coordinates_are_allowed():
    b = _builder()
    b.add_move("M1", "C1", "point x 50 y 12 z 3", "flatcar W02 slot A")
    inst = b.build()
    assert tuple(inst.picks[0]) == (50.0, 12.0, 3.0)


def test_crane_can_serve_respects_reach():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A")
    inst = b.build()
    assert inst.crane_can_serve(inst.cranes[0], 0)


def test_every_model_name_is_importable_from_the_package():
    modules = (builder, checks, crane, instance, move, place, terminal)
    for name in yardopt.model.__all__:
        value = getattr(yardopt.model, name)
        homes = [m for m in modules if getattr(m, name, None) is value]
        assert homes or name == "clock", name
    for name in ("Instance", "Crane", "Move", "Place", "Terminal", "Train", "InstanceBuilder"):
        assert getattr(yardopt, name) is getattr(yardopt.model, name)


def test_the_builder_reads_clock_times_against_its_start():
    b = InstanceBuilder("day", rails_length=200, start="2026-05-04T06:00", timezone="UTC")
    b.add_track("T1", y=4.0)
    b.add_train("TR1", "T1", "07:00", "2026-05-04T09:30")
    b.add_flatcar("T1", "W01", x=10, length=14.6, slots={"A": 7.3}, train="TR1")
    b.add_lane("L1", y=20.0)
    b.add_crane("RMG1", start=(0, 10, 12))
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A", release="06:30")
    inst = b.build()
    assert inst.start == dt.datetime(2026, 5, 4, 6, tzinfo=dt.UTC)
    train = inst.terminal.trains[0]
    assert (train.arrival, train.departure) == (3600.0, 3.5 * 3600.0)
    assert inst.moves[0].release == 1800.0


def test_the_builder_names_what_is_missing():
    b = _builder()
    with pytest.raises(ModelError, match=r"track: no track 'T9' \(add_track first; known: T1\)"):
        b.add_flatcar("T9", "W09", x=10, length=14.6, slots={"A": 7.3})
    assert b.locate(Place.parse("lane L1 x 40")) == pytest.approx((40.0, 20.0, 1.5 + 2.591))
    with pytest.raises(ModelError, match="release: a date-time needs the instance's start"):
        b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A", release="2026-05-04T07:00")
    # without a start a time of day is seconds from 0
    move = b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A", release="00:10")
    assert move.release == 600.0


def test_unstated_crane_limits_are_the_liebherr_rmgs():
    crane = InstanceBuilder("x", rails_length=100).add_crane("R", start=(1, 2, 3))
    assert crane.gantry == AxisLimits(1.92, 0.1) and crane.trolley == AxisLimits(1.67, 0.3)
    assert crane.reach.x_max == 100.0 and crane.travel_height == 12.0
