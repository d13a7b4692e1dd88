"""Instance -> integer Problem: shapes, rounding, objectives."""

from __future__ import annotations

import numpy as np
import pytest

from yardopt import ModelError, Problem, build_problem, evaluate
from yardopt.timing.problem import NO_DUE, TIME_UNIT


def test_shapes_and_node_zero(ten_moves):
    p = build_problem(ten_moves)
    assert p.travel.shape == (1, 11, 11) and p.service.shape == (1, 11)
    assert p.service[0, 0] == 0 and (p.cost(0)[:, 0] == 0).all()  # open path: return is free
    assert p.release[2] == round(100 / TIME_UNIT) and p.due[6] == round(1500 / TIME_UNIT)
    assert p.due[1] == NO_DUE
    assert not p.matrices.flags.writeable and not p.start_travel.flags.writeable
    assert p.matrices.dtype == np.int32 and p.matrices.shape == (1, 11, 11)
    assert (p.travel[0, 0] == p.start_travel[0]).all()


def test_cost_is_travel_plus_service(ten_moves):
    p = build_problem(ten_moves)
    c = p.cost(0)
    assert c[3, 5] == p.travel[0, 3, 5] + p.service[0, 5]


def test_matrix_objective_matches_evaluator_without_releases(small):
    p = build_problem(small, objective="makespan")
    route = (3, 1, 2)
    (value,) = p.objective_value([route])
    schedule = evaluate(small, [[n - 1 for n in route]])
    # release of M1 (5 s) is passed long before the crane gets there
    assert value * TIME_UNIT == pytest.approx(schedule.kpis["makespan"], abs=0.5 * 3 * 2)


def test_timeline_waits_for_release(ten_moves):
    p = build_problem(ten_moves)
    picks, ends = p.timeline([2, 1])  # M02 first: its truck comes at 100 s
    assert picks[0] == 1000
    assert ends[1] > ends[0] > picks[0]


def test_check_routes_rejects_bad_routes(ten_moves):
    p = build_problem(ten_moves)
    with pytest.raises(ValueError, match="appears 2 times"):
        p.check_routes([[1, 1, 2, 3, 4, 5, 6, 7, 8, 9]])
    with pytest.raises(ValueError, match="outside"):
        p.check_routes([[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]])
    with pytest.raises(ValueError, match="appears 0 times"):
        p.check_routes([[1, 2, 3]])


def test_from_matrix_closed_tour():
    m = np.array([[0, 1, 9], [9, 0, 2], [3, 9, 0]])
    p = Problem.from_matrix(m, "tiny")
    assert p.objective_value([(1, 2)]) == (1 + 2 + 3,)
    assert p.objective_value([(2, 1)]) == (9 + 9 + 9,)
    with pytest.raises(ModelError, match="square"):
        Problem.from_matrix(np.zeros((2, 3)))


def test_unknown_objective(ten_moves):
    with pytest.raises(ModelError, match="unknown component 'happiness'"):
        build_problem(ten_moves, objective="happiness")


def test_objectives_differ(ten_moves):
    routes = [tuple(range(1, 11))]
    values = {
        o: build_problem(ten_moves, objective=o).objective_value(routes)
        for o in ("makespan", "empty_travel", "makespan_waiting")
    }
    assert values["empty_travel"] < values["makespan"] < values["makespan_waiting"]
    terminal = build_problem(ten_moves).objective_value(routes)
    assert terminal.names == ("lateness", "truck_waiting", "empty_travel", "makespan")
    assert terminal[2:] == (values["empty_travel"][0], values["makespan"][0])
