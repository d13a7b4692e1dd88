"""The twins' order in the one-crane model (solvers.exact.twins): optima survive it."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from solvers.exact.twins import ordered_route, twin_groups
from yardopt import Problem
from yardopt.io.tsplib import read_tsplib
from yardopt.timing.problem import NO_DUE

from .test_exact import ATSP, ONE_WORKER, needs_shared


def with_twins(rng: np.random.Generator, n: int, copies: int) -> np.ndarray:
    """A random matrix (no triangle inequality) in which ``copies`` nodes are copies of
    others: the same row and column, and one cost either way between the two."""
    matrix = rng.integers(0, 1000, (n, n))
    for twin in rng.choice(np.arange(2, n), size=copies, replace=False):
        original = int(rng.integers(1, twin))
        matrix[twin, :] = matrix[original, :]
        matrix[:, twin] = matrix[:, original]
        matrix[twin, original] = matrix[original, twin] = rng.integers(0, 1000)
    np.fill_diagonal(matrix, 0)
    return matrix


@settings(max_examples=20, deadline=None)
@given(st.integers(5, 12), st.integers(0, 2**32 - 1), st.booleans(), st.booleans())
def test_exact_agrees_with_held_karp_with_twins(n, seed, closed, hint):
    rng = np.random.default_rng(seed)
    matrix = with_twins(rng, n, int(rng.integers(1, n - 3)))
    if closed:
        problem = Problem.from_matrix(matrix)
    else:  # an open path: the makespan without releases, service per node
        service = np.concatenate([[0], np.full(n - 1, 30)])[None]
        problem = Problem.from_travel(
            matrix[None],
            name="twins",
            service=service,
            release=np.zeros(n),
            due=np.full(n, NO_DUE),
            eligible=np.ones((1, n), bool),
            objective=yardopt.parse_objective("makespan"),
        )
    options = {**ONE_WORKER, "hint_seconds": 0.2 if hint else 0.0}
    exact = yardopt.solve(problem, "exact", options=options)
    assert exact.status == "optimal"
    assert exact.cost == yardopt.solve(problem, "held_karp").cost
    assert exact.bound <= exact.cost


def test_a_warm_start_against_the_twins_order_is_relabelled():
    rng = np.random.default_rng(7)
    matrix = with_twins(rng, 10, 4)
    problem = Problem.from_matrix(matrix)
    groups = twin_groups(matrix)
    assert groups
    # every group visited against index order
    backwards = tuple(sorted(range(1, 10), reverse=True))
    exact = yardopt.solve(problem, "exact", warm_start=[backwards], options=ONE_WORKER)
    assert exact.status == "optimal"
    assert exact.cost == yardopt.solve(problem, "held_karp").cost


def test_ordered_route_keeps_the_cost():
    matrix = with_twins(np.random.default_rng(3), 12, 5)
    groups = twin_groups(matrix)
    route = tuple(np.random.default_rng(4).permutation(np.arange(1, 12)).tolist())
    ordered = ordered_route(route, groups)
    tour, relabelled = np.array([0, *route]), np.array([0, *ordered])
    assert sorted(ordered) == sorted(route)
    assert (
        matrix[tour, np.roll(tour, -1)].sum() == matrix[relabelled, np.roll(relabelled, -1)].sum()
    )
    for group in groups:
        assert [v for v in ordered if v in group] == group


@needs_shared
def test_twin_groups_of_p43():
    groups = twin_groups(read_tsplib(ATSP / "p43.atsp").matrix)
    assert len(groups) == 13 and sum(map(len, groups)) == 34
    assert [1, 2, 3] in groups and [8, 9, 10, 11] in groups


def test_no_twins_in_a_random_matrix():
    assert twin_groups(np.random.default_rng(0).integers(0, 1000, (30, 30))) == []


@pytest.mark.parametrize("twins", [True, False])
def test_the_option_turns_it_off(twins):
    problem = Problem.from_matrix(with_twins(np.random.default_rng(5), 9, 3))
    result = yardopt.solve(problem, "exact", options={**ONE_WORKER, "twins": twins, "prune": False})
    assert ("twins" in result.message) == twins
    assert result.cost == yardopt.solve(problem, "held_karp").cost


@settings(max_examples=50, deadline=None)
@given(st.integers(3, 25), st.integers(0, 2**32 - 1))
def test_twin_groups_are_the_pairs_a_comparison_of_every_pair_finds(n, seed):
    # few distinct costs, so that twins (and near-twins) are common
    matrix = np.random.default_rng(seed).integers(0, 3, (n, n))
    pairs = set()
    for i in range(1, n):
        for j in range(i + 1, n):
            other = [k for k in range(n) if k not in (i, j)]
            if (
                matrix[i, j] == matrix[j, i]
                and (matrix[i, other] == matrix[j, other]).all()
                and (matrix[other, i] == matrix[other, j]).all()
            ):
                pairs.add((i, j))
    groups = twin_groups(matrix)
    found = {(a, b) for g in groups for k, a in enumerate(g) for b in g[k + 1 :]}
    assert found == pairs
