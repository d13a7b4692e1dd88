"""The multi-crane solvers: fleet heuristic, baselines, OR-Tools and exact on the rails."""

from __future__ import annotations

import time

import pytest

import yardopt
from solvers.dispatch import respect_precedence
from solvers.fleet import Fleet
from yardopt.generate import gcspet, with_cranes
from yardopt.io.gcspet import trajectories_of
from yardopt.stop import MaxRuntime
from yardopt.timing.validate import gcspet_problems

from .conftest import SigintAt

SOLVERS = ("fcfs", "nearest", "fleet", "ortools", "exact")


@pytest.fixture(scope="module")
def small():
    return gcspet(12, 3, 0.4, seed=5)


@pytest.mark.parametrize("solver", SOLVERS)
def test_every_solver_gives_valid_schedules(solver, small):
    # solve() itself re-checks with the independent validator; check again here
    result = yardopt.solve(small, solver, time_limit=2, seed=1)
    p = small.problem()
    timing = p.interference_timing(result.routes, result.order)
    assert gcspet_problems(small, trajectories_of(small, timing.trajectories)) == []
    assert result.cost == p.objective_value(result.routes, result.order)
    assert result.bound is not None and result.bound <= result.cost


def test_fleet_is_deterministic_per_seed(small):
    runs = [yardopt.solve(small, "fleet", max_iterations=20, seed=s) for s in (3, 3, 4)]
    assert runs[0].routes == runs[1].routes and runs[0].cost == runs[1].cost
    assert runs[0].history == runs[1].history or runs[0].cost == runs[1].cost


def test_fleet_keeps_its_time_limit():
    big = gcspet(100, 6, 0.3, seed=1)
    Fleet.prepare()
    started = time.perf_counter()
    result = yardopt.solve(big, "fleet", time_limit=2, seed=0)
    assert time.perf_counter() - started < 3.5
    assert result.stop_reason == "time_limit"
    first = yardopt.solve(big, "fcfs")
    assert result.cost <= first.cost


def test_fleet_stops_cleanly_on_interrupt(small):
    result = yardopt.solve(small, "fleet", stop=SigintAt(1) | MaxRuntime(5))
    assert result.stop_reason == "interrupted" and result.runtime < 5


def test_exact_proves_small_instances_and_fleet_matches_it():
    inst = gcspet(10, 2, 0.3, seed=2)
    exact = yardopt.solve(inst, "exact", time_limit=30)
    assert exact.status == "optimal" and exact.cost == exact.bound
    fleet = yardopt.solve(inst, "fleet", time_limit=2, seed=0)
    assert exact.cost <= fleet.cost and fleet.cost[0] <= 1.05 * exact.cost[0]


def test_single_crane_solvers_are_refused_on_the_rails(small):
    with pytest.raises(yardopt.UnsupportedProblem, match="one crane only"):
        yardopt.solve(small, "aco", time_limit=1)


def test_two_cranes_beat_one_on_a_yard_instance(ten_moves):
    two = with_cranes(ten_moves, 2)
    assert two.terminal.safety_distance == 25 and len(two.cranes) == 2
    one = yardopt.solve(ten_moves, "nearest", objective="makespan")
    both = yardopt.solve(two, "fleet", time_limit=2, seed=0, objective="makespan")
    assert both.kpis["makespan"] < one.kpis["makespan"]
    lexicographic = yardopt.solve(two, "fleet", time_limit=2, seed=0)
    assert lexicographic.kpis["truck_wait_total"] <= one.kpis["truck_wait_total"]
    assert both.trajectories is not None and set(both.trajectories["crane"]) == {"RMG1", "RMG2"}
    assert "interference_wait" in both.kpis


@pytest.mark.parametrize("objective", ["makespan", "truck_waiting", "lateness", "empty_travel"])
def test_fleet_optimises_each_objective(objective, small):
    result = yardopt.solve(small, "fleet", objective=objective, time_limit=1, seed=0)
    start = yardopt.solve(small, "fcfs", objective=objective)
    assert result.objective_name == objective and result.cost <= start.cost


def test_moves_restricted_to_a_crane_stay_on_it(ten_moves, tmp_path):
    import dataclasses

    two = with_cranes(ten_moves, 2)
    moves = list(two.moves)
    # the two left-most moves, which zones would give to RMG1, may go to RMG2 only
    # (RMG1 parks left of them meanwhile)
    left = sorted(range(len(moves)), key=lambda i: two.picks[i, 0])
    chosen = [i for i in left if min(two.picks[i, 0], two.drops[i, 0]) >= 25][:2]
    for i in chosen:
        moves[i] = dataclasses.replace(moves[i], cranes=("RMG2",))
    pinned = dataclasses.replace(two, moves=tuple(moves))
    yardopt.write_instance(pinned, tmp_path / "pinned.yaml", moves_csv=True)
    again = yardopt.read_instance(tmp_path / "pinned.yaml")
    assert [again.moves[i].cranes for i in chosen] == [("RMG2",)] * 2
    assert sum(1 for m in again.moves if m.cranes) == 2
    for solver in ("fleet", "nearest", "ortools"):
        result = yardopt.solve(again, solver, time_limit=1, seed=0)
        assert {moves[i].id for i in chosen} <= set(result.sequences["RMG2"])


