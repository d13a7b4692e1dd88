"""The trucks' chain bound (yardopt.timing.waiting_bound) stays below every plan: random
plans of random matrices (no triangle inequality), `nearest`'s and `fleet`'s plans of
generated days, and `exact`'s proven optimum of small crowded days."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import yardopt
from yardopt import Problem
from yardopt.generate import day
from yardopt.timing.bounds import _fastest_service, component_bounds, earliest_completion
from yardopt.timing.problem import NO_DUE
from yardopt.timing.waiting_bound import gantry_speed, precedence_gaps, truck_chain_bound


def _chain(problem: Problem) -> float:
    fastest = _fastest_service(problem)
    value = truck_chain_bound(problem, earliest_completion(problem) - fastest, fastest)
    assert value is not None
    return value


def _waiting(problem: Problem, routes) -> float:
    return problem.components(routes)["truck_waiting"]


@st.composite
def random_truck_problems(draw):
    """One to three cranes, random travel (no triangle inequality), service, releases,
    arrivals at or before the release, some moves only some cranes may do."""
    n = draw(st.integers(2, 9)) + 1
    k = draw(st.integers(1, 3))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    travel = rng.integers(0, 120, (k, n, n))
    service = np.concatenate([np.zeros((k, 1)), rng.integers(5, 60, (k, n - 1))], axis=1)
    release = np.concatenate([[0], rng.integers(0, 300, n - 1)])
    arrival = release - rng.integers(0, 30, n) * (rng.random(n) < 0.3)
    arrival[0] = 0
    eligible = rng.random((k, n)) < 0.7
    eligible[rng.integers(0, k, n), np.arange(n)] = True
    return Problem.from_travel(
        travel,
        name="trucks",
        service=service,
        release=release,
        due=np.full(n, NO_DUE),
        eligible=eligible,
        objective=yardopt.parse_objective("truck_waiting"),
        truck_moves=np.concatenate([[0], rng.integers(0, 3, n - 1)]),
        truck_arrival=np.maximum(arrival, 0),
        ready=rng.integers(0, 50, k) * (rng.random(k) < 0.5),
    )


@settings(max_examples=80, deadline=None)
@given(random_truck_problems(), st.integers(0, 2**32 - 1))
def test_the_chain_bound_is_below_every_plan(problem, seed):
    rng = np.random.default_rng(seed)
    routes: list[list[int]] = [[] for _ in range(problem.n_cranes)]
    for node in rng.permutation(np.arange(1, problem.n_nodes)):
        able = np.flatnonzero(problem.eligible[:, node])
        routes[int(rng.choice(able))].append(int(node))
    waiting = _waiting(problem, routes)
    assert _chain(problem) <= waiting + 1e-6
    values, _ = component_bounds(problem)
    assert values["truck_waiting"] <= waiting + 1e-6


def _crowded_day(seed: int, trucks: int, squeeze: int, cranes: int = 2) -> Problem:
    """A small generated day (one train, gate trucks), its times divided by ``squeeze``
    so the trucks crowd the cranes; truck waiting alone is minimised."""
    instance = day(1, 1, trucks, cranes, 4.0, seed=seed, tracks=1, track_length=60.0)
    problem = yardopt.build_problem(instance, objective="truck_waiting")
    return dataclasses.replace(
        problem,
        release=problem.release // squeeze,
        truck_arrival=problem.truck_arrival // squeeze,
        due=np.full(problem.n_nodes, NO_DUE),
    )


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.filter_too_much])
@given(st.integers(0, 2**16), st.integers(3, 6), st.integers(2, 30))
def test_bounds_never_exceed_the_proven_optimum(seed, trucks, squeeze):
    problem = _crowded_day(seed, trucks, squeeze)
    exact = yardopt.solve(problem, "exact", time_limit=20, options={"workers": 1})
    assume(exact.status == "optimal")
    optimum = exact.cost[0] / problem.unit  # the result is in seconds
    values, _ = component_bounds(problem)
    assert values["truck_waiting"] <= optimum * (1 + 1e-9) + 1e-6
    assert _chain(problem) <= optimum * (1 + 1e-9) + 1e-6


@pytest.mark.parametrize("seed", [0, 1])
def test_bounds_are_below_the_plans_of_a_day(seed):
    instance = day(2, 4, 30, 3, 6.0, seed=seed, tracks=2, track_length=120.0)
    problem = yardopt.build_problem(instance)
    values, _ = component_bounds(problem)
    for solver, limit in (("nearest", None), ("fleet", 2.0)):
        result = yardopt.solve(instance, solver, time_limit=limit, seed=seed)
        assert values["truck_waiting"] <= _waiting(problem, result.routes) + 1e-6
        assert _chain(problem) <= _waiting(problem, result.routes) + 1e-6


def test_the_gantry_speed_bounds_every_time():
    problem = yardopt.build_problem(day(2, 4, 30, 3, 6.0, seed=0, tracks=2, track_length=120.0))
    speed = gantry_speed(problem)
    assert 0 < speed < np.inf
    x_pick, x_drop = problem.pick_x, problem.drop_x
    for m in range(problem.matrices.shape[0]):
        distance = np.abs(x_drop[1:, None] - x_pick[None, 1:])
        np.fill_diagonal(distance, 0.0)
        assert (problem.matrices[m, 1:, 1:] * speed >= distance - 1e-9).all()
    assert (problem.service[:, 1:] * speed >= np.abs(x_drop - x_pick)[1:] - 1e-9).all()


def test_a_successor_waits_for_the_gantry_or_the_clearance():
    problem = yardopt.build_problem(day(2, 4, 30, 3, 6.0, seed=0, tracks=2, track_length=120.0))
    assert problem.precedence.size
    gaps = precedence_gaps(problem)
    assert (gaps >= 0).all() and gaps.max() > 0
    done = earliest_completion(problem)
    service = _fastest_service(problem)
    for (before, after), gap in zip(problem.precedence.tolist(), gaps.tolist(), strict=True):
        assert done[after] - service[after] >= done[before] + gap


def test_the_clearance_on_arrays_is_the_timings_own():
    from yardopt.timing.interference_kernels import clearance, ticks
    from yardopt.timing.waiting_bound import _clearance_ticks

    problem = yardopt.build_problem(day(2, 4, 30, 3, 6.0, seed=1, tracks=2, track_length=120.0))
    rails = problem.rails
    rng = np.random.default_rng(0)
    first = rng.integers(1, problem.n_nodes, 200)
    then = rng.integers(1, problem.n_nodes, 200)
    pick, drop = problem.pick_x, problem.drop_x
    lo, hi = np.minimum(pick, drop), np.maximum(pick, drop)
    for u in range(problem.n_cranes):
        for w in range(problem.n_cranes):
            if u == w:
                continue
            got = _clearance_ticks(problem, u, w, first, then)
            for a, (i, j) in enumerate(zip(first, then, strict=True)):
                d = clearance(u, w, drop[i], lo[i], hi[i], pick[j], lo[j], hi[j], rails.safety)
                assert got[a] == (ticks(d, rails.speed) if d >= 0 else 0)
