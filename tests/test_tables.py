"""The numeric tables: KPIs (one plan, several side by side), the objective's levels,
each crane's work order (seconds, clock times, across midnight) and the trains."""

from __future__ import annotations

import dataclasses
import datetime as dt
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import yardopt
from yardopt.generate import with_cranes
from yardopt.objectives import Cost
from yardopt.result import Result
from yardopt.tables import (
    CHANGE,
    KPI_COLUMNS,
    WORK_ORDER_COLUMNS,
    kpi_table,
    level_table,
    train_table,
    work_orders,
)
from yardopt.timing.evaluate import KPI_UNITS, is_count
from yardopt.timing.problem import build_problem

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def plans(ten_moves):
    return yardopt.solve(ten_moves, "nearest"), yardopt.solve(ten_moves, "fcfs")


@pytest.fixture(scope="module")
def two_cranes(ten_moves):
    two = with_cranes(ten_moves, 2)
    return two, yardopt.solve(two, "fcfs")


@pytest.fixture(scope="module")
def clock_day():
    instance = yardopt.read_instance(DATA / "clock_day.yaml")
    return instance, yardopt.solve(instance, "nearest")


def _bare(kpis: dict[str, float]) -> Result:
    return Result("s", "p", ((1,),), Cost((1.0,)), "feasible", kpis=kpis)


def _numeric(frame: pd.DataFrame, columns: list[str]) -> None:
    for column in columns:
        assert pd.api.types.is_numeric_dtype(frame[column]), column
        assert not pd.api.types.is_bool_dtype(frame[column]), column


# ------------------------------------------------------------------ KPIs


def test_kpi_table_of_one_plan(plans):
    plan = plans[0]
    table = kpi_table({"nearest": plan})
    assert list(table.columns) == [*KPI_COLUMNS, "nearest"]
    assert list(table["kpi"]) == list(plan.kpis)  # the evaluator's order
    _numeric(table, ["nearest"])
    assert table["count"].dtype == bool
    for row in table.itertuples(index=False):
        assert row.nearest == plan.kpis[row.kpi]
        assert row.unit == KPI_UNITS.get(row.kpi, "")
        assert row[2] == is_count(row.kpi)
    assert table.set_index("kpi").loc["moves", "count"]
    assert table.set_index("kpi").loc["makespan", "unit"] == "s"
    assert table.set_index("kpi").loc["empty_gantry_m", "unit"] == "m"


def test_kpi_table_side_by_side_with_the_change(plans):
    new, base = plans
    table = kpi_table({"nearest": new, "fcfs": base})
    assert list(table.columns) == [*KPI_COLUMNS, "nearest", "fcfs", CHANGE]
    _numeric(table, ["nearest", "fcfs", CHANGE])
    rows = table.set_index("kpi")
    for key, value in base.kpis.items():
        assert rows.loc[key, "fcfs"] == value
        if value > 0:
            assert rows.loc[key, CHANGE] == 100 * (new.kpis[key] - value) / value
        else:  # a change is a share of a positive baseline only
            assert math.isnan(rows.loc[key, CHANGE])
    assert rows.loc["makespan", CHANGE] < 0  # nearest is shorter on ten_moves


def test_kpi_table_of_three_plans_has_no_change_and_marks_what_is_missing():
    table = kpi_table(
        {
            "a": _bare({"makespan": 10.0, "moves": 3.0}),
            "b": _bare({"makespan": 20.0}),
            "c": _bare({"moves": 4.0, "other": 1.0}),
        }
    )
    assert list(table.columns) == [*KPI_COLUMNS, "a", "b", "c"]
    assert list(table["kpi"]) == ["makespan", "moves"]  # the first plan's KPIs
    assert math.isnan(table.loc[1, "b"]) and math.isnan(table.loc[0, "c"])
    assert table.loc[1, "c"] == 4.0


def test_kpi_table_without_units_and_of_a_plan_without_kpis():
    table = kpi_table({"x": _bare({"makespan": 5.0, "lateness": 0.0})}, units=False)
    assert set(table["unit"]) == {""}
    empty = kpi_table({"x": _bare({})})
    assert empty.empty and list(empty.columns) == [*KPI_COLUMNS, "x"]
    assert list(kpi_table({}).columns) == list(KPI_COLUMNS)


def test_kpi_table_refuses_a_plan_named_like_a_column():
    with pytest.raises(ValueError, match="may not be named 'unit'"):
        kpi_table({"unit": _bare({"makespan": 1.0})})


# ------------------------------------------------------------------ levels


def test_level_table_in_seconds_with_bounds(plans):
    plan = plans[0]
    table = level_table(plan)
    assert list(table.columns) == ["level", "value", "bound", "gap"]
    _numeric(table, ["value", "bound", "gap"])
    assert list(table["level"]) == list(plan.levels)
    assert list(table["value"]) == list(plan.cost)
    assert list(table["bound"]) == list(plan.bound)
    for row in table.itertuples():
        assert row.gap == (0.0 if row.value <= row.bound else (row.value - row.bound) / row.bound)


