"""The validator catches every kind of broken schedule."""

from __future__ import annotations

import pandas as pd
import pytest

from yardopt import ScheduleError, check_schedule, evaluate, schedule_problems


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
}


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
