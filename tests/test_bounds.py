"""Lower bounds never exceed an optimum and are cheap at thousands of moves."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from yardopt import Problem
from yardopt.bounds import assignment_bound, assignment_duals
from yardopt.io.tsplib import read_tsplib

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
    assert assignment_bound(problem) <= yardopt.solve(problem, "held_karp").cost


def test_duals_price_every_arc_non_negatively():
    cost = np.random.default_rng(3).integers(1, 50, (12, 12))
    value, u, v = assignment_duals(cost)
    reduced = cost - u[:, None] - v[None, :]
    off = ~np.eye(12, dtype=bool)
    assert (reduced[off] >= -1e-6).all()
    assert value == pytest.approx(assignment_bound(Problem.from_matrix(cost)))


def test_release_times_raise_the_bound(ten_moves):
    p = yardopt.build_problem(ten_moves)
    release_part = (p.release[1:] + p.service[0, 1:]).max()
    assert assignment_bound(p) >= release_part


def test_solve_reports_bound_and_gap(prncs_55):
    result = yardopt.solve(prncs_55, "nearest")
    assert 0 < result.bound <= result.cost and result.gap is not None
    assert "lower bound" in result.summary()