def test_level_table_scales_a_solvers_own_result_and_marks_a_missing_bound():
    raw = Result("s", "p", ((1,),), Cost((120, 30), ("a", "b")), "feasible", unit=0.1)
    table = level_table(raw)
    assert list(table["value"]) == [12.0, 3.0]  # the grid's 0.1 s units as seconds
    assert table["bound"].isna().all() and table["gap"].isna().all()
    zero = dataclasses.replace(raw, bound=Cost((0, 0), ("a", "b")))
    assert list(level_table(zero)["gap"]) == [math.inf, math.inf]


# ------------------------------------------------------------------ work orders


def _check_orders(orders: dict[str, pd.DataFrame], plan: Result) -> None:
    schedule = plan.schedule
    assert list(orders) == list(dict.fromkeys(schedule["crane"].astype(str)))
    assert sum(len(t) for t in orders.values()) == len(schedule)
    for crane, table in orders.items():
        _numeric(table, ["#", "start", "end", "truck wait (s)", "late (s)"])
        rows = schedule[schedule["crane"].astype(str) == crane].sort_values("seq")
        assert list(table["#"]) == list(range(1, len(rows) + 1))
        assert list(table["move"]) == list(rows["move"])
        assert list(table["from"]) == list(rows["origin"])
        assert list(table["to"]) == list(rows["destination"])
        assert np.array_equal(table["start"], rows["pick"])
        assert np.array_equal(table["end"], rows["end"])
        assert np.array_equal(table["late (s)"], rows["lateness"])
        waits = rows["truck_wait"].to_numpy(float)
        assert np.array_equal(table["truck wait (s)"], waits, equal_nan=True)
        assert list(table["truck"]) == list(rows["truck"].fillna(""))


def test_work_orders_are_the_schedule_per_crane(two_cranes):
    instance, plan = two_cranes
    orders = work_orders(plan, instance)
    assert len(orders) == 2
    _check_orders(orders, plan)
    for table in orders.values():
        assert list(table.columns) == [
            c for c in WORK_ORDER_COLUMNS if c not in ("start clock", "end clock")
        ]
        assert set(table["track"]) <= {"", *(t.id for t in instance.terminal.tracks)}
    without = work_orders(plan)
    assert all("track" not in t for t in without.values())
    # a move that has no truck has no truck wait, and none is shown as waiting
    first = orders["RMG1"]
    assert first["truck wait (s)"].isna().eq(first["truck"] == "").all()


def test_work_orders_with_clock_times(clock_day):
    instance, plan = clock_day
    orders = work_orders(plan, instance)
    table = orders["RMG1"]
    assert list(table.columns) == list(WORK_ORDER_COLUMNS)
    _check_orders(orders, plan)
    assert isinstance(table["start clock"].dtype, pd.DatetimeTZDtype)
    rows = plan.schedule.sort_values("seq")
    assert list(table["start clock"]) == list(rows["pick_clock"])
    assert list(table["end clock"]) == list(rows["end_clock"])
    assert table["start clock"].iloc[0] == instance.start + dt.timedelta(seconds=table["start"][0])
    assert "T1" in set(table["track"])


def test_work_orders_across_midnight(clock_day):
    instance, _ = clock_day
    late = dataclasses.replace(instance, start=instance.start.replace(hour=23, minute=50))
    plan = yardopt.solve(late, "nearest")
    table = work_orders(plan, late)["RMG1"]
    days = {t.date() for t in (*table["start clock"], *table["end clock"])}
    assert days == {dt.date(2026, 5, 4), dt.date(2026, 5, 5)}
    assert (table["end clock"] > table["start clock"]).all()
    # seconds count on from the start, past 24:00 of the clock
    assert np.array_equal(table["end"], plan.schedule.sort_values("seq")["end"])


def test_work_orders_need_a_schedule():
    with pytest.raises(ValueError, match="no schedule"):
        work_orders(_bare({}))


# ------------------------------------------------------------------ trains


def test_train_table_of_a_late_train(late_day):
    plan = yardopt.solve(late_day, "nearest")
    table = train_table(late_day, build_problem(late_day), plan.schedule)
    numbers = ["arrival", "departure", "moves", "finish", "earliest_finish", "late", "late_moves"]
    assert list(table.columns) == ["train", "track", *numbers, "why"]
    _numeric(table, numbers)
    train = late_day.terminal.trains[0]
    row = table.iloc[0]
    mine = plan.schedule[plan.schedule["train"] == train.id]
    assert row["train"] == train.id and row["moves"] == len(mine)
    assert row["finish"] == mine["end"].max()
    assert row["late"] == pytest.approx(max(0.0, row["finish"] - train.departure))
    assert row["late"] > 0 and row["late_moves"] == (mine["lateness"] > 1e-9).sum()
    assert row["earliest_finish"] <= row["finish"]
    assert row["why"].startswith(("could leave on time", "cannot leave on time"))
    # the result carries the same table
    pd.testing.assert_frame_equal(plan.trains, table)


def test_train_table_of_trains_on_time():
    instance = yardopt.read_instance(DATA / "train_small.yaml")
    plan = yardopt.solve(instance, "nearest")
    table = train_table(instance, build_problem(instance), plan.schedule)
    assert len(table) == len(instance.terminal.trains)
    assert (table["late"] == 0).all() and set(table["why"]) == {""}
    assert (table["finish"] <= table["departure"]).all()
