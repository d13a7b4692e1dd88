"""Lower bounds never exceed an optimum and are cheap at thousands of moves."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from yardopt import Problem
from yardopt.io.tsplib import read_tsplib
from yardopt.timing.bounds import assignment_bound, assignment_duals, earliest_completion

from .conftest import SHARED

ATSP = SHARED / "data" / "tsplib" / "atsp"


@pytest.mark.skipif(not ATSP.exists(), reason="../shared is not beside the repo")
@pytest.mark.parametrize("path", sorted(ATSP.glob("*.atsp")), ids=lambda p: p.stem)
def test_bound_never_exceeds_the_optimum(path):
    inst = read_tsplib(path)
    assert assignment_bound(inst.problem()) <= inst.optimum


@settings(max_examples=20, deadline=None)
@given(st.integers(3, 9), st.integers(0, 2**32 - 1))
def test_bound_below_held_karp(n, seed):
    problem = Problem.from_matrix(np.random.default_rng(seed).integers(0, 100, (n, n)))
    assert assignment_bound(problem) <= yardopt.solve(problem, "held_karp").cost[0]


def test_duals_price_every_arc_non_negatively():
    cost = np.random.default_rng(3).integers(1, 50, (12, 12))
    value, u, v = assignment_duals(cost)
    reduced = cost - u[:, None] - v[None, :]
    off = ~np.eye(12, dtype=bool)
    assert (reduced[off] >= -1e-6).all()
    assert value == pytest.approx(assignment_bound(Problem.from_matrix(cost)))


def test_release_times_raise_the_bound(ten_moves):
    p = yardopt.build_problem(ten_moves, objective="makespan")
    release_part = (p.release[1:] + p.service[0, 1:]).max()
    assert assignment_bound(p) >= release_part


def test_no_move_is_done_before_its_crane_is_free(ten_moves):
    # a re-plan's cranes are busy until now or later: "could leave on time, earliest
    # possible 581 s" was said of a train at 3,000 s
    problem = yardopt.build_problem(ten_moves, objective="makespan")
    busy = dataclasses.replace(problem, ready=np.array([30_000], dtype=np.int64))
    later = earliest_completion(busy)
    assert (later[1:] >= 30_000 + problem.service[0, 1:]).all()
    assert (later >= earliest_completion(problem)).all()
    # still a bound: no plan of the busy crane ends before it
    makespan = busy.objective_value(yardopt.solve(busy, "nearest").routes)[0]
    assert makespan >= later[1:].max()


def test_solve_reports_bound_and_gap(prncs_55):
    result = yardopt.solve(prncs_55, "nearest", objective="makespan")
    assert 0 < result.bound[0] <= result.cost[0] and result.gap is not None
    assert "bound" in result.summary()
    every = yardopt.solve(prncs_55, "nearest")  # each component has its bound and method
    assert set(every.component_bounds) == set(every.components) == set(every.levels)
    assert all(every.component_bounds[c] <= every.components[c] + 1e-6 for c in every.levels)
    assert every.bound_methods["empty_travel"] == "assignment"


@pytest.mark.skipif(not ATSP.exists(), reason="../shared is not beside the repo")
@pytest.mark.parametrize(("name", "at_least"), [("p43", 5611), ("ft53", 6905)])
def test_subtour_lp_is_far_stronger_than_the_assignment(name, at_least):
    from yardopt.timing.bounds import subtour_lp

    inst = read_tsplib(ATSP / f"{name}.atsp")
    value, reduced, cuts = subtour_lp(inst.matrix, time_limit=20)
    assert at_least - 1e-6 <= value <= inst.optimum + 1e-6
    assert value > assignment_bound(inst.problem()) and cuts
    assert (reduced[~np.eye(inst.dimension, dtype=bool)] >= 0).all()


@settings(max_examples=15, deadline=None)
@given(st.integers(3, 9), st.integers(0, 2**32 - 1))
def test_subtour_lp_below_held_karp(n, seed):
    from yardopt.timing.bounds import subtour_lp

    matrix = np.random.default_rng(seed).integers(0, 100, (n, n))
    value, reduced, _ = subtour_lp(matrix)
    optimum = yardopt.solve(Problem.from_matrix(matrix), "held_karp").cost[0]
    assert value <= optimum + 1e-6
    # reduced-cost fixing is safe: the optimal tour's arcs all pass the test
    tour = [0, *yardopt.solve(Problem.from_matrix(matrix), "held_karp").routes[0]]
    assert all(
        value + reduced[a, b] <= optimum + 1e-6
        for a, b in zip(tour, tour[1:] + tour[:1], strict=True)
    )


@st.composite
def truck_problems(draw):
    """Random one- or two-crane problems whose moves have trucks at one end."""
    n = draw(st.integers(2, 9)) + 1
    k = draw(st.integers(1, 2))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    travel = rng.integers(0, 80, (k, n, n))
    service = np.concatenate([np.zeros((k, 1)), rng.integers(5, 60, (k, n - 1))], axis=1)
    release = np.concatenate([[0], rng.integers(0, 400, n - 1)])
    trucks = np.concatenate([[0], rng.integers(0, 3, n - 1)])
    return Problem.from_travel(
        travel,
        name="trucks",
        service=service,
        release=release,
        due=np.full(n, np.iinfo(np.int64).max // 4),
        eligible=np.ones((k, n), bool),
        objective=yardopt.parse_objective("truck_waiting"),
        truck_moves=trucks,
    )


@settings(max_examples=60, deadline=None)
@given(truck_problems(), st.integers(0, 2**32 - 1))
def test_the_queue_bound_is_below_every_plan(problem, seed):
    from yardopt.timing.bounds import queue_bound

    rng = np.random.default_rng(seed)
    nodes = rng.permutation(np.arange(1, problem.n_nodes))
    cut = int(rng.integers(0, nodes.size + 1)) if problem.n_cranes > 1 else nodes.size
    routes = [list(nodes[:cut]), list(nodes[cut:])][: problem.n_cranes]
    if problem.n_cranes == 1:
        routes = [list(nodes)]
    # one crane: its own timeline; two: each alone (no rails, so no interference)
    start, end = problem.times(routes)
    waiting = problem.timed_components(start, end)["truck_waiting"]
    assert queue_bound(problem) <= waiting + 1e-6
