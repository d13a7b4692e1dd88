"""Cranes: their limits, reach and hold, and the motion families they may ask for (the
model's names and the motion package's table agree, and the model never imports the
motion package)."""

from __future__ import annotations

import ast
import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from yardopt import AxisLimits, Crane, HoistLimits, ModelError, Reach
from yardopt.model.crane import MOTION_PROFILES, Hold
from yardopt.motion import MOTION_FAMILIES
from yardopt.motion.profiles import PROFILE_FAMILIES

from .conftest import ROOT


def _crane(**changes):
    base = Crane(
        id="RMG1",
        start=(10.0, 5.0, 9.0),
        gantry=AxisLimits(1.92, 0.1),
        trolley=AxisLimits(1.67, 0.3),
        hoist=HoistLimits(0.5, 1.0, 0.2),
        reach=Reach(0.0, 100.0, 0.0, 30.0),
        travel_height=9.8,
    )
    return dataclasses.replace(base, **changes)


def test_the_model_names_the_motion_families_the_motion_package_has():
    # same names, same order: a family added on one side only fails here
    assert tuple(MOTION_FAMILIES) == MOTION_PROFILES
    assert MOTION_PROFILES == ("kinematic", *PROFILE_FAMILIES)


def test_the_model_never_imports_the_motion_package():
    for path in (ROOT / "yardopt" / "model").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
            assert not any(n.startswith("yardopt.motion") for n in names), path.name


@pytest.mark.parametrize("motion", MOTION_PROFILES)
def test_every_family_is_a_crane_motion(motion):
    assert _crane(motion=motion).motion == motion


def test_axis_limits_reject_non_numbers_and_bools():
    with pytest.raises(ModelError, match="speed: must be a number"):
        AxisLimits(True, 1.0)  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="acceleration: must be finite"):
        AxisLimits(1.0, float("inf"))


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: AxisLimits(25.0, 0.1), "speed: 25 m/s is outside what a crane can do [0.01, 20]"),
        (lambda: AxisLimits(1.0, 0.001), "acceleration: 0.001 m/s^2 is outside what a crane"),
        (lambda: HoistLimits(0.5, 0.0, 0.2), "speed_empty: must be > 0"),
        (lambda: HoistLimits(0.5, 30.0, 0.2), "speed_empty: 30 m/s is outside"),
        (lambda: Reach(10.0, 10.0, 0.0, 1.0), "x: x range [10, 10] is empty"),
        (lambda: Reach(0.0, 10.0, 5.0, 1.0), "y: y range [5, 1] is empty"),
        (lambda: Reach(0.0, 2e4, 0.0, 1.0), "x_max: 20000 m is outside what a terminal has"),
        (
            lambda: Hold(10.0, 5.0, 1.0, 1.0, 10.0, 1.0, 1.0),
            "hold: needs since <= arrives <= until",
        ),
        (
            lambda: Hold(0.0, 9.0, 1.0, 8.0, 5.0, 1.0, 5.0),
            "hold: [low, high] = [1, 5] must contain",
        ),
        (lambda: Hold(-1.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0), "hold.since: must be >= 0"),
        (lambda: Hold(0.0, 2e9, 1.0, 1.0, 0.0, 1.0, 1.0), "hold.until: 2e+09 s is more than"),
    ],
)
def test_limits_reach_and_hold_refuse_bad_fields(build, message):
    with pytest.raises(ModelError) as caught:
        build()
    assert str(caught.value).startswith(message)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"id": "RMG 1"}, "id: must not contain spaces"),
        ({"start": (1.0, 2.0)}, "start: needs x, y and z"),
        ({"start": (1.0, float("nan"), 2.0)}, "start.y: must be finite"),
        ({"start": (200.0, 5.0, 9.0)}, "start: (200, 5) lies outside the crane's reach"),
        ({"start": (10.0, 5.0, 12.0)}, "start.z: 12 m is above the travel height 9.8 m"),
        ({"lock_time": 4000.0}, "lock_time: 4000 s is outside what a spreader takes"),
        ({"swing_limit_deg": 45.0}, "swing_limit_deg: must be below 45 degrees, got 45"),
        ({"empty_swing_limit_deg": 0.0}, "empty_swing_limit_deg: must be > 0"),
        ({"cable_length": 0.0}, "cable_length: must be > 0"),
        ({"motion": "bang_bang"}, "motion: unknown profile family 'bang_bang' (one of kinematic,"),
        ({"capacity": -1.0}, "capacity: must be > 0"),
        ({"hold": Hold(0.0, 5.0, 10.0, 150.0, 5.0, 10.0, 150.0)}, "hold.park: x 150 lies outside"),
    ],
)
def test_crane_refuses_bad_fields(changes, message):
    with pytest.raises(ModelError) as caught:
        _crane(**changes)
    assert str(caught.value).startswith(message)


def test_a_free_crane_is_ready_at_once_where_it_stands():
    crane = _crane()
    assert crane.ready == 0.0 and crane.rail_x == 10.0
    free = Hold.free(30.0, 40.0)
    assert not free.busy and (free.since, free.until, free.x, free.park) == (30, 30, 40, 40)
    busy = _crane(hold=Hold(30.0, 90.0, 20.0, 60.0, 80.0, 20.0, 60.0))
    assert busy.hold.busy and busy.ready == 90.0 and busy.rail_x == 20.0


def test_reach_contains_its_edges():
    reach = Reach(0.0, 10.0, -1.0, 1.0)
    assert reach.contains(0.0, -1.0) and reach.contains(10.0, 1.0)
    assert not reach.contains(10.01, 0.0) and not reach.contains(5.0, 1.5)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(st.sampled_from([-1.0, 0.0, 50.0, 100.0, 100.5]),
                  st.sampled_from([-0.1, 0.0, 12.0, 30.0, 31.0])),
        min_size=1, max_size=8,
    )
)  # fmt: skip
def test_covers_is_contains_for_every_point_at_once(points):
    reach = Reach(0.0, 100.0, 0.0, 30.0)
    array = np.array([(x, y, 0.0) for x, y in points])
    assert reach.covers(array).tolist() == [reach.contains(x, y) for x, y in points]
