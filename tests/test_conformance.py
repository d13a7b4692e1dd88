"""Every registered solver against every kind of problem: declarations are true.

For each solver and each problem kind, :meth:`supports` answers first. Where it gives a
reason, :func:`yardopt.solve` must refuse with that reason (and the case is skipped,
showing it). Where it gives none, the solver must run within its limits, return a plan
that its source re-checks independently (the evaluator and validator, GCSPET's rules,
the file's matrix), cost what the problem says it costs, keep to the same seed, stop on
Ctrl-C with its best so far, and never return worse than a warm start it accepts. What
a call gives beside the problem (a warm start, its dispatch order) is checked against the
solver's capabilities before it runs; a solver that needs a warm start (``static``) is
given one (the baseline's plan) and must refuse a call without it with its reason.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

import yardopt
from yardopt import Problem, ScheduleError, UnsupportedProblem
from yardopt.generate import gcspet, with_cranes
from yardopt.registry import solvers
from yardopt.sources import as_source
from yardopt.stop import MaxRuntime

from .conftest import DATA, INSTANCES, SigintAt


@cache
def _kind(name: str):
    """``(source, objective)`` of each kind of problem."""
    ten = yardopt.read_instance(INSTANCES / "ten_moves.yaml")
    train = yardopt.read_instance(DATA / "train_small.yaml")
    rng = np.random.default_rng(11)
    kinds = {
        "closed tour": (Problem.from_matrix(rng.integers(1, 100, (9, 9)), "random9"), None),
        "one crane, additive": (yardopt.read_instance(DATA / "small.yaml"), "empty_travel"),
        "one crane, releases, makespan": (ten, "makespan"),
        "one crane, releases, weighted": (ten, "makespan=1,truck_waiting=0.5"),
        "one crane, lexicographic": (ten, "terminal"),
        "one crane, lateness": (ten, "lateness>makespan"),
        "one crane, train with precedences": (train, "terminal"),
        "two cranes, lexicographic": (with_cranes(ten, 2), "terminal"),
        "two cranes, train": (with_cranes(train, 2), "terminal"),
        "gcspet": (gcspet(8, 2, 0.4, seed=3), None),
        "two cranes, re-planning": (_replanned(with_cranes(ten, 2)), "replan"),
    }
    return kinds[name]


def _replanned(day: yardopt.Instance) -> yardopt.Instance:
    """The rest of a day at a re-plan: cranes busy or out of service, work orders."""
    from yardopt.day.events import Event, apply_events
    from yardopt.day.replanning import Plan, residual

    plan = yardopt.solve(day, "nearest")
    now = float(plan.schedule.sort_values("pick")["pick"].iloc[2]) + 1.0
    events = [Event(now, "crane_down", crane=day.cranes[1].id, until=now + 120)]
    rest = residual(apply_events(day, events, now), Plan.of(plan), stability=60.0)
    assert rest.instance is not None and rest.instance.work_orders
    return rest.instance


KINDS = (
    "closed tour",
    "one crane, additive",
    "one crane, releases, makespan",
    "one crane, releases, weighted",
    "one crane, lexicographic",
    "one crane, lateness",
    "one crane, train with precedences",
    "two cranes, lexicographic",
    "two cranes, train",
    "gcspet",
    "two cranes, re-planning",
)
SOLVERS = sorted(solvers())
#: The time limit of the conformance runs, and the overrun allowed past 10 % of it: the
#: bounds, the evaluation and the validation after the search's last check. Measured on
#: two cores with eight busy processes (six of them solving): at most 2.47 s for 2 s
#: (fleet, re-planning), so 1 s over 2.2 s leaves room and still catches a search
#: that ignores the clock (tests/test_time_limits.py checks the big instances).
LIMIT = 2.0
OVERRUN = 1.0
#: Keep CI quick: the exact solver's workers and hint.
OPTIONS = {"exact": {"workers": 1, "hint_seconds": 0.2}}


def _problem(kind: str) -> tuple[object, object, Problem]:
    thing, objective = _kind(kind)
    return thing, objective, as_source(thing).problem(objective)


def _supported(solver: str, kind: str):
    thing, objective, problem = _problem(kind)
    reason = solvers()[solver].supports(problem)
    if reason:
        with pytest.raises(UnsupportedProblem) as refused:
            yardopt.solve(thing, solver, objective=objective, time_limit=1)
        assert str(refused.value) == reason
        pytest.skip(reason)
    return thing, objective, problem


def _solve(solver: str, thing, objective, **kwargs):
    kwargs.setdefault("options", OPTIONS.get(solver))
    if solvers()[solver].capabilities.needs_warm_start and "warm_start" not in kwargs:
        # a solver that re-times a given plan is given one: the baseline's
        kwargs["warm_start"] = yardopt.solve(thing, "fcfs", objective=objective).routes
    return yardopt.solve(thing, solver, objective=objective, **kwargs)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("solver", SOLVERS)
class TestConformance:
    def test_runs_validates_and_costs_what_the_problem_says(self, solver, kind):
        thing, objective, problem = _supported(solver, kind)
        result = _solve(solver, thing, objective, time_limit=LIMIT, seed=1)
        # the limit on the solve's own clock (from the call, everything counted but the
        # compiling, which is outside the limit and announced; and the plan a solver
        # that needs a warm start is given): a kernel loaded from the cache on a busy
        # machine is no overrun, a search that runs on is
        assert result.runtime <= LIMIT * 1.1 + OVERRUN
        # yardopt.solve re-checked the plan through its source; its cost is the
        # problem's own re-costing, and the solver's last recorded best is that plan
        # (in seconds for yard problems: the integer grid times the problem's unit)
        own = problem.objective_value(result.routes, result.order).scaled(problem.unit)
        assert result.cost == pytest.approx(own)
        assert result.time_unit == ("s" if problem.unit != 1.0 else "")
        assert result.history and result.history[-1][2] == result.cost
        assert result.bound is not None and result.bound <= result.cost
        assert result.status in ("feasible", "optimal")
        if result.status == "optimal":
            assert result.bound == result.cost
        if result.objective is not None and problem.unit != 1.0:
            # the evaluator's seconds agree with the integer costs up to their rounding
            slack = 0.1 * 3 * (problem.n_moves + 1)
            for value, seconds in zip(result.cost, result.objective, strict=True):
                assert value == pytest.approx(seconds, abs=slack * 4)

    def test_same_seed_same_plan(self, solver, kind):
        thing, objective, _ = _supported(solver, kind)
        runs = [_solve(solver, thing, objective, max_iterations=3, seed=5) for _ in range(2)]
        assert runs[0].routes == runs[1].routes and runs[0].cost == runs[1].cost

    def test_iteration_limit_holds(self, solver, kind):
        thing, objective, _ = _supported(solver, kind)
        result = _solve(solver, thing, objective, max_iterations=2, time_limit=10)
        assert result.iterations <= 2 or result.stop_reason == "completed"
        assert result.runtime < 10

    def test_ctrl_c_returns_the_best_so_far(self, solver, kind):
        thing, objective, problem = _supported(solver, kind)
        result = _solve(solver, thing, objective, stop=SigintAt(seconds=0.3) | MaxRuntime(20))
        assert result.runtime < 10
        assert result.stop_reason in ("interrupted", "completed")
        problem.check_routes(result.routes)

    def test_a_warm_start_is_never_worsened(self, solver, kind):
        thing, objective, problem = _supported(solver, kind)
        if not solvers()[solver].capabilities.warm_start:
            with pytest.raises(UnsupportedProblem, match="does not start from a given plan"):
                _solve(solver, thing, objective, warm_start=[[]] * problem.n_cranes)
            return
        start = yardopt.solve(thing, "fcfs", objective=objective)
        result = _solve(solver, thing, objective, warm_start=start.routes, max_iterations=3)
        assert result.cost <= start.cost

    def test_what_the_call_gives_is_checked_against_the_capabilities(self, solver, kind):
        thing, objective, problem = _supported(solver, kind)
        takes = solvers()[solver].capabilities
        if takes.needs_warm_start:  # refused before it runs, with the declared reason
            with pytest.raises(UnsupportedProblem) as refused:
                yardopt.solve(thing, solver, objective=objective, time_limit=1)
            reason = takes.call_reason(solver, warm_start=False, warm_order=False)
            assert reason and str(refused.value) == reason
        if not takes.warm_start:
            return
        start = yardopt.solve(thing, "fcfs", objective=objective)
        order = [node for route in start.routes for node in route]  # each route's order kept
        if not takes.warm_order:
            with pytest.raises(UnsupportedProblem, match="does not take a dispatch order"):
                _solve(solver, thing, objective, warm_start=start.routes, warm_order=order)
            return
        result = _solve(
            solver, thing, objective, warm_start=start.routes, warm_order=order, max_iterations=3
        )
        try:  # the warm start as the dispatch order times it (else as its routes do)
            worked = problem.objective_value(start.routes, order)
        except ScheduleError:
            worked = problem.objective_value(start.routes)
        assert result.cost <= worked.scaled(problem.unit)
