"""The result type: the numbers it holds, its units, and its summary's text."""

from __future__ import annotations

import dataclasses
import json
import math

import pandas as pd
import pytest

import yardopt
from yardopt.objectives import Cost
from yardopt.result import Result

LEVELS = ("lateness", "truck_waiting")
#: The columns of a train table the late trains' lines read.
TRAIN_COLUMNS = ["train", "departure", "finish", "earliest_finish", "late", "late_moves", "why"]


def _raw(**fields: object) -> Result:
    """A solver's own result: costs on its 0.1 s grid."""
    base: dict[str, object] = {
        "solver": "fleet",
        "problem": "yard",
        "routes": ((1, 3), (2,)),
        "cost": Cost((0, 12345), LEVELS),
        "status": "feasible",
        "unit": 0.1,
        "bound": Cost((0, 10000), LEVELS),
        "history": ((0.5, 1, Cost((0, 20000), LEVELS)), (1.5, 9, Cost((0, 12345), LEVELS))),
        "move_ids": ("M1", "M2", "M3"),
        "crane_ids": ("RMG1", "RMG2"),
    }
    base.update(fields)
    return Result(**base)  # type: ignore[arg-type]


def test_in_seconds_scales_costs_bounds_and_history_once():
    raw = _raw()
    shown = raw.in_seconds()
    assert tuple(shown.cost) == (0.0, 1234.5) and shown.cost.names == LEVELS
    assert tuple(shown.bound) == (0.0, 1000.0)
    assert [tuple(c) for _, _, c in shown.history] == [(0.0, 2000.0), (0.0, 1234.5)]
    assert [(t, i) for t, i, _ in shown.history] == [(0.5, 1), (1.5, 9)]
    assert shown.time_unit == "s" and shown.scaled
    assert shown.in_seconds() is shown  # idempotent
    assert tuple(raw.cost) == (0.0, 12345.0)  # the solver's own numbers are kept


def test_a_files_own_units_stay_unnamed():
    gcspet = _raw(unit=1.0, cost=Cost((95.0,)), bound=None, history=())
    shown = gcspet.in_seconds()
    assert tuple(shown.cost) == (95.0,) and shown.time_unit == ""


def test_sequences_levels_and_gaps():
    shown = _raw().in_seconds()
    assert shown.sequences == {"RMG1": ["M1", "M3"], "RMG2": ["M2"]}
    assert shown.levels == LEVELS
    assert shown.gap == pytest.approx(0.2345)
    assert _raw(bound=None).gap is None
    assert _raw(bound=Cost((0, 0), LEVELS)).gap == math.inf
    parts = _raw(components={"lateness": 0.0, "truck_waiting": 150.0},
                 component_bounds={"lateness": 0.0, "truck_waiting": 100.0})  # fmt: skip
    assert parts.component_gap("lateness") == 0.0
    assert parts.component_gap("truck_waiting") == pytest.approx(0.5)
    assert parts.component_gap("makespan") is None


def test_convergence_is_the_history_as_a_table():
    frame = _raw().in_seconds().convergence
    assert list(frame.columns) == ["time", "iteration", "best", *LEVELS]
    assert frame["truck_waiting"].tolist() == [2000.0, 1234.5]
    assert frame["best"].tolist() == [0.0, 0.0]  # the first level


def test_to_dict_is_json_ready():
    trains = pd.DataFrame({"train": ["T1"], "late": [math.nan]})
    data = _raw(bound=Cost((0, 0), LEVELS), trains=trains).in_seconds().to_dict()
    assert data["gap"] == "inf" and data["unit"] == "s" and data["grid"] == 0.1
    assert data["trains"] == [{"train": "T1", "late": None}]
    assert data["sequences"] == {"RMG1": ["M1", "M3"], "RMG2": ["M2"]}
    json.dumps(data)


def test_summary_of_a_hand_made_result():
    result = _raw(
        cost=Cost((0, 12500), LEVELS),
        kpis={"makespan": 1500.25, "moves": 3.0, "empty_gantry_m": 12.0},
        objective_name="terminal",
        message="two cranes",
        seed=0,
        runtime=1.234,
        iterations=9,
        stop_reason="iterations",
        trains=pd.DataFrame(
            [("T1", 7200.0, 8000.0, 7000.0, 800.0, 2, "could leave on time: late")],
            columns=TRAIN_COLUMNS,
        ),
    )
    late = (
        "train T1 leaves 800 s late (2 late moves; due 7,200 s, finished 8,000 s, earliest "
        "possible 7,000 s): could leave on time: late"
    )
    assert result.late_trains() == [late]
    assert result.summary().splitlines() == [
        "yard: solver fleet, status feasible (iterations), 1.23 s, 9 iterations, seed 0",
        "  two cranes",
        "  objective: terminal",
        "    lateness                            0.0 s   bound 0.0 s, gap 0.00 %",
        "    truck_waiting                   1,250.0 s   bound 1,000.0 s, gap 25.00 %",
        f"  {late}",
        "  makespan                      1,500.2 s",
        "  moves                               3",
        "  empty_gantry_m                   12.0 m",
    ]


def test_summary_in_a_files_own_units_names_no_unit():
    level = ("makespan+truck_waiting",)
    result = _raw(
        unit=1.0, cost=Cost((95.0,), level), bound=Cost((75.0,), level), kpis={"makespan": 32.0}
    )
    lines = result.summary().splitlines()
    assert lines[-2] == "    makespan+truck_waiting             95.0   bound 75.0, gap 26.67 %"
    assert lines[-1] == "  makespan                         32.0"


def test_summary_of_a_solved_plan(ten_moves):
    result = yardopt.solve(ten_moves, "nearest")
    lines = result.summary().splitlines()
    assert lines[0].startswith("ten_moves: solver nearest, status feasible (completed), ")
    assert lines[2] == "  objective: terminal"
    assert [line.split()[0] for line in lines[3:7]] == list(result.levels)
    kpi_lines = lines[7:]
    assert [line.split()[0] for line in kpi_lines] == list(result.kpis)
    moves = next(line for line in kpi_lines if line.split()[0] == "moves")
    assert moves == "  moves                              10"
    makespan = next(line for line in kpi_lines if line.split()[0] == "makespan")
    assert makespan == f"  makespan                 {result.kpis['makespan']:>12,.1f} s"
    seedless = dataclasses.replace(result, seed=None, message="")
    assert "seed" not in seedless.summary().splitlines()[0]
    assert seedless.summary().splitlines()[1] == "  objective: terminal"
