"""How figures are written: KPI values and changes, the command line's tables and
objective lines, late trains, the work orders' clock times."""

from __future__ import annotations

import datetime as dt
import math
from zoneinfo import ZoneInfo

import pandas as pd
import pytest

from yardopt import formatting
from yardopt.objectives import Cost
from yardopt.result import Result
from yardopt.tables import kpi_table, level_table

BERLIN = ZoneInfo("Europe/Berlin")


def _plan(kpis: dict[str, float], **fields: object) -> Result:
    return Result("s", "p", ((1,),), Cost((1.0,)), "feasible", kpis=kpis, **fields)


@pytest.mark.parametrize(
    ("value", "count", "text"),
    [
        (1234.56, False, "1,234.6"),
        (0.04, False, "0.0"),
        (1234.0, True, "1,234"),
        (2.5, True, "2"),  # rounding half to even, as Python's round
        (math.nan, False, "nan"),
        (math.nan, True, "nan"),
    ],
)
def test_number(value, count, text):
    assert formatting.number(value, count) == text


def test_change_and_seconds_texts():
    assert formatting.change_text(-12.44) == "-12.4 %"
    assert formatting.change_text(0.0) == "+0.0 %"
    assert formatting.change_text(math.nan) == ""
    assert formatting.seconds_text(1234.4) == "1,234" and formatting.seconds_text(math.nan) == ""
    assert math.isnan(formatting.shown_late(0.5)) and formatting.shown_late(0.6) == 0.6


def test_kpi_text_side_by_side():
    new = _plan({"makespan": 900.0, "moves": 10.0, "lateness": 0.0})
    base = _plan({"makespan": 1000.0, "moves": 10.0, "lateness": 0.0})
    text = formatting.kpi_text(kpi_table({"new": new, "base": base}))
    assert text.splitlines() == [
        "         unit    new     base   change",
        "kpi                                   ",
        "makespan    s  900.0  1,000.0  -10.0 %",
        "moves             10       10   +0.0 %",
        "lateness    s    0.0      0.0         ",
    ]
    shown = formatting.kpi_texts(kpi_table({"new": new}))
    assert list(shown.columns) == ["kpi", "unit", "new"]
    assert list(shown["new"]) == ["900.0", "10", "0.0"]


def test_level_lines_with_and_without_bounds():
    plan = Result("s", "p", ((1,),), Cost((0.0, 1500.0), ("lateness", "truck_waiting")),
                  "feasible", bound=Cost((0.0, 1000.0), ("lateness", "truck_waiting")),
                  scaled=True)  # fmt: skip
    assert formatting.level_lines(level_table(plan), " s") == [
        "  lateness                            0.0 s   lower bound 0.0 s, gap 0.00 %",
        "  truck_waiting                   1,500.0 s   lower bound 1,000.0 s, gap 50.00 %",
    ]
    zero = Result("s", "p", ((1,),), Cost((5.0,), ("tour",)), "feasible", bound=Cost((0.0,)),
                  scaled=True)  # fmt: skip
    assert formatting.level_lines(level_table(zero), "", indent="", bound="bound") == [
        "tour                                5.0   bound 0.0, gap unbounded"
    ]
    unbounded = Result("s", "p", ((1,),), Cost((5.0,), ("tour",)), "feasible", scaled=True)
    assert formatting.level_lines(level_table(unbounded), "") == [
        "  tour                                5.0"
    ]


def test_late_train_lines():
    trains = pd.DataFrame(
        [
            ("T1", 7200.0, 8000.0, 7000.0, 800.0, 2, "could leave on time: too late"),
            ("T2", 9000.0, 8500.0, 8000.0, 0.0, 0, ""),
        ],
        columns=["train", "departure", "finish", "earliest_finish", "late", "late_moves", "why"],
    )
    assert formatting.late_train_lines(trains) == [
        "train T1 leaves 800 s late (2 late moves; due 7,200 s, finished 8,000 s, earliest "
        "possible 7,000 s): could leave on time: too late"
    ]
    assert formatting.late_train_lines(None) == []
    assert formatting.late_train_lines(trains.iloc[:0]) == []


def _order(start: float, end: float, clocks: dt.datetime | None = None) -> pd.DataFrame:
    table = {"#": [1], "move": ["M1"], "start": [start], "end": [end]}
    if clocks is not None:
        table["start clock"] = pd.Series([pd.Timestamp(clocks)])
        table["end clock"] = pd.Series([pd.Timestamp(clocks) + pd.Timedelta(seconds=end - start)])
    table["truck wait (s)"] = [12.0]
    return pd.DataFrame(table)


def test_clock_format_is_decided_once_for_the_plan():
    morning = dt.datetime(2026, 5, 4, 6, 0, tzinfo=BERLIN)
    same_day = {"A": _order(0, 60, morning), "B": _order(60, 120, morning)}
    assert formatting.clock_format(same_day) == "%H:%M:%S"
    late = dt.datetime(2026, 5, 4, 23, 59, tzinfo=BERLIN)
    # one crane works past midnight: every crane's times get the date
    crossing = {"A": _order(0, 30, morning), "B": _order(0, 120, late)}
    assert formatting.clock_format(crossing) == "%Y-%m-%d %H:%M:%S"
    printed = formatting.printed_orders(crossing)
    assert list(printed["A"]["start"]) == ["2026-05-04 06:00:00"]
    assert list(printed["B"]["end"]) == ["2026-05-05 00:01:00"]
    assert "start clock" not in printed["A"] and printed["A"]["truck wait (s)"][0] == 12.0
    assert formatting.clock_format({"A": _order(0, 60)}) is None


def test_times_without_a_start_read_from_the_plans_start():
    printed = formatting.printed_orders({"A": _order(3725.4, 90000.0)})
    assert list(printed["A"]["start"]) == ["01:02:05"]
    assert list(printed["A"]["end"]) == ["25:00:00"]  # hours run on past 24
    blank = _order(0, 60, dt.datetime(2026, 5, 4, 6, 0, tzinfo=BERLIN))
    blank.loc[0, "end clock"] = pd.NaT
    assert formatting.time_texts(blank, "end", "%H:%M:%S") == [""]


def test_summary_text():
    plan = _plan(
        {"makespan": 1234.5, "moves": 3.0},
        objective_name="makespan",
        message="greedy",
        seed=1,
        runtime=0.25,
        iterations=7,
        time_unit="s",
        scaled=True,
    )
    assert formatting.summary(plan).splitlines() == [
        "p: solver s, status feasible (completed), 0.25 s, 7 iterations, seed 1",
        "  greedy",
        "  objective: makespan",
        "    level 1                             1.0 s",
        "  makespan                      1,234.5 s",
        "  moves                               3",
    ]
