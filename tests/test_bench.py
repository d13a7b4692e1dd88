"""The benchmark runner: rows re-checked independently, gaps against known optima."""

from __future__ import annotations

import pandas as pd

from yardopt.bench import RunSpec, run_sweep, summarise

from .conftest import DATA, INSTANCES

TINY = str(DATA / "tsplib" / "tiny.atsp")


def test_rows_gaps_and_summary():
    specs = [
        RunSpec(TINY, "nearest", 0, 1.0),
        RunSpec(TINY, "aco", 0, 1.0),
        RunSpec(str(INSTANCES / "ten_moves.yaml"), "fcfs", 0, 1.0),
    ]
    runs = run_sweep(specs, workers=1)
    assert list(runs["solver"]) == ["nearest", "aco", "fcfs"]
    assert runs["valid"].all()
    aco = runs.iloc[1]
    assert aco.cost == 10 and pd.isna(aco.optimum)  # no optima.csv beside tiny.atsp
    table = summarise(runs)
    assert set(table["solver"]) == {"nearest", "aco", "fcfs"}


def test_a_failing_solver_is_a_row_not_a_crash():
    runs = run_sweep([RunSpec(TINY, "no-such-solver", 0, 1.0)])
    assert runs.iloc[0].status == "error" and not runs.iloc[0].valid
