"""The OR-Tools routing adapter: release times, fixed start, warm starts."""

from __future__ import annotations

import numpy as np
import pytest

import yardopt
from yardopt import Problem, schedule_problems


def test_solves_a_matrix():
    m = np.array([[0, 1, 9, 9], [9, 0, 2, 9], [9, 9, 0, 3], [4, 9, 9, 0]])
    result = yardopt.solve(Problem.from_matrix(m, "tiny"), "ortools", time_limit=1)
    assert result.cost == (10,) and result.routes == ((1, 2, 3),)


@pytest.mark.parametrize("objective", ["makespan", "empty_travel", "makespan_waiting"])
def test_release_times_and_fixed_start_pass_the_validator(ten_moves, objective):
    result = yardopt.solve(ten_moves, "ortools", time_limit=1, objective=objective)
    assert schedule_problems(ten_moves, result.schedule) == []
    release = result.schedule["release"].fillna(0)
    assert (result.schedule["pick"] >= release - 1e-9).all()
    first = result.schedule.iloc[0]
    assert (first.from_x, first.from_y, first.from_z) == ten_moves.cranes[0].start


def test_warm_start_is_never_worse(prncs_55):
    start = yardopt.solve(prncs_55, "nearest")
    result = yardopt.solve(prncs_55, "ortools", time_limit=1, warm_start=start.routes)
    assert result.cost <= start.cost


def test_unknown_strategy():
    with pytest.raises(yardopt.UnsupportedProblem, match="unknown strategy"):
        yardopt.solve(
            Problem.from_matrix(np.ones((3, 3))), "ortools", options={"metaheuristic": "magic"}
        )