def test_a_kept_warm_start_with_its_dispatch_order_is_where_the_search_begins(ten_moves):
    # two cranes: who yields is the dispatch order's, which the routes alone do not say
    day = with_cranes(ten_moves, 2)
    plan = yardopt.solve(day, "fcfs")
    order = list(plan.schedule.sort_values(["pick", "crane"])["move"])
    problem = yardopt.build_problem(day)
    index = {m: i + 1 for i, m in enumerate(problem.move_ids)}
    warm = list(plan.sequences.values())
    routes = [[index[m] for m in r] for r in warm]
    worked = problem.objective_value(routes, [index[m] for m in order]).scaled(
        problem.unit
    )  # seconds, as results give it
    # with its dispatch order the warm start is the plan being worked: kept (by default)
    first = yardopt.solve(day, "fleet", max_iterations=1, warm_start=warm, warm_order=order)
    assert first.history[0][2] == worked  # the search began at the plan, not another start
    longer = yardopt.solve(day, "fleet", max_iterations=2000, seed=3, warm_start=warm,
                           warm_order=order)  # fmt: skip
    assert longer.cost <= worked


def test_a_warm_order_that_is_not_every_move_is_ignored(ten_moves):
    day = with_cranes(ten_moves, 2)
    plan = yardopt.solve(day, "fcfs")
    partial = list(plan.schedule["move"])[:3]
    warm = list(plan.sequences.values())
    result = yardopt.solve(day, "fleet", max_iterations=200, warm_start=warm, warm_order=partial,
                           options={"keep_warm_start": True})  # fmt: skip
    assert result.status in ("feasible", "optimal")


def test_a_kept_warm_start_never_ends_worse_than_a_fresh_start():
    from solvers.fleet import Engine
    from tests.conftest import DATA

    day = yardopt.read_instance(DATA / "day_small.yaml")
    plan = yardopt.solve(day, "nearest")
    problem = yardopt.build_problem(day)
    index = {m: i + 1 for i, m in enumerate(problem.move_ids)}
    backwards = [  # each crane's moves the wrong way round (as far as precedences let)
        respect_precedence([index[m] for m in reversed(r)], problem.precedence)
        for r in plan.sequences.values()
    ]
    engine = Engine(problem)
    fresh = min(
        engine.cost() for routes in Fleet().starts(problem) if engine.load_routes(routes, None)
    )
    result = yardopt.solve(day, "fleet", max_iterations=1, warm_start=backwards,
                           options={"keep_warm_start": True})  # fmt: skip
    assert result.cost <= fresh


def test_a_late_start_gets_one_chunk_of_repair_though_the_clock_ran_out():
    """Where the time is up before the search begins, a start with a train late is
    still repaired for one chunk (else a start built for its lateness alone is kept);
    an iteration limit of 0 still means none."""
    from tests.conftest import DATA

    day = yardopt.read_instance(DATA / "day_small.yaml")
    plan = yardopt.solve(day, "nearest")
    problem = yardopt.build_problem(day)
    index = {m: i + 1 for i, m in enumerate(problem.move_ids)}
    backwards = [
        respect_precedence([index[m] for m in reversed(r)], problem.precedence)
        for r in plan.sequences.values()
    ]
    assert problem.objective_value(backwards)[0] > 0  # a train late
    yardopt.api.prepare("fleet")  # compiling is outside the limit
    options = {"keep_warm_start": True, "chunk": 300}
    timed = yardopt.solve(day, "fleet", time_limit=1e-3, warm_start=backwards, options=options)
    assert timed.iterations == 300 and timed.stop_reason == "time_limit"
    none = yardopt.solve(day, "fleet", max_iterations=0, warm_start=backwards, options=options)
    assert none.iterations == 0


@pytest.mark.parametrize(
    ("n", "span", "windows"),
    [
        (10, 4, [(0, 4), (2, 6), (4, 8), (6, 10), (0, 4)]),
        (10, 0, [(0, 10), (0, 10)]),
        (3, 8, [(0, 3), (0, 3)]),
        (7, 4, [(0, 4), (2, 6), (4, 7), (0, 4)]),
    ],
)
def test_the_sweep_covers_every_place_in_half_overlapping_windows(n, span, windows):
    assert sweep_spans(n, span, len(windows)) == windows


def sweep_spans(n: int, span: int, count: int) -> list[tuple[int, int]]:
    """The first ``count`` windows a sweep of ``n`` places in windows of ``span`` visits."""
    from solvers.fleet import Sweep

    sweep = Sweep(n, span, dwell=1)
    seen = []
    for _ in range(count):
        seen.append((sweep.lo, sweep.hi))
        sweep.advance(max(1, sweep.span))
    return seen


