"""The dispatch rules the solvers share: zones, orders within a zone, precedence repair."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import yardopt
from solvers.dispatch import (
    ORDERS,
    arrival_order,
    due_order,
    greedy_order,
    greedy_route,
    respect_precedence,
    zoned,
    zones,
)
from yardopt import Problem
from yardopt.generate import gcspet
from yardopt.timing.problem import NO_DUE

from .conftest import DATA


@pytest.fixture(scope="module")
def small():
    return gcspet(12, 3, 0.4, seed=5)


@pytest.fixture(scope="module")
def day():
    """98 moves on two cranes, with precedences, trucks and trains' due times."""
    return yardopt.build_problem(yardopt.read_instance(DATA / "day_small.yaml"))


def test_zones_follow_the_rails_and_keep_positions_together(small):
    p = small.problem()
    split = zones(p)
    assert sorted(v for z in split for v in z) == list(range(1, p.n_nodes))
    centres = [[p.pick_x[v] for v in z] for z in split if z]
    for left, right in itertools.pairwise(centres):
        assert max(left) < min(right)  # contiguous, in rail order, no position split


def test_zones_give_each_move_a_crane_that_may_serve_it(small):
    p = small.problem()
    assert not p.eligible.all()  # the cranes' ranges bind here
    for crane, nodes in enumerate(zones(p)):
        assert p.eligible[crane, nodes].all()


def test_moves_that_wait_for_each_other_share_a_crane(day):
    assert day.precedence.size
    crane_of = {v: k for k, nodes in enumerate(zones(day)) for v in nodes}
    for first, second in day.precedence.tolist():
        assert crane_of[first] == crane_of[second]


def test_respect_precedence_moves_as_little_as_needed():
    pairs = np.array([[3, 1]])
    assert respect_precedence([1, 2, 3, 4], pairs) == [2, 3, 1, 4]
    with pytest.raises(yardopt.UnsupportedProblem, match="cycle"):
        respect_precedence([1, 2], np.array([[1, 2], [2, 1]]))


def test_respect_precedence_keeps_an_order_that_already_holds_and_ignores_other_routes():
    pairs = np.array([[1, 3], [5, 2]])  # 5 is on another route
    assert respect_precedence([1, 2, 3], pairs) == [1, 2, 3]
    assert respect_precedence([], pairs) == []


def test_arrival_order_is_by_release_then_position_then_file_order():
    # node: 1 2 3 4; release 5 0 0 0; positions 3 9 1 1
    p = _line(release=[5, 0, 0, 0], x=[3.0, 9.0, 1.0, 1.0])
    assert arrival_order(p, [1, 2, 3, 4]) == [3, 4, 2, 1]
    assert arrival_order(p, []) == []


def test_due_order_puts_moves_without_a_due_time_last():
    p = _line(release=[0, 4, 0, 0], x=[1.0, 2.0, 3.0, 4.0], due=[NO_DUE, 50, 50, 20])
    assert due_order(p, [1, 2, 3, 4]) == [4, 3, 2, 1]  # 3 and 2: due alike, 3 released first


def test_greedy_picks_the_move_it_can_start_soonest():
    m = np.array([[0, 5, 1, 9], [5, 0, 3, 9], [1, 3, 0, 1], [9, 9, 1, 0]])
    p = Problem.from_matrix(m)
    assert greedy_route(p) == (2, 3, 1)
    assert greedy_order(p, 0, [1, 3]) == [1, 3]


def test_zoned_plans_are_every_move_once_in_precedence_order(day):
    for order in ORDERS:
        routes = zoned(day, order)
        assert sorted(v for r in routes for v in r) == list(range(1, day.n_nodes))
        place = {v: (k, i) for k, r in enumerate(routes) for i, v in enumerate(r)}
        for first, second in day.precedence.tolist():
            assert place[first][0] == place[second][0] and place[first][1] < place[second][1]
        day.check_routes(routes)  # each crane serves only moves it may


def test_zoned_works_each_zone_in_the_named_order(day):
    split = zones(day)
    assert zoned(day, "arrival", split) == zoned(day, "arrival")
    for k, route in enumerate(zoned(day, "arrival", split)):
        assert route == tuple(respect_precedence(arrival_order(day, split[k]), day.precedence))
    with pytest.raises(KeyError):
        zoned(day, "shortest")  # type: ignore[arg-type]


def _line(release: list[int], x: list[float], due: list[int] | None = None) -> Problem:
    """Four moves on one crane along a line (picked where they are dropped)."""
    place = np.array([0.0, *x])
    travel = np.abs(place[:, None] - place[None, :]).astype(np.int64)[None]
    n = len(release) + 1
    return Problem.from_travel(
        travel,
        name="line",
        service=np.ones((1, n), np.int64),
        release=np.array([0, *release], np.int64),
        due=np.array([NO_DUE, *(due or [NO_DUE] * (n - 1))], np.int64),
        eligible=np.ones((1, n), bool),
        objective=yardopt.objectives.OBJECTIVES["makespan"],
        unit=1.0,
        move_ids=tuple(str(i) for i in range(1, n)),
        crane_ids=("0",),
        truck_moves=np.zeros(n, np.int8),
        pick_x=place,
        drop_x=place,
        precedence=np.zeros((0, 2), np.int64),
    )
