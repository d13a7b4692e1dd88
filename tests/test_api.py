"""The public API: solve, Result, warm starts, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

import yardopt
from yardopt import Problem, UnsupportedProblem


def test_solve_returns_a_full_result(ten_moves):
    r = yardopt.solve(ten_moves, "nearest")
    assert r.solver == "nearest" and r.problem == "ten_moves"
    assert set(r.sequences) == {"RMG1"} and len(r.routes[0]) == 10
    assert r.kpis["makespan"] == pytest.approx(r.schedule["end"].max())
    # the cost (in seconds, on the solvers' 0.1 s grid) and the evaluated objective agree
    # to that grid's rounding, level by level (lateness > truck waiting > empty travel >
    # makespan)
    assert r.levels == ("lateness", "truck_waiting", "empty_travel", "makespan")
    assert r.time_unit == "s" and r.unit == 0.1
    for value, seconds in zip(r.cost, r.objective, strict=True):
        assert value == pytest.approx(seconds, abs=0.1 * 2 * 10)
    assert r.objective[3] == pytest.approx(r.kpis["makespan"])
    text = r.summary()
    assert "nearest" in text and "makespan" in text
    json.dumps(r.to_dict())  # JSON-ready
    assert list(r.convergence.columns)[:3] == ["time", "iteration", "best"]


def test_unknown_solver(ten_moves):
    with pytest.raises(UnsupportedProblem, match="unknown solver 'magic'"):
        yardopt.solve(ten_moves, "magic")


def test_bad_warm_start(ten_moves):
    with pytest.raises(UnsupportedProblem, match="unknown move"):
        yardopt.solve(ten_moves, "aco", warm_start=[["M01", "NOPE"]])
    with pytest.raises(UnsupportedProblem, match="not a valid plan: move M02 appears 0 times"):
        yardopt.solve(ten_moves, "aco", warm_start=[["M01"]])
    with pytest.raises(UnsupportedProblem, match="nearest does not start from a given plan"):
        yardopt.solve(ten_moves, "nearest", warm_start=[[m.id for m in ten_moves.moves]])


def test_solve_a_bare_matrix():
    m = np.array([[0, 1, 9], [9, 0, 2], [3, 9, 0]])
    r = yardopt.solve(Problem.from_matrix(m, "tiny"), "nearest")
    assert r.cost == (6,) and r.schedule is None


def test_objective_choice_is_reported(ten_moves):
    r = yardopt.solve(ten_moves, "nearest", objective="makespan_waiting")
    assert r.objective_name == "makespan_waiting"
    assert r.objective == (pytest.approx(r.kpis["makespan"] + r.kpis["truck_wait_total"]),)
    weighted = yardopt.solve(ten_moves, "nearest", objective="makespan=1,truck_waiting=0.5")
    assert weighted.objective == (
        pytest.approx(r.kpis["makespan"] + 0.5 * r.kpis["truck_wait_total"]),
    )


def test_callbacks_hear_progress(ten_moves):
    heard = []
    yardopt.solve(ten_moves, "nearest", callbacks=[heard.append])
    assert heard and heard[-1].solver == "nearest"


@pytest.mark.parametrize(
    ("arguments", "error", "says"),
    [
        ({"time_limit": "2"}, "InvalidArgument", "time limit must be a number"),
        ({"max_iterations": "2"}, "InvalidArgument", "iterations must be a whole number"),
        ({"seed": -5}, "InvalidArgument", "seed must be a whole number >= 0"),
        ({"options": {"antz": 3}}, "UnsupportedProblem", "unknown option 'antz'"),
        ({"options": {"ants": "many"}}, "InvalidArgument", "option ants must be int"),
        ({"options": {"ants": True}}, "InvalidArgument", "option ants must be int"),
        ({"options": {"rho": "x"}}, "InvalidArgument", "option rho must be float or None"),
        ({"objective": "latenes"}, "ModelError", "unknown component 'latenes'"),
        ({"warm_start": [["M01"]]}, "UnsupportedProblem", "move M02 appears 0 times"),
        ({"warm_start": [["M01", "M01"]]}, "UnsupportedProblem", "move M01 appears 2 times"),
        ({"warm_start": [["M99"]]}, "UnsupportedProblem", "unknown move 'M99'"),
    ],
)
def test_bad_arguments_are_named(ten_moves, arguments, error, says):
    with pytest.raises(yardopt.YardoptError) as err:
        yardopt.solve(ten_moves, "aco", **{"max_iterations": 2, **arguments})
    assert type(err.value).__name__ == error and says in str(err.value)


def test_solve_takes_a_path(ten_moves):
    from pathlib import Path

    path = Path(__file__).parents[1] / "instances" / "ten_moves.yaml"
    assert yardopt.solve(str(path), "nearest").cost == yardopt.solve(ten_moves, "nearest").cost


def test_a_solver_is_prepared_once_a_process(monkeypatch):
    """Its kernels stay loaded: the warm-up solves run at the first call only (they
    took 8-20 ms of every later call, outside the limit but inside the user's wait)."""
    from solvers.fleet import Fleet

    yardopt.api.prepare("fleet")
    calls: list[int] = []
    monkeypatch.setattr(Fleet, "prepare", classmethod(lambda cls: calls.append(1)))
    yardopt.api.prepare("fleet")
    yardopt.solve(yardopt.generate.day(2, 10, 20, 2, 4.0, seed=0), "fleet", max_iterations=10)
    assert calls == []
