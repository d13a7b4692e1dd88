"""Time limits hold at sizes users have: wall time from the call, everything counted
(matrices, bounds, search, evaluation, validation), within limit x 1.1 + 2 s; and the
solve context is the one clock every part of a search reads (a hint a share of it)."""

from __future__ import annotations

import time
from functools import cache

import pytest

import yardopt
from solvers.aco import AntColony
from solvers.dispatch import zoned
from solvers.exact import CpSatExact
from solvers.fleet import Fleet
from yardopt.generate import day, mixed
from yardopt.registry import solvers
from yardopt.solver import SolveContext
from yardopt.stop import MaxIterations, MaxRuntime

from .conftest import INSTANCES

LIMIT = 3.0


@cache
def _instances():
    return [
        day(trains=6, wagons=20, truck_moves=150, cranes=3, hours=24.0, seed=11),  # ~550
        mixed(450, seed=12),  # one crane, no precedences
    ]


@pytest.mark.parametrize("solver", sorted(solvers()))
def test_the_limit_holds_on_a_big_instance(solver):
    for instance in _instances():
        problem = yardopt.build_problem(instance)
        if solvers()[solver].supports(problem):
            continue
        yardopt.api.prepare(solver)  # compiling is outside the limit
        # a solver that re-times a given plan (static) is given one
        needs = solvers()[solver].capabilities.needs_warm_start
        warm = yardopt.solve(instance, "fcfs").routes if needs else None
        started = time.perf_counter()
        result = yardopt.solve(instance, solver, time_limit=LIMIT, seed=0, warm_start=warm)
        wall = time.perf_counter() - started
        assert wall <= LIMIT * 1.1 + 2, f"{solver} took {wall:.1f} s on {instance.name}"
        assert result.runtime <= wall + 1e-6
        return
    pytest.skip(f"{solver} takes neither big instance")


def test_the_check_s_forecast_counts_the_time_on_the_rails_and_the_moves():
    from yardopt.api import CHECK_SECONDS_PER_MOVE, check_seconds

    short, long = (
        yardopt.build_problem(day(4, 20, 80, 3, hours, seed=5)) for hours in (12.0, 48.0)
    )
    assert check_seconds(long, validated=False) > 2 * check_seconds(short, validated=False) > 0
    assert check_seconds(short) == pytest.approx(
        check_seconds(short, validated=False) + CHECK_SECONDS_PER_MOVE * short.n_moves
    )
    alone = yardopt.build_problem(mixed(60, seed=1))  # one crane, no rails to realise
    assert alone.rails is None
    assert check_seconds(alone) == pytest.approx(CHECK_SECONDS_PER_MOVE * alone.n_moves)


def test_the_check_s_share_is_kept_whole_even_where_the_search_then_gets_none(monkeypatch):
    """The limit holds before the search gets time: with a limit shorter than the
    check's forecast the search is left no time at all (it keeps its start)."""
    from yardopt.api import check_seconds

    seen: list[tuple[float, float | None]] = []
    solve = Fleet.solve

    def watched(self, context):
        seen.append((context.reserve, context.time_left()))
        return solve(self, context)

    monkeypatch.setattr(Fleet, "solve", watched)
    # a pace of its own: what this process's other checks took is not this test's
    monkeypatch.setattr(yardopt.api, "CHECK_PACE", yardopt.api.CheckPace())
    instance = _instances()[0]
    forecast = check_seconds(yardopt.build_problem(instance))
    assert forecast > 0.3
    yardopt.api.prepare("fleet")  # compiling (a solve of its own) is outside the limit
    yardopt.solve(instance, "fleet", time_limit=0.3, seed=0)
    reserve, left = seen[-1]
    assert left is not None and left <= 1e-9 and 0 < reserve <= 0.3


# ------------------------------------------------------------------ the one clock
class FakeClock:
    """A clock that moves only when told."""

    def __init__(self, now: float = 0.0) -> None:
        self.now = now

    def __call__(self) -> float:
        return self.now


def _started(seconds: float) -> MaxRuntime:
    stop = MaxRuntime(seconds)
    stop.start()
    return stop


