"""The validator catches every kind of broken schedule."""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from tests.conftest import DATA, INSTANCES
from yardopt import ScheduleError, check_schedule, evaluate, read_instance, schedule_problems
from yardopt.io.gcspet import read_sched
from yardopt.motion import models_for
from yardopt.timing.validate import (
    TOLERANCE,
    _check_crane_rows,
    _crane_rows_hold,
    gcspet_problems,
    trajectory_problems,
)


@pytest.fixture
def good(ten_moves):
    order = ["M02", "M01", "M03", "M04", "M05", "M06", "M07", "M08", "M09", "M10"]
    return evaluate(ten_moves, [order]).timeline


def _shift(frame: pd.DataFrame, row: int, columns: list[str], by: float) -> pd.DataFrame:
    frame = frame.copy()
    for column in columns:
        frame.loc[row, column] += by
    return frame


BROKEN = {
    "move twice": (lambda t: pd.concat([t, t.iloc[[3]]], ignore_index=True), "appears 2 times"),
    "move missing": (lambda t: t.drop(index=4).assign(seq=range(9)), "M05 is missing"),
    "unknown move": (lambda t: t.assign(move=t["move"].replace("M10", "M99")), "unknown move"),
    "unknown crane": (lambda t: t.assign(crane="RMG9"), "unknown crane"),
    "before release": (
        lambda t: _shift(t, 0, ["pick", "drop", "end"], -40.0),
        "before its release",
    ),
    "empty travel too fast": (lambda t: _shift(t, 2, ["arrive"], -3.0), "empty travel takes"),
    "loaded travel too fast": (lambda t: _shift(t, 3, ["drop"], -4.0), "loaded travel take"),
    "unlock too short": (lambda t: _shift(t, 5, ["end"], -2.0), "unlock takes"),
    "overlapping moves": (
        lambda t: _shift(t, 6, ["start", "arrive", "pick", "drop", "end"], -30.0),
        "before the crane is free",
    ),
    "pick before arrival": (lambda t: _shift(t, 7, ["arrive"], 5.0), "before arriving"),
    "wrong position": (lambda t: _shift(t, 8, ["pick_x"], 3.0), "pick position"),
    "bad sequence numbers": (lambda t: t.assign(seq=[0, 1, 2, 3, 4, 5, 6, 7, 8, 10]), "seq is not"),
    "missing column": (lambda t: t.drop(columns=["pick"]), "lacks column"),
    "position left empty": (lambda t: _set(t, 4, "pick_x", np.nan), "is not a finite number"),
    "time not a number": (lambda t: _set(t, 2, "drop", "abc"), "'abc' is not a finite number"),
    "destination edited": (
        lambda t: _set(t, 1, "destination", "block B1 bay 9 row 9 tier 9"),
        "destination 'block B1 bay 9 row 9 tier 9' is not",
    ),
    "container edited": (lambda t: _set(t, 0, "container", "XXXU0000000"), "container 'XXXU"),
}


def _set(frame: pd.DataFrame, row: int, column: str, value: object) -> pd.DataFrame:
    frame = frame.copy().astype({column: object})
    frame.loc[row, column] = value
    return frame


def test_good_schedule_passes(ten_moves, good):
    assert schedule_problems(ten_moves, good) == []
    check_schedule(ten_moves, good)


@pytest.mark.parametrize("kind", sorted(BROKEN))
def test_broken_schedule_is_caught(ten_moves, good, kind):
    breaker, fragment = BROKEN[kind]
    problems = schedule_problems(ten_moves, breaker(good))
    assert any(fragment in p for p in problems), problems
    with pytest.raises(ScheduleError):
        check_schedule(ten_moves, breaker(good))


def test_waiting_longer_than_needed_is_allowed(ten_moves, good):
    late = _shift(good, 9, ["pick", "drop", "end"], 50.0)
    assert schedule_problems(ten_moves, late) == []


def test_reads_the_csv_solve_writes(ten_moves, good, tmp_path):
    path = tmp_path / "s.csv"
    good.to_csv(path, index=False)
    assert schedule_problems(ten_moves, pd.read_csv(path)) == []


# ------------------------------------------------------------------ several cranes


EXAMPLE = DATA / "gcspet" / "example.sched"


def _paths(**cranes):
    return {
        name: (np.array(t, float), np.array(x, float), np.array([str(v) for v in j]))
        for name, (t, x, j) in cranes.items()
    }


def _check(paths, jobs, **options):
    table = pd.DataFrame(jobs, columns=["job", "pick_x", "drop_x", "release"])
    options.setdefault("starts", [float(p[1][0]) for p in paths.values()])
    options.setdefault("safety", 2.0)
    options.setdefault("speeds", [1.0] * len(paths))
    options.setdefault("ranges", [(-np.inf, np.inf)] * len(paths))
    return trajectory_problems(table, paths, **options)


def _mutate(crane, fn):
    inst, paths = read_sched(EXAMPLE)
    x, t, j = (a.copy() for a in paths[crane])
    fn(x, t, j)
    paths[crane] = (x, t, j)
    return gcspet_problems(inst, paths)


