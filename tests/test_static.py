"""``static``: a registered solver that re-times the plan it is given, and the seam's
warm order: what a solver takes beside the problem is declared, not found by looking."""

from __future__ import annotations

import pytest

import yardopt
from solvers.static import Static
from tests.conftest import INSTANCES
from yardopt.errors import InvalidArgument, UnsupportedProblem
from yardopt.generate import with_cranes
from yardopt.solver import Capabilities


@pytest.fixture(scope="module")
def ten():
    return yardopt.read_instance(INSTANCES / "ten_moves.yaml")


@pytest.fixture(scope="module")
def two(ten):
    return with_cranes(ten, 2)


def _dispatch_order(result):
    """A result's dispatch order as move ids (by pick, then crane)."""
    return list(result.schedule.sort_values(["pick", "crane"])["move"])


def test_static_is_registered_with_what_it_takes():
    assert yardopt.available_solvers()["static"] is Static
    takes = Static.capabilities
    assert takes.needs_warm_start and takes.warm_start and takes.warm_order
    assert {"needs a warm start", "dispatch order", "re-planning"} <= set(takes.words())


def test_static_without_a_plan_is_refused_before_it_runs(ten):
    with pytest.raises(UnsupportedProblem, match="static re-times a given plan: it needs one"):
        yardopt.solve(ten, "static")


def test_static_returns_the_plan_it_is_given(ten):
    plan = yardopt.solve(ten, "nearest")
    kept = yardopt.solve(ten, "static", warm_start=plan.routes)
    assert kept.routes == plan.routes and kept.cost == plan.cost
    assert kept.iterations == 1 and "re-timed" in kept.message
    by_id = yardopt.solve(ten, "static", warm_start=list(plan.sequences.values()))
    assert by_id.routes == plan.routes


def test_static_keeps_the_dispatch_order_where_cranes_meet(two):
    plan = yardopt.solve(two, "fleet", max_iterations=300, seed=1)
    order = _dispatch_order(plan)
    kept = yardopt.solve(two, "static", warm_start=plan.routes, warm_order=order)
    index = {m: i + 1 for i, m in enumerate(plan.move_ids)}
    assert kept.order == tuple(index[m] for m in order)
    problem = yardopt.build_problem(two)
    worked = problem.objective_value(plan.routes, kept.order).scaled(problem.unit)
    assert kept.cost == worked


def test_an_order_the_routes_cannot_keep_leaves_the_routes_to_time_it(two):
    plan = yardopt.solve(two, "fcfs")
    backwards = [m for route in plan.sequences.values() for m in route][::-1]
    kept = yardopt.solve(two, "static", warm_start=plan.routes, warm_order=backwards)
    assert kept.routes == plan.routes and kept.order is None and kept.cost == plan.cost


def test_a_warm_order_needs_its_warm_start_and_a_solver_that_declares_it(ten, two):
    plan = yardopt.solve(two, "fcfs")
    order = [m for route in plan.sequences.values() for m in route]
    with pytest.raises(InvalidArgument, match="give warm_start"):
        yardopt.solve(two, "fleet", warm_order=order, max_iterations=10)
    one = yardopt.solve(ten, "fcfs")
    with pytest.raises(UnsupportedProblem, match="aco does not take a dispatch order"):
        yardopt.solve(ten, "aco", warm_start=one.routes, warm_order=list(one.routes[0]))
    with pytest.raises(UnsupportedProblem, match="warm order names unknown move 'NOPE'"):
        yardopt.solve(two, "static", warm_start=plan.routes, warm_order=["NOPE"])


@pytest.mark.parametrize(
    ("given", "reason"),
    [
        ({"warm_start": True, "warm_order": False}, "x does not start from a given plan"),
        ({"warm_start": False, "warm_order": True}, "x does not take a dispatch order"),
        ({"warm_start": False, "warm_order": False}, None),
    ],
)
def test_what_a_call_gives_against_plain_capabilities(given, reason):
    answer = Capabilities().call_reason("x", **given)
    assert answer == reason if reason is None else answer.startswith(reason)


@pytest.mark.parametrize("reserve", [-1.0, float("nan"), float("inf"), "1", True])
def test_a_reserve_is_seconds(ten, reserve):
    with pytest.raises(InvalidArgument, match="reserve must be seconds >= 0"):
        yardopt.solve(ten, "nearest", reserve=reserve)


def test_a_reserve_is_a_share_of_the_one_clock(two):
    # the caller keeps all of the limit: the search stops at once, on the call's clock
    result = yardopt.solve(two, "fleet", time_limit=0.5, reserve=0.5, seed=0)
    assert result.stop_reason == "time_limit" and result.iterations <= 2000
