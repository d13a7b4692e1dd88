"""Exact solvers: CP-SAT agrees with Held-Karp, proves the small TSPLIB records."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from yardopt import Problem, UnsupportedProblem, schedule_problems
from yardopt.io.tsplib import read_tsplib
from yardopt.timing.problem import NO_DUE

from .conftest import SHARED

ATSP = SHARED / "data" / "tsplib" / "atsp"
needs_shared = pytest.mark.skipif(not ATSP.exists(), reason="../shared is not beside the repo")
ONE_WORKER = {"workers": 1, "hint_seconds": 0.2}


@st.composite
def yard_problems(draw):
    """Random one-crane problems: travel, service, optional release times.

    With release times at most 9 moves: one CP-SAT worker proves those within 5 s (40
    seeds measured, the worst 4.9 s), while some of 12 took over 60 s (the default
    limit), and the test asks for a proof."""
    timed = draw(st.booleans())
    n = draw(st.integers(2, 9 if timed else 12)) + 1
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    travel = rng.integers(0, 200, (1, n, n))
    service = np.concatenate([[0], rng.integers(10, 100, n - 1)])[None]
    release = np.concatenate([[0], rng.integers(0, 1500, n - 1)]) if timed else np.zeros(n)
    return Problem.from_travel(
        travel,
        name="random",
        service=service,
        release=release,
        due=np.full(n, NO_DUE),
        eligible=np.ones((1, n), bool),
        objective=yardopt.parse_objective("makespan"),
    )


@settings(max_examples=25, deadline=None)
@given(yard_problems())
def test_exact_agrees_with_held_karp(problem):
    exact = yardopt.solve(problem, "exact", options=ONE_WORKER)
    oracle = yardopt.solve(problem, "held_karp")
    assert exact.status == "optimal"
    assert exact.cost == oracle.cost
    assert exact.bound <= exact.cost


@settings(max_examples=15, deadline=None)
@given(st.integers(3, 12), st.integers(0, 2**32 - 1))
def test_exact_agrees_with_held_karp_on_closed_tours(n, seed):
    matrix = np.random.default_rng(seed).integers(0, 1000, (n, n))
    problem = Problem.from_matrix(matrix)
    assert (
        yardopt.solve(problem, "exact", options=ONE_WORKER).cost
        == yardopt.solve(problem, "held_karp").cost
    )


@needs_shared
@pytest.mark.parametrize(("name", "optimum"), [("br17", 39), ("ftv33", 1286), ("p43", 5620)])
def test_exact_proves_small_records(name, optimum):
    inst = read_tsplib(ATSP / f"{name}.atsp")
    result = yardopt.solve(inst.problem(), "exact", time_limit=60, options=ONE_WORKER)
    assert result.status == "optimal" and result.cost == (optimum,) == result.bound


@pytest.mark.parametrize("objective", ["makespan", "terminal"])
def test_exact_on_a_yard_instance_is_valid_and_at_least_as_good(ten_moves, objective):
    exact = yardopt.solve(
        ten_moves, "exact", time_limit=30, objective=objective, options=ONE_WORKER
    )
    assert schedule_problems(ten_moves, exact.schedule) == []
    assert exact.status == "optimal" and exact.bound == exact.cost
    for other in ("fcfs", "nearest", "held_karp", "aco"):
        solver = yardopt.available_solvers()[other]
        problem = yardopt.build_problem(ten_moves, objective=objective)
        if solver.supports(problem) is None:
            assert (
                exact.cost
                <= yardopt.solve(ten_moves, other, objective=objective, max_iterations=20).cost
            )


def test_warm_start_hint_is_never_worse(ten_moves):
    start = yardopt.solve(ten_moves, "nearest")
    result = yardopt.solve(
        ten_moves, "exact", time_limit=5, warm_start=start.routes, options={"workers": 1}
    )
    assert result.cost <= start.cost


def test_held_karp_refuses_large_problems():
    with pytest.raises(UnsupportedProblem, match="at most"):
        yardopt.solve(Problem.from_matrix(np.ones((20, 20))), "held_karp")


@pytest.mark.parametrize("weight", [1.0, 0.5])
def test_truck_waiting_objective_with_any_weight(ten_moves, weight):
    # a fractional weight scales CP-SAT's objective: the bound must come back unscaled
    result = yardopt.solve(
        ten_moves, "exact", objective="makespan_waiting", waiting_weight=weight, options=ONE_WORKER
    )
    assert result.status == "optimal" and result.bound[0] == pytest.approx(result.cost[0])
    assert result.objective[0] == pytest.approx(
        result.kpis["makespan"] + weight * result.kpis["truck_wait_total"]
    )
    other = yardopt.solve(ten_moves, "nearest", objective="makespan_waiting", waiting_weight=weight)
    assert result.cost <= other.cost
