"""Baselines: valid schedules, fcfs is arrival order, nearest beats fcfs where it should."""

from __future__ import annotations

import numpy as np
import pytest

import yardopt
from solvers import SOLVERS
from solvers.dispatch import greedy_route
from yardopt import Problem, schedule_problems

BASELINES = ["fcfs", "nearest"]


@pytest.mark.parametrize("solver", BASELINES)
@pytest.mark.parametrize("name", ["ten_moves", "prncs_55", "mixed_150"])
def test_baselines_give_valid_schedules(solver, name, request):
    inst = request.getfixturevalue(name)
    result = yardopt.solve(inst, solver)
    assert schedule_problems(inst, result.schedule) == []
    assert sorted(result.sequences["RMG1"]) == sorted(m.id for m in inst.moves)
    assert result.objective[-1] == pytest.approx(result.kpis["makespan"])
    assert result.status in ("feasible", "optimal")


def test_fcfs_is_arrival_order_with_ties_in_file_order(ten_moves):
    seq = yardopt.solve(ten_moves, "fcfs").sequences["RMG1"]
    assert seq == ["M01", "M03", "M04", "M06", "M09", "M10", "M02", "M08", "M05", "M07"]


def test_nearest_not_worse_than_fcfs_on_the_55_container_train(prncs_55):
    fcfs = yardopt.solve(prncs_55, "fcfs").kpis
    nearest = yardopt.solve(prncs_55, "nearest").kpis
    assert nearest["makespan"] <= fcfs["makespan"]
    assert nearest["empty_travel"] <= fcfs["empty_travel"]


def test_nearest_is_the_nearest_neighbour_tour_on_a_matrix():
    m = np.array([[0, 5, 1, 9], [5, 0, 9, 2], [1, 9, 0, 3], [9, 2, 3, 0]])
    assert greedy_route(Problem.from_matrix(m)) == (2, 3, 1)


@pytest.mark.parametrize("solver", BASELINES)
def test_same_seed_same_result(solver, mixed_150):
    a = yardopt.solve(mixed_150, solver, seed=3)
    b = yardopt.solve(mixed_150, solver, seed=3)
    assert a.routes == b.routes and a.objective == b.objective


def test_registry_declares_capabilities():
    for name, solver in SOLVERS.items():
        assert solver.name == name
        assert callable(solver.supports) and solver.capabilities.words() is not None
        assert solver.description
