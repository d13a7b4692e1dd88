"""Peer solvers (optional extra [peers]): same protocol, same checks."""

from __future__ import annotations

import numpy as np
import pytest

import yardopt
from yardopt import Problem

MATRIX = np.array([[0, 1, 9, 9], [9, 0, 2, 9], [9, 9, 0, 3], [4, 9, 9, 0]])


@pytest.mark.parametrize(("solver", "package"), [("lkh", "elkai"), ("pyvrp", "pyvrp")])
def test_peer_solves_an_asymmetric_matrix(solver, package):
    pytest.importorskip(package)
    result = yardopt.solve(Problem.from_matrix(MATRIX, "tiny"), solver, time_limit=1)
    assert result.cost == (10,) and result.routes == ((1, 2, 3),)


@pytest.mark.parametrize(("solver", "package"), [("lkh", "elkai"), ("pyvrp", "pyvrp")])
def test_peer_refuses_release_times(solver, package, ten_moves):
    pytest.importorskip(package)
    with pytest.raises(yardopt.UnsupportedProblem, match="release times"):
        yardopt.solve(ten_moves, solver, time_limit=1)