def test_a_large_day_is_searched_in_windows_the_same_for_the_same_budget():
    """A day longer than a window: the sweep moves on (the same steps, the same plan),
    and the plan is as good as the best start at least."""
    day = yardopt.generate.day(3, 6, 40, 2, 12.0, seed=4)
    runs = [
        yardopt.solve(day, "fleet", max_iterations=6000, seed=2, options={"span": 40, "dwell": 5})
        for _ in range(2)
    ]
    assert runs[0].routes == runs[1].routes and runs[0].order == runs[1].order
    assert runs[0].cost <= yardopt.solve(day, "nearest").cost


@pytest.mark.parametrize(
    ("option", "value"), [("span", -1), ("dwell", 0), ("every", -2), ("span", 2.5)]
)
def test_bad_sweep_options_are_refused(option, value):
    with pytest.raises(yardopt.UnsupportedProblem, match=option):
        Fleet(**{option: value})


@pytest.mark.parametrize(
    ("moves", "steps", "history"),
    [
        (2003, 6_000_000, 2000),  # a day searched long: the long history
        (2003, 4_000_000, 500),  # under 2,500 steps a move
        (500, 100_000, 50),  # a re-plan of a second: few steps a move, a short one
        (5000, 100_000_000, 500),  # over 2,500 moves
        (5000, 7_000_000, 500),  # 1,400 steps a move
        (5000, 3_000_000, 100),  # 600 steps a move: one place per 6
        (20000, 1_200_000, 50),  # a week at 60 s: at least 50
        (10, 20, 50),
        (800, 10_000_000, 2000),
        (800, 100, 50),
        (800, None, 500),  # nothing known: the short one
    ],
)
def test_the_history_is_long_only_for_a_long_search_of_a_day(moves, steps, history):
    from solvers.fleet import default_history

    assert default_history(moves, steps) == history


def test_a_time_limited_search_forecasts_its_steps_at_the_long_history_s_pace():
    from solvers.fleet import LONG_STEP_COST, forecast_steps

    # 100,000 steps in 1 s with the short history: 59 s more at 1 / 1.5 of that pace
    assert forecast_steps(100_000, 1.0, 59.0) == pytest.approx(100_000 * 59 / LONG_STEP_COST)
    assert forecast_steps(100_000, 1.0, -1.0) == 0.0


@pytest.mark.parametrize(("forecast", "history"), [(1e12, 2000), (0.0, 50)])
def test_a_time_limited_run_chooses_its_history_after_calibrating(monkeypatch, forecast, history):
    """Under a time limit the history is chosen by the steps forecast after the
    calibration (here forced either way, and only the first chunk's check within the
    run, so that the machine's pace does not enter: the short one counts the steps
    made too); an iteration budget decides by its steps alone, with no calibration."""
    import solvers.fleet as fleet

    monkeypatch.setattr(fleet, "forecast_steps", lambda *args: forecast)
    monkeypatch.setattr(fleet, "CALIBRATION_SECONDS", 1e9)
    day = yardopt.generate.day(5, 20, 120, 2, 12.0, seed=3)
    assert day.n_moves >= 400  # 5 n above the long history
    timed = yardopt.solve(day, "fleet", time_limit=3, seed=0)
    assert f"history {history}," in timed.message
    budget = yardopt.solve(day, "fleet", max_iterations=20_000, seed=0)
    assert "history 50," in budget.message  # about 50 steps a move


def test_a_time_limited_run_takes_the_long_history_after_its_first_chunk(monkeypatch):
    """A forecast that asks for the long history after the first chunk is taken then,
    not a period later (a warm start searched on the short history for the first 5 %
    of a 30 s re-plan ended 10 % worse: benchmarks/README.md); here no period ends
    within the run, so only the first chunk can decide."""
    import solvers.fleet as fleet

    monkeypatch.setattr(fleet, "forecast_steps", lambda *args: 1e12)
    monkeypatch.setattr(fleet, "CALIBRATION_SECONDS", 1e9)
    day = yardopt.generate.day(5, 20, 120, 2, 12.0, seed=3)
    assert "history 2000," in yardopt.solve(day, "fleet", time_limit=1, seed=0).message


def test_a_short_history_cut_after_a_slow_first_chunk_grows_back_with_the_pace(monkeypatch):
    """The first chunk's forecast (a train's repair at the start is slow) may ask for a
    history of 50; a later period forecasting 1,200 steps a move gets the short one's
    500 back rather than keeping 50 for the whole run."""
    import solvers.fleet as fleet

    day = yardopt.generate.day(5, 20, 120, 2, 12.0, seed=3)
    moves = yardopt.build_problem(day).n_moves
    forecasts = iter([0.0])  # then 1,200 steps a move at the short one's pace
    monkeypatch.setattr(
        fleet, "forecast_steps",
        lambda *args: next(forecasts, 1200 * moves / fleet.LONG_STEP_COST),
    )  # fmt: skip
    monkeypatch.setattr(fleet, "CALIBRATION_SECONDS", 0.2)
    assert "history 500," in yardopt.solve(day, "fleet", time_limit=2, seed=0).message