@pytest.mark.parametrize(
    "crane, change, expected",
    [
        # crane 1 ends its last job at bay 1, where crane 0 is: they cross
        (1, lambda x, t, j: x.__setitem__(slice(-2, None), 1), "apart at"),
        # crane 3 does job 4 (bay 9) twice
        (3, lambda x, t, j: j.__setitem__(slice(2, 4), 4), "done twice"),
        # crane 2 starts job 6 (arrives at 14) at t = 10
        (2, lambda x, t, j: t.__setitem__(slice(2, 4), [10, 20]), "before its release"),
        # crane 0's job 3 takes 5 instead of 7
        (0, lambda x, t, j: t.__setitem__(5, 30), "takes 5, needs 7"),
        # crane 3 reaches bay 9 from 8 in no time
        (3, lambda x, t, j: t.__setitem__(1, 0), "faster than"),
        # crane 3 does job 4 (a load) before job 2 (an unload) at bay 9
        (3, lambda x, t, j: j.__setitem__(slice(4, 8), [4, 4, 2, 2]), "precedence"),
    ],
)
def test_broken_multi_crane_schedules_are_caught(crane, change, expected):
    problems = _mutate(crane, change)
    assert any(expected in p for p in problems), problems


def test_a_job_left_out_is_caught():
    inst, paths = read_sched(EXAMPLE)
    x, t, j = paths[2]
    paths[2] = (x[:2], t[:2], j[:2])
    assert "job 6 is never done" in gcspet_problems(inst, paths)


def test_the_gap_is_checked_between_events_not_only_at_them():
    # crane b sweeps 12 -> 8 during a move over [3, 20]; crane a runs out to 7 and back,
    # only at t = 10 (not an event of either move) is it closer than 2 to b's range
    jobs = [("m", 12.0, 8.0, 0.0)]
    paths = _paths(a=([0, 10, 17, 20], [2, 7, 2, 2], ["", "", "", ""]),
                   b=([0, 3, 20], [12, 12, 8], ["", "m", "m"]))  # fmt: skip
    problems = _check(paths, jobs)
    assert any("apart at t=10" in p for p in problems), problems
    # at positions alone (b treated as moving linearly) the plan would look fine
    paths_far = _paths(a=([0, 10, 17, 20], [2, 5.5, 2, 2], ["", "", "", ""]),
                       b=([0, 3, 20], [12, 12, 8], ["", "m", "m"]))  # fmt: skip
    assert _check(paths_far, jobs) == []


def test_a_crane_outside_its_part_of_the_rails_is_caught():
    jobs = [("m", 3.0, 3.0, 0.0)]
    paths = _paths(a=([0, 1, 4], [2, 3, 3], ["", "m", "m"]), b=([0, 4], [9, 9], ["", ""]))
    assert _check(paths, jobs) == []
    problems = _check(paths, jobs, ranges=[(0, 2.5), (4, 10)])
    assert any("leaves its part of the rails" in p for p in problems)


def test_trajectories_of_a_crane_the_instance_lacks_are_caught():
    import yardopt
    from yardopt.generate import with_cranes

    day = with_cranes(yardopt.read_instance(DATA.parent.parent / "instances" / "ten_moves.yaml"), 2)
    result = yardopt.solve(day, "fcfs")
    paths = result.trajectories.copy()
    ghost = paths[paths["crane"] == paths["crane"].iloc[0]].assign(crane="RMG9")
    problems = schedule_problems(day, result.schedule, trajectories=pd.concat([paths, ghost]))
    assert "trajectories: unknown crane RMG9" in problems


# ------------------------------------------------------------------ the column check

MUTABLE = ("start", "arrive", "pick", "drop", "end", "pick_x", "drop_y", "from_x", "from_y")


@functools.cache
def _good_ten_moves() -> pd.DataFrame:
    order = ["M02", "M01", "M03", "M04", "M05", "M06", "M07", "M08", "M09", "M10"]
    return evaluate(read_instance(INSTANCES / "ten_moves.yaml"), [order]).timeline


@settings(max_examples=150, deadline=None)
@example(row=4, column="from_x", by=40.0, seq=False)  # leaves from elsewhere: too far
@example(row=4, column="from_x", by=1e-7, seq=False)  # within a millimetre: its last drop
@given(
    row=st.integers(0, 9),
    column=st.sampled_from(MUTABLE),
    by=st.sampled_from([-50.0, -3.0, -1e-3, -1e-7, 1e-7, 1e-3, 2.0, 40.0]),
    seq=st.booleans(),
)
def test_the_column_check_agrees_with_the_row_loop(row, column, by, seq):
    """The whole-column check passes a crane's rows exactly when the row loop finds
    nothing (the loop names what is broken)."""
    ten_moves = read_instance(INSTANCES / "ten_moves.yaml")
    rows = _shift(_good_ten_moves(), row, [column], by)
    if seq:  # a sequence number off too
        rows.loc[row, "seq"] = 10
    model = models_for(ten_moves)[0]
    rows = rows.sort_values("seq")
    holds = _crane_rows_hold(ten_moves, 0, rows, model, TOLERANCE, None)
    assert holds == (not _check_crane_rows(ten_moves, 0, rows, model, TOLERANCE, None))
    assert holds == (not schedule_problems(ten_moves, rows))
