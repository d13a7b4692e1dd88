"""Re-planning costs what is planned, not how long an outage or a delay lasts.

The realised timing works on a grid of time units; a crane held for a week (down, or
stuck in a move) used to be realised tick by tick over the whole hold (a move delayed by
1e6 s: 13 s and 1.5 GB; by 1e8 s: 22 GB). A hold's ends are now instants of the idle
compression (:class:`yardopt.timing.interference.IdleTime`), so the grid, and with it
time and memory, does not grow with the hold's length.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from tests.conftest import DATA
from yardopt.day.events import Event, apply_events
from yardopt.day.replanning import replan
from yardopt.timing import interference
from yardopt.timing.interference import Rails, crossing_ticks, schedule
from yardopt.timing.validate import schedule_problems, trajectory_problems


@pytest.fixture
def grid(monkeypatch):
    """The grid sizes the realisation kernel is run on (one per call)."""
    sizes: list[int] = []
    real = interference.realise_kernel

    def spy(*args):  # type: ignore[no-untyped-def]
        out = real(*args)
        sizes.append(int(out[0].shape[1]))
        return out

    monkeypatch.setattr(interference, "realise_kernel", spy)
    return sizes


# ---------------------------------------------------------------- the timing itself

PICK = np.array([0.0, 40.0, 70.0, 55.0])
DROP = np.array([0.0, 60.0, 45.0, 80.0])
SERVICE = [[30, 25, 40]]


def _held(until: int, release: tuple[int, int, int], arrives: int = 8) -> tuple[Rails, object]:
    """Crane 0 held (creeping from 10 to 18 by ``arrives``, then standing there until
    ``until``, its range [10, 20]); crane 1 does three moves after their releases."""
    rails = Rails(
        np.array([10.0, 30.0]), 5.0, 1.0, np.zeros(2), np.full(2, 100.0),
        hold_since=np.array([0, 0]), hold_arrives=np.array([arrives, 0]),
        hold_until=np.array([until, 0]), hold_park=np.array([18.0, 30.0]),
        hold_low=np.array([10.0, 30.0]), hold_high=np.array([20.0, 30.0]),
    )  # fmt: skip
    timing = schedule(
        [[], [1, 2, 3]],
        arc_travel=[[], [10, 25, 15]],
        arc_service=[[], SERVICE[0]],
        release=np.array([0, *release], np.int64),
        precedence=np.zeros((0, 2), np.int64),
        pick_x=PICK,
        drop_x=DROP,
        rails=rails,
    )
    return rails, timing


def _hold_kept(rails: Rails, timing: object) -> None:
    """The held crane inside its range until it is free, standing at its park from its
    arrival on; the other crane's path valid and clear of it."""
    t, x, _ = timing.trajectories[0]  # type: ignore[attr-defined]
    until, arrives = int(rails.hold_until[0]), int(rails.hold_arrives[0])
    checks = np.unique(np.concatenate([t, [arrives, until]]))
    checks = checks[checks <= until]
    at = np.interp(checks, t, x)
    assert (at >= 10.0 - 1e-9).all() and (at <= 20.0 + 1e-9).all()
    assert np.allclose(at[checks >= arrives], 18.0)
    # the other crane keeps the safety distance from the held range until it is free
    t1, x1, _ = timing.trajectories[1]  # type: ignore[attr-defined]
    near = np.unique(np.concatenate([t1[t1 <= until], [until]]))
    assert (np.interp(near, t1, x1) >= 20.0 + 5.0 - 1e-9).all()
    jobs = {
        "job": ["1", "2", "3"],
        "pick_x": PICK[1:],
        "drop_x": DROP[1:],
        "release": [0.0, 0.0, 0.0],
    }
    paths = {
        str(c): (np.asarray(tc, float), np.asarray(xc, float), np.asarray(nc).astype(str))
        for c, (tc, xc, nc) in enumerate(timing.trajectories)  # type: ignore[attr-defined]
    }
    # the held crane's range is its body until it is free: a job of its own here
    paths["0"] = (paths["0"][0], paths["0"][1], np.full(paths["0"][0].size, "-1"))
    problems = trajectory_problems(
        pd.DataFrame(jobs), paths, starts=[10.0, 30.0], safety=5.0, speeds=[1.0, 1.0],
        ranges=[(0.0, 100.0), (0.0, 100.0)],
    )  # fmt: skip
    assert problems == []


@pytest.mark.parametrize("until", [1_000, 100_000, 10_000_000])
def test_a_long_hold_is_realised_on_a_grid_of_the_work(grid, until):
    rails, timing = _held(until, (0, 0, 0))
    keep = crossing_ticks(PICK, DROP, rails.extent, 2, 5.0, 1.0) + 2
    # the moves' work and a kept stretch per gap, however long the crane is held
    assert max(grid) <= sum(SERVICE[0]) + 12 * (keep + 1)
    _hold_kept(rails, timing)


@settings(max_examples=40, deadline=None)
@given(
    until=st.integers(200, 5_000_000),
    arrives=st.integers(8, 200),  # the creep from 10 to 18 at speed 1
    release=st.tuples(*(st.integers(0, 2_000_000) for _ in range(3))),
)
def test_holds_of_any_length_keep_the_timing_and_the_rules(until, arrives, release):
    rails, timing = _held(until, release, arrives)
    _, again = _held(until + 1_000_000, release, arrives)
    # the timing is the dispatch's: the hold's length beyond the moves changes nothing
    assert (timing.start == again.start).all() and (timing.end == again.end).all()  # type: ignore[attr-defined]
    _hold_kept(rails, timing)


# ---------------------------------------------------------------- a re-plan


@pytest.fixture(scope="module")
def day():
    return yardopt.read_instance(DATA / "day_small.yaml")


@pytest.fixture(scope="module")
def morning(day):
    return yardopt.solve(day, "nearest")


def _under_way(morning):
    rows = morning.schedule.sort_values("pick")
    row = rows[rows["pick"] > 3000].iloc[0]
    return row, float(row["pick"]) + 1.0


def _events(kind, row, now, length):
    if kind == "move_delay":
        return [Event(now, "move_delay", move=str(row["move"]), extra=length)]
    return [Event(now, "crane_down", crane=str(row["crane"]), until=now + length)]


@pytest.mark.parametrize("kind", ["move_delay", "crane_down"])
def test_a_replan_does_not_grow_with_an_outage_or_a_delay(day, morning, grid, kind):
    row, now = _under_way(morning)
    sizes = []
    for length in (1e5, 1e6):
        events = _events(kind, row, now, length)
        grid.clear()
        result = replan(day, morning, events, now, solver="nearest", time_limit=1.0)
        sizes.append(max(grid))
        state = apply_events(day, events, now)
        problems = schedule_problems(
            state.instance, result.schedule, trajectories=result.trajectories,
            outages=state.outages,
        )  # fmt: skip
        assert problems == []
    # every length past the day's end is cut to the same kept stretch
    assert sizes[0] == sizes[1]
    assert sizes[0] < 1e5 / 0.1  # not a tick per unit of the hold
