"""The solver seam (yardopt/solver.py): what a solver declares, what a call may give it,
and the context it runs in (the best so far, the stop reasons, the re-costed result)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import yardopt
from yardopt.errors import SolverError, UnsupportedProblem
from yardopt.objectives import COMPONENTS, Cost
from yardopt.solver import Capabilities, SolveContext, SolverBase, check_supported
from yardopt.stop import MaxIterations

from .conftest import INSTANCES

EVERYTHING = Capabilities(
    several_cranes=True,
    release_times=True,
    precedence=True,
    components=frozenset(COMPONENTS),
    lexicographic=True,
    held_cranes=True,
)


@pytest.fixture(scope="module")
def one_crane():
    return yardopt.build_problem(yardopt.read_instance(INSTANCES / "ten_moves.yaml"))


@pytest.fixture(scope="module")
def two_cranes():
    return yardopt.build_problem(yardopt.read_instance(INSTANCES / "prncs_55_2rmg.yaml"))


def _waiting_on(problem, first: int, then: int):
    return dataclasses.replace(problem, precedence=np.array([[first, then]], dtype=np.int64))


@pytest.mark.parametrize(
    ("taken_away", "change", "says"),
    [
        ({"several_cranes": False}, "two cranes", "plans one crane only; this problem has 2"),
        ({"precedence": False}, "precedence", "moves that wait for others"),
        ({"release_times": False}, None, "does not handle release times"),
        ({"held_cranes": False}, "held", "cranes still busy when the plan begins"),
        ({"components": frozenset({"empty_travel"})}, None, "does not optimise lateness"),
        ({"lexicographic": False}, "one level", "does not optimise lexicographic"),
        ({"lexicographic": False}, None, "does not optimise lexicographic objectives"),
        ({"max_moves": 5}, None, "takes at most 5 moves, this problem has 10"),
        ({"open_paths": False}, None, "solves closed tours only"),
        ({"closed_tours": False}, "closed", "plans open crane paths, not closed tours"),
    ],
)
def test_each_missing_capability_gives_its_reason(one_crane, two_cranes, taken_away, change,
                                                   says):  # fmt: skip
    problem = {
        None: one_crane,
        "two cranes": two_cranes,
        "precedence": _waiting_on(one_crane, 1, 2),
        "held": dataclasses.replace(one_crane, ready=np.array([30], dtype=np.int64)),
        "one level": one_crane.with_objective("empty_travel"),
        "closed": dataclasses.replace(one_crane.with_objective("empty_travel"), closed=True),
    }[change]
    if change == "one level":
        # one level is no lexicographic objective: only a problem of several is refused
        assert dataclasses.replace(EVERYTHING, **taken_away).reason("x", problem) is None
        return
    assert EVERYTHING.reason("x", problem) is None
    reason = dataclasses.replace(EVERYTHING, **taken_away).reason("x", problem)
    assert reason is not None and reason.startswith("x ") and says in reason


def test_a_timeless_objective_ignores_release_times(one_crane):
    # the tour's length does not depend on when moves are released
    travel = one_crane.with_objective("empty_travel")
    assert Capabilities().reason("x", travel) is None
    assert Capabilities().reason("x", one_crane) is not None


@pytest.mark.parametrize(
    ("declared", "given", "says"),
    [
        ({}, {"warm_start": True, "warm_order": False}, "does not start from a given plan"),
        ({"warm_start": True}, {"warm_start": True, "warm_order": True},
         "does not take a dispatch order"),
        ({"warm_start": True, "needs_warm_start": True},
         {"warm_start": False, "warm_order": False}, "needs one (warm_start)"),
        ({"warm_start": True, "warm_order": True}, {"warm_start": True, "warm_order": True},
         None),
        ({}, {"warm_start": False, "warm_order": False}, None),
    ],
)  # fmt: skip
def test_what_a_call_gives_is_checked_against_the_declaration(declared, given, says):
    reason = Capabilities(**declared).call_reason("x", **given)
    assert (reason is None) if says is None else (says in (reason or ""))


def test_the_words_name_what_is_declared():
    words = Capabilities(several_cranes=True, warm_order=True, max_moves=15).words()
    assert words == ["several cranes", "dispatch order", "<= 15 moves"]
    assert Capabilities().words() == []


def test_check_supported_raises_the_solvers_reason(two_cranes):
    class OneCrane(SolverBase):
        name = "one_crane"
        capabilities = Capabilities(release_times=True, lexicographic=True)

    with pytest.raises(UnsupportedProblem, match="one_crane plans one crane only"):
        check_supported(OneCrane, two_cranes)


def _context(problem, **kwargs) -> SolveContext:
    return SolveContext(problem, "x", kwargs.pop("stop", MaxIterations(1_000)), **kwargs)


def test_offer_keeps_only_improvements_and_tells_the_callbacks(one_crane):
    heard = []
    context = _context(one_crane, callbacks=[heard.append])
    assert context.offer((5.0, 100.0, 10.0))
    assert not context.offer((5.0, 100.0, 10.0))  # a tie is no improvement
    assert not context.offer((6.0, 0.0, 0.0))  # the first level decides
    assert context.offer((5.0, 90.0, 50.0))
    assert [step.best[1] for step in heard] == [100.0 * one_crane.unit, 90.0 * one_crane.unit]
    assert len(context.history) == 2 and context.best == Cost((5.0, 90.0, 50.0))


def test_the_stop_reason_is_the_criterion_the_time_or_ctrl_c(one_crane):
    context = _context(one_crane, stop=MaxIterations(3))
    assert not context.stopped(2)
    assert context.stopped(3) and context.stop_reason == "iterations"
    context.interrupted = True
    assert context.stopped() and context.stop_reason == "interrupted"
    assert context.time_left() == 0.0 and context.time_up()


def test_the_same_seed_gives_the_same_draws(one_crane):
    draws = [_context(one_crane, seed=seed).rng().integers(0, 10**9, 5) for seed in (7, 7, 8)]
    assert (draws[0] == draws[1]).all() and not (draws[0] == draws[2]).all()


def test_the_result_is_re_costed_on_the_problem(one_crane):
    context = _context(one_crane)
    routes = [list(range(1, one_crane.n_moves + 1))]
    context.offer((0.0, 0.0, 0.0))  # the solver's own bookkeeping is not believed
    result = context.result(routes)
    assert result.cost == one_crane.objective_value(one_crane.check_routes(routes))
    assert result.routes == one_crane.check_routes(routes)


def test_an_invalid_plan_is_the_solvers_fault(one_crane):
    with pytest.raises(SolverError, match="x returned an invalid plan"):
        _context(one_crane).result([[1, 2, 2]])


def test_the_result_never_worsens_the_warm_start(one_crane):
    good = yardopt.solve(one_crane, "nearest").routes
    worse = [list(reversed(good[0]))]
    assert one_crane.objective_value(worse) > one_crane.objective_value(good)
    result = _context(one_crane, warm_start=good).result(worse)
    assert result.routes == good and "kept the warm start" in result.message
