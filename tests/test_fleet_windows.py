"""The fleet search's windows searched side by side: the windows, the join, the seams
of the joined plan (checked by the validator), the same plan for the same budget."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import yardopt
from solvers.fleet import Engine, Fleet
from solvers.fleet_windows import Walk, Windows, parallel_walks, round_windows, sweep_windows
from tests.conftest import DATA
from tests.test_fleet import sweep_spans
from yardopt.day.events import apply_events
from yardopt.day.replanning import replan
from yardopt.timing.validate import schedule_problems


@pytest.fixture(scope="module")
def day():
    # 96 moves, 2 cranes, three trains and gate trucks over 12 h
    return yardopt.generate.day(3, 6, 40, 2, 12.0, seed=4)


@given(n=st.integers(1, 3000), span=st.integers(0, 900))
def test_the_windows_are_the_sweeps(n, span):
    windows = sweep_windows(n, span)
    seen = sweep_spans(n, span, len(windows) + 1)
    assert seen[:-1] == windows
    assert seen[-1] == windows[0]  # and back to the first
    assert windows[-1][1] == n


@given(
    n=st.integers(1, 3000),
    span=st.integers(0, 900),
    walks=st.integers(1, 6),
    turn=st.integers(0, 10_000),
)
def test_a_rounds_windows_never_overlap(n, span, walks, turn):
    windows = sweep_windows(n, span)
    taken = round_windows(windows, walks, turn)
    assert 1 <= len(taken) <= walks
    assert all(w in windows for w in taken)
    spans = sorted(taken)
    assert all(a[1] <= b[0] for a, b in itertools.pairwise(spans))
    if parallel_walks(n, span, walks) == walks and span % 2 == 0:
        assert len(taken) == walks  # two windows a walk: each gets one


@pytest.mark.parametrize(
    ("n", "span", "walks", "expected"),
    [(2003, 400, 2, 2), (804, 400, 2, 2), (500, 400, 2, 1), (2003, 400, 1, 1), (2003, 0, 2, 1)],
)
def test_walks_side_by_side_only_where_the_list_holds_two_windows_each(n, span, walks, expected):
    assert parallel_walks(n, span, walks) == expected


def test_a_twin_engine_shares_the_problem_and_keeps_its_own_plan(day):
    engine = Engine(yardopt.build_problem(day))
    assert engine.load_routes(Fleet().starts(engine.problem)[0], None)
    twin = engine.twin()
    assert twin.P is engine.P
    before = engine.S[0].copy()
    twin.S[0][:] = twin.S[0][::-1]
    assert np.array_equal(engine.S[0], before)


def test_a_round_joins_each_window_from_its_walk_and_the_join_times(day):
    problem = yardopt.build_problem(day)
    engine = Engine(problem)
    assert engine.load_routes(Fleet().starts(problem)[0], None)
    start = engine.S[0].copy()
    walks = [Walk(engine, 50, np.random.default_rng(0))]
    walks.append(Walk(engine.twin(), 50, np.random.default_rng(1)))
    windows = Windows(walks, span=20)
    try:
        taken, _ = windows.round(3, 3000, 12, 2)
        order, crane_of = windows.join(taken, current=True)
    finally:
        windows.close()
    assert len(taken) == 2
    assert sorted(order) == sorted(start)  # every move once
    inside = np.zeros(problem.n_moves, bool)
    for walk, (lo, hi) in zip(walks, taken, strict=True):
        assert np.array_equal(order[lo:hi], walk.engine.S[0][lo:hi])
        assert np.array_equal(crane_of[order[lo:hi]], walk.engine.S[2][order[lo:hi]])
        inside[lo:hi] = True
    assert np.array_equal(order[~inside], start[~inside])  # the rest as it was
    assert engine.load(order, crane_of)  # the precedences hold across the seams


def _windows_of(span: int, n: int, places: np.ndarray) -> set[int]:
    """The half-windows of the sweep the places fall in."""
    return {int(p) // max(1, span // 2) for p in places}


@pytest.mark.parametrize("threads", [2, 3])
def test_windows_side_by_side_give_a_day_the_validator_accepts_at_every_seam(day, threads):
    result = yardopt.solve(day, "fleet", max_iterations=30_000, seed=1,
                           options={"span": 20, "threads": threads})  # fmt: skip
    assert f"{threads} walks" in result.message
    assert schedule_problems(day, result.schedule, trajectories=result.trajectories) == []
    # the seams are really crossed: a train's boxes and a crane's moves in several windows
    problem = yardopt.build_problem(day)
    place = {node: p for p, node in enumerate(result.order)}
    for route in result.routes:
        assert len(_windows_of(20, problem.n_moves, np.array([place[v] for v in route]))) > 2
    trains: dict[str, list[int]] = {}  # a train's boxes: the moves at its wagons
    for node, move in zip(range(1, problem.n_nodes), day.moves, strict=True):
        wagon = next((p.ref for p in (move.origin, move.destination) if p.kind == "flatcar"), None)
        if wagon is not None:
            trains.setdefault(wagon[:4], []).append(place[node])
    assert len(trains) == 3
    assert any(len(_windows_of(20, problem.n_moves, np.array(p))) > 1 for p in trains.values())
    assert result.cost <= yardopt.solve(day, "nearest").cost


def test_the_same_budget_gives_the_same_plan_with_walks_side_by_side(day):
    options = {"span": 20, "threads": 2}
    runs = [
        yardopt.solve(day, "fleet", max_iterations=20_000, seed=5, options=options)
        for _ in range(2)
    ]
    assert runs[0].routes == runs[1].routes and runs[0].order == runs[1].order
    assert runs[0].iterations == runs[1].iterations <= 20_000


def test_a_replan_with_walks_side_by_side_keeps_the_moves_in_progress():
    instance = yardopt.read_instance(DATA / "day_small.yaml")
    morning = yardopt.solve(instance, "nearest")
    now = 3000.0
    result = replan(instance, morning, [], now, time_limit=None, max_iterations=20_000,
                    options={"span": 16, "threads": 2})  # fmt: skip
    started = morning.schedule[morning.schedule["pick"] < now]
    assert len(started) > 0
    kept = result.schedule.set_index("move").loc[started["move"]]
    assert np.allclose(kept["pick"].to_numpy(), started["pick"].to_numpy())
    state = apply_events(instance, [], now)
    assert schedule_problems(state.instance, result.schedule, trajectories=result.trajectories,
                             outages=state.outages) == []  # fmt: skip


@pytest.mark.parametrize("value", [0, -1, 1.5])
def test_a_bad_number_of_threads_is_refused(value):
    with pytest.raises(yardopt.UnsupportedProblem, match="threads"):
        Fleet(threads=value)
