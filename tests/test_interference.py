"""Non-crossing timing: dispatch, trajectories, repairs; checked by the validator."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from tests.conftest import DATA
from yardopt.errors import ModelError
from yardopt.io.gcspet import GcspetInstance, read_gcspet, read_sched, trajectories_of
from yardopt.timing.interference import Rails, schedule
from yardopt.timing.validate import gcspet_problems, trajectory_problems


def _routes_of(inst, paths):
    col = {int(i): c + 1 for c, i in enumerate(inst.ids)}
    routes = []
    for _, (_, _, j) in paths.items():
        seen = []
        for v in j.tolist():
            if v >= 0 and (not seen or seen[-1] != col[v]):
                seen.append(col[v])
        routes.append(seen)
    return routes


@pytest.mark.parametrize(
    "starts, safety, message",
    [
        ([5.0, 4.0], 1.0, "closer than the safety distance"),
        ([0.0, 0.5], 1.0, "closer than the safety distance"),
        ([0.0, 5.0], -1.0, "safety_distance"),
        ([-3.0, 5.0], 1.0, "outside the crane's usable rails"),
    ],
)
def test_rails_are_checked(starts, safety, message):
    with pytest.raises(ModelError, match=message):
        Rails(np.array(starts), safety, 1.0, np.zeros(2), np.full(2, 10.0))


def test_the_brief_example_is_timed_as_published():
    inst, paths = read_sched(DATA / "gcspet" / "example.sched")
    p = inst.problem()
    routes = _routes_of(inst, paths)
    timing = p.interference_timing(routes)
    col = {int(i): c + 1 for c, i in enumerate(inst.ids)}
    for _, (_, t, j) in paths.items():
        for q in range(0, len(j) - 1):
            if j[q] >= 0 and j[q] == j[q + 1]:
                assert (timing.start[col[j[q]]], timing.end[col[j[q]]]) == (t[q], t[q + 1])
    assert p.objective_value(routes) == (32 + 43,)  # makespan + truck sojourn
    assert gcspet_problems(inst, trajectories_of(inst, timing.trajectories)) == []


def test_hand_solved_two_crane_instance():
    # jobs at bays 5 and 6 cannot be worked at once: 4 to get there, 10, 1 to clear, 10
    inst = read_gcspet(DATA / "gcspet" / "hand.dat")
    for solver in ("exact", "fleet"):
        result = yardopt.solve(inst, solver, time_limit=5, seed=0)
        assert result.cost == (25,) and result.kpis["makespan"] == 25
    exact = yardopt.solve(inst, "exact", time_limit=10)
    assert exact.status == "optimal" and exact.bound == (25,)
    # both together on one crane is no better; apart they wait for each other
    p = inst.problem()
    assert p.objective_value([[1, 2], [3]]) == (25,)
    split = p.interference_timing([[1], [2, 3]])
    assert split.interference_wait.sum() > 0
    assert gcspet_problems(inst, trajectories_of(inst, split.trajectories)) == []


@st.composite
def rail_plans(draw):
    """Random jobs on a line, a random assignment and order, random precedences."""
    k = draw(st.integers(2, 4))
    n = draw(st.integers(1, 9))
    sep = draw(st.sampled_from([1.0, 2.0, 3.0]))
    span = sep * (k - 1) + draw(st.integers(4, 20))
    pick = np.array([0.0] + [draw(st.integers(0, int(span))) for _ in range(n)], float)
    moving = draw(st.booleans())
    drop = pick.copy()
    if moving:
        drop[1:] = [draw(st.integers(0, int(span))) for _ in range(n)]
    starts = np.array([c * sep + draw(st.integers(0, 1)) * 0 for c in range(k)], float)
    starts += draw(st.integers(0, int(span - sep * (k - 1))))
    starts = np.minimum(starts, span - sep * (k - 1 - np.arange(k)))
    rails = Rails(starts, sep, 1.0, np.zeros(k), np.full(k, span))
    routes: list[list[int]] = [[] for _ in range(k)]
    for j in range(1, n + 1):
        lo, hi = min(pick[j], drop[j]), max(pick[j], drop[j])
        able = [c for c in range(k) if rails.can_hold(c, lo, hi)]
        if not able:
            pick[j] = drop[j] = rails.low[0]
            able = [0]
        routes[draw(st.sampled_from(able))].append(j)
    for r in routes:
        order = draw(st.permutations(r))
        r[:] = order
    service = [[draw(st.integers(0, 6)) + int(abs(drop[j] - pick[j])) for j in r] for r in routes]
    # now and then moves far apart in time: idle stretches are realised cut short
    scale = draw(st.sampled_from([1, 1, 40, 10**7]))
    release = np.array([0] + [draw(st.integers(0, 15)) * scale for _ in range(n)], np.int64)
    return rails, routes, pick, drop, service, release


@settings(max_examples=120)
@given(rail_plans())
def test_every_timing_passes_the_independent_check(case):
    rails, routes, pick, drop, service, release = case
    travel = []
    for k, r in enumerate(routes):
        prev = rails.start_x[k]
        arcs = []
        for j in r:
            arcs.append(int(np.ceil(abs(pick[j] - prev))))
            prev = drop[j]
        travel.append(arcs)
    timing = schedule(
        routes, arc_travel=travel, arc_service=service, release=release,
        precedence=np.zeros((0, 2), np.int64), pick_x=pick, drop_x=drop, rails=rails,
    )  # fmt: skip
    jobs = []
    for r in routes:
        for j in r:
            jobs.append((str(j), pick[j], drop[j], float(release[j])))
    import pandas as pd

    table = pd.DataFrame(jobs, columns=["job", "pick_x", "drop_x", "release"])
    paths = {
        str(k): (t.astype(float), x, np.array([str(v) if v > 0 else "" for v in node]))
        for k, (t, x, node) in enumerate(timing.trajectories)
    }
    durations = {
        str(j): float(service[k][p]) for k, r in enumerate(routes) for p, j in enumerate(r)
    }
    problems = trajectory_problems(
        table, paths, starts=list(rails.start_x), safety=rails.safety,
        speeds=[rails.speed] * len(routes),
        ranges=list(zip(rails.low, rails.high, strict=True)), durations=durations,
        exact_durations=True,
    )  # fmt: skip
    assert problems == []
    # replaying the dispatch order gives the same timing
    again = schedule(
        routes, arc_travel=travel, arc_service=service, release=release,
        precedence=np.zeros((0, 2), np.int64), pick_x=pick, drop_x=drop, rails=rails,
        order=timing.order,
    )  # fmt: skip
    assert (again.start == timing.start).all()


def test_routes_against_precedences_are_refused():
    inst = GcspetInstance(
        "prec", np.array([1, 6]), np.arange(2), np.array([3, 3]), np.array([False, False]),
        np.array([4, 4]), np.array([False, True]), np.array([0, 0]),
    )  # fmt: skip
    p = inst.problem()
    assert p.objective_value([[1, 2], []]) == (2 + 8,)
    with pytest.raises(yardopt.ScheduleError, match="precedences"):
        p.objective_value([[2, 1], []])


def test_a_truck_booked_decades_ahead_is_planned(prncs_2rmg):
    # the timing works on the busy time, not the horizon's 10^10 ticks of 0.1 s
    import dataclasses

    moves = list(prncs_2rmg.moves)
    moves[3] = dataclasses.replace(moves[3], release=999_999_999.0)
    late = dataclasses.replace(prncs_2rmg, moves=tuple(moves))
    result = yardopt.solve(late, "nearest")  # re-checked by the validator inside
    assert result.kpis["makespan"] > 999_999_999
    last = result.trajectories.groupby("crane")["t"].max()
    assert (last <= result.kpis["makespan"] + 1e-6).all()
