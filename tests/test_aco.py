"""The ant colony solver: records on small TSPLIB files, determinism, warm starts, yards."""

from __future__ import annotations

import numpy as np
import pytest

import yardopt
from solvers.aco import AntColony
from yardopt import Problem, UnsupportedProblem, schedule_problems
from yardopt.io.tsplib import read_tsplib, tour_cost

from .conftest import SHARED, SigintAt

ATSP = SHARED / "data" / "tsplib" / "atsp"
needs_shared = pytest.mark.skipif(not ATSP.exists(), reason="../shared is not beside the repo")


def _random_problem(n: int, seed: int) -> Problem:
    rng = np.random.default_rng(seed)
    return Problem.from_matrix(rng.integers(1, 100, (n, n)), f"random{n}")


@needs_shared
@pytest.mark.parametrize(("name", "optimum"), [("br17", 39), ("ftv33", 1286)])
def test_small_records(name, optimum):
    inst = read_tsplib(ATSP / f"{name}.atsp")
    result = yardopt.solve(inst.problem(), "aco", time_limit=5, max_iterations=200, seed=1)
    tour = [0, *result.routes[0]]
    assert sorted(tour) == list(range(inst.dimension))
    assert tour_cost(inst.matrix, tour) == result.cost[0] == optimum


@pytest.mark.parametrize("variant", ["acs", "mmas"])
def test_same_seed_same_tour_and_history(variant):
    problem = _random_problem(40, 3)
    runs = [
        yardopt.solve(problem, "aco", max_iterations=30, seed=7, options={"variant": variant})
        for _ in range(2)
    ]
    assert runs[0].routes == runs[1].routes and runs[0].cost == runs[1].cost
    assert [h[1:] for h in runs[0].history] == [h[1:] for h in runs[1].history]


def test_warm_start_with_zero_iterations_is_returned():
    problem = _random_problem(30, 4)
    start = [list(np.random.default_rng(0).permutation(np.arange(1, 30)))]
    result = yardopt.solve(problem, "aco", max_iterations=0, warm_start=start)
    assert result.routes == (tuple(int(v) for v in start[0]),) and result.iterations == 0


def test_warm_start_is_never_worse():
    problem = _random_problem(30, 5)
    start = yardopt.solve(problem, "nearest")
    result = yardopt.solve(problem, "aco", max_iterations=5, warm_start=start.routes)
    assert result.cost <= start.cost


def test_tours_are_valid_permutations_recosted_independently():
    problem = _random_problem(60, 6)
    result = yardopt.solve(problem, "aco", max_iterations=20, seed=2)
    tour = [0, *result.routes[0]]
    assert sorted(tour) == list(range(60))
    matrix = problem.travel[0]
    assert result.cost[0] == sum(
        int(matrix[a, b]) for a, b in zip(tour, tour[1:] + tour[:1], strict=True)
    )


def test_local_search_keeps_asymmetric_costs_right():
    # on a matrix whose reversal is expensive, 2-opt-style reversal would misprice moves
    rng = np.random.default_rng(8)
    m = rng.integers(50, 100, (25, 25))
    m[np.arange(25), (np.arange(25) + 1) % 25] = 1  # the cheap cycle 0 -> 1 -> ... -> 0
    result = yardopt.solve(Problem.from_matrix(m), "aco", max_iterations=50, seed=0)
    assert result.cost == (25,)


def test_fixed_start_on_yard_instances(prncs_55):
    result = yardopt.solve(prncs_55, "aco", max_iterations=3, seed=0)
    assert schedule_problems(prncs_55, result.schedule) == []
    first = result.schedule.iloc[0]
    assert (first.from_x, first.from_y) == tuple(prncs_55.cranes[0].start[:2])
    nearest = yardopt.solve(prncs_55, "nearest")
    assert result.cost <= nearest.cost


def test_yard_without_releases_uses_the_additive_search(small):
    result = yardopt.solve(small, "aco", max_iterations=5, objective="empty_travel")
    assert schedule_problems(small, result.schedule) == []


def test_stops_on_time():
    problem = _random_problem(150, 9)
    result = yardopt.solve(problem, "aco", time_limit=0.5, seed=0)
    assert result.runtime < 1.5 and result.stop_reason == "time_limit"


def test_interrupt_returns_the_best_so_far():
    problem = _random_problem(40, 10)
    result = yardopt.solve(problem, "aco", stop=SigintAt(5), seed=0)
    assert result.stop_reason == "interrupted" and result.iterations == 5
    assert len(result.routes[0]) == 39


@pytest.mark.parametrize(
    "options", [{"variant": "ant-system"}, {"q0": 2}, {"ants": 0}, {"speed": 3}]
)
def test_bad_options(options):
    with pytest.raises(UnsupportedProblem):
        AntColony(**options)