def test_the_context_reads_only_its_own_clock():
    clock = FakeClock(50.0)
    problem = yardopt.build_problem(yardopt.read_instance(INSTANCES / "ten_moves.yaml"))
    context = SolveContext(problem, "x", _started(100), clock=clock, reserve=10.0)
    assert context.elapsed() == 0 and context.time_left() == pytest.approx(90)
    clock.now = 80.0  # 30 s on the context's clock, whatever the wall clock says
    assert context.elapsed() == 30 and context.time_left() == pytest.approx(60)
    assert context.deadline(5.0).at == pytest.approx(140)  # the reserve kept back
    share = context.share(0.25, 100.0)
    assert share.time_left() == pytest.approx(15) and share.clock is clock
    assert context.share(0.25, 2.0).time_left() == 2.0  # at most what is asked
    inner = context.sub("aco", share)
    assert inner.clock is clock and inner.seed == context.seed
    assert inner.time_left() == pytest.approx(15)
    assert context.seconds_left(10.0, at_least=0.01) == pytest.approx(60)
    clock.now = 200.0
    assert context.time_up() and context.seconds_left(10.0, at_least=0.01) == 0.01
    assert context.stopped() and context.stop_reason == "time_limit"


def test_without_a_time_limit_a_share_is_of_the_default():
    clock = FakeClock()
    problem = yardopt.build_problem(yardopt.read_instance(INSTANCES / "ten_moves.yaml"))
    context = SolveContext(problem, "x", MaxIterations(5), clock=clock)
    assert context.time_left() is None and not context.time_up()
    assert context.seconds_left(10.0) == 10.0
    assert context.deadline(60.0).at == 60.0
    assert context.share(0.25, 1.0).at == 1.0
    context.interrupted = True
    assert context.time_up() and context.time_left() == 0


@pytest.mark.parametrize(
    ("name", "hint", "now", "expected"),
    [
        # one crane: the circuit model, an ant colony's hint
        ("ten_moves", AntColony, 90.0, 1.0),  # 10 s left: the hint's 1 s
        ("ten_moves", AntColony, 98.0, 0.5),  # 2 s left: a quarter of them
        # several cranes: the fleet model, a fleet run's hint
        ("prncs_55_2rmg", Fleet, 90.0, 1.0),
        ("prncs_55_2rmg", Fleet, 98.0, 0.5),
    ],
)
def test_the_exact_solvers_hint_gets_a_share_of_the_contexts_clock(
    name, hint, now, expected, monkeypatch
):
    clock = FakeClock()
    problem = yardopt.build_problem(yardopt.read_instance(INSTANCES / f"{name}.yaml"))
    context = SolveContext(problem, "exact", _started(100), clock=clock)
    heard = []

    def quick(self, sub):
        heard.append(sub.time_left())
        clock.now = 100.0  # the hint takes what is left: the model gets nothing
        return sub.result(zoned(sub.problem, "arrival"))

    monkeypatch.setattr(hint, "solve", quick)
    clock.now = now
    result = CpSatExact(hint_seconds=1.0).solve(context)
    assert heard == [pytest.approx(expected, abs=1e-3)]
    assert "not run" in result.message and result.stop_reason == "time_limit"


@pytest.mark.parametrize("name", ["ten_moves", "prncs_55_2rmg"])
def test_the_exact_solvers_hint_and_model_keep_to_the_limit_together(name):
    instance = yardopt.read_instance(INSTANCES / f"{name}.yaml")
    yardopt.api.prepare("exact")
    started = time.perf_counter()
    # a hint that asks for all of the limit still gets only its share of it
    result = yardopt.solve(instance, "exact", time_limit=LIMIT, options={"hint_seconds": LIMIT})
    wall = time.perf_counter() - started
    assert wall <= LIMIT * 1.1 + 2, f"exact took {wall:.1f} s on {name}"
    assert result.runtime <= wall + 1e-6


def test_the_check_s_pace_follows_the_median_of_the_last_checks():
    from yardopt.api import CheckPace

    pace = CheckPace()
    assert pace.reserve(1.0) == pytest.approx(CheckPace.SPARE)  # nothing measured yet
    pace.took(1.0, 4.0)  # the process's first check, loading its kernels
    for _ in range(2):
        pace.took(1.0, 0.5)
    assert pace.ratio == pytest.approx(0.5)  # one slow check moves it little
    for _ in range(3):
        pace.took(1.0, 2.0)  # a machine loaded for a while moves it
    assert pace.ratio == pytest.approx(2.0)
    pace.took(0.001, 100.0)  # too short to measure
    pace.took(1.0, 1e9)  # bounded
    assert pace.ratio == pytest.approx(2.0)
    assert max(pace.ratios) == CheckPace.HIGHEST
