"""The dispatch-list kernels: a trial re-timed from its first change, stopping where it
meets the current timing, costs exactly what the plan timed from scratch costs."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from solvers.fleet import Engine, Fleet
from solvers.fleet_kernels import commit, late_acceptance, trial_levels
from yardopt.generate import gcspet, with_cranes

from .conftest import DATA, INSTANCES


def _problems():
    ten = yardopt.read_instance(INSTANCES / "ten_moves.yaml")
    train = yardopt.read_instance(DATA / "train_small.yaml")
    return [
        gcspet(14, 3, 0.4, seed=1).problem(),
        gcspet(12, 2, 0.3, seed=7).problem("terminal"),
        yardopt.build_problem(with_cranes(ten, 2)),
        yardopt.build_problem(with_cranes(train, 2), objective="lateness>truck_waiting"),
        yardopt.build_problem(train),
        yardopt.build_problem(with_cranes(yardopt.read_instance(INSTANCES / "mixed_150.yaml"), 3)),
    ]


PROBLEMS = _problems()


def _trial(engine: Engine, rng: np.random.Generator):
    """A random change of a window of the current list: new places and cranes."""
    problem = engine.problem
    n = problem.n_moves
    order, crane_of = engine.S[0], engine.S[2]
    p = int(rng.integers(n))
    q = int(min(n - 1, p + rng.integers(0, 6)))
    seg = order[p : q + 1].copy()
    rng.shuffle(seg)
    cranes = np.array(
        [
            int(rng.choice(np.flatnonzero(problem.eligible[:, j]))) if rng.random() < 0.3
            else int(crane_of[j])
            for j in seg
        ],
        np.int64,
    )  # fmt: skip
    return p, q, seg, cranes


@settings(max_examples=40, deadline=None)
@given(st.integers(0, len(PROBLEMS) - 1), st.integers(0, 2**32 - 1))
def test_a_trial_costs_what_the_plan_costs_from_scratch(which, seed):
    problem = PROBLEMS[which]
    Fleet.prepare()
    engine = Engine(problem)
    start = Fleet().starts(problem)[0]
    assert engine.load_routes(start, None)
    rng = np.random.default_rng(seed)
    out = np.empty(problem.objective.matrix().shape[0])
    for _ in range(25):
        p, q, seg, cranes = _trial(engine, rng)
        met = trial_levels(engine.P, engine.S, engine.T, p, q, seg, cranes, out, out, 0)
        order = engine.S[0].copy()
        crane_of = engine.S[2].copy()
        order[p : q + 1] = seg
        crane_of[seg] = cranes
        routes = [[int(j) for j in order if crane_of[j] == k] for k in range(problem.n_cranes)]
        from yardopt import ScheduleError

        try:
            expected = problem.objective_value(routes, [int(j) for j in order])
        except ScheduleError:  # the new order breaks a precedence
            assert met == -1
            continue
        assert met >= 0 and tuple(out) == tuple(expected)
        if rng.random() < 0.5:  # take it, and keep checking from there
            commit(engine.P, engine.S, engine.T, p, q, seg, cranes, met)
            assert tuple(engine.levels()) == tuple(expected)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, len(PROBLEMS) - 1), st.integers(0, 2**32 - 1), st.integers(1, 4))
def test_a_trial_looked_at_on_the_way_is_exact_or_given_up(which, seed, every):
    """With a limit, a trial either ends as it would without one, or is given up while
    its levels so far are above the limit (the limit a little below the current plan's,
    so that some are)."""
    problem = PROBLEMS[which]
    Fleet.prepare()
    engine = Engine(problem)
    assert engine.load_routes(Fleet().starts(problem)[0], None)
    rng = np.random.default_rng(seed)
    levels = problem.objective.matrix().shape[0]
    exact, looked = np.empty(levels), np.empty(levels)
    limit = engine.levels() - (rng.random() < 0.5)
    for _ in range(25):
        p, q, seg, cranes = _trial(engine, rng)
        met = trial_levels(engine.P, engine.S, engine.T, p, q, seg, cranes, exact, exact, 0)
        got = trial_levels(engine.P, engine.S, engine.T, p, q, seg, cranes, looked, limit, every)
        assert got in (met, -2) or (met == -1 and got == -2)
        if got >= 0:
            assert tuple(looked) == tuple(exact)


@settings(max_examples=15, deadline=None)
@given(st.integers(0, len(PROBLEMS) - 1), st.integers(0, 2**32 - 1))
def test_a_window_of_steps_changes_only_its_places_and_keeps_its_best(which, seed):
    """Steps over places lo..hi - 1 leave the rest of the list where it was, and the best
    list they keep (copied only where it changed) costs what they say it costs."""
    problem = PROBLEMS[which]
    if problem.n_moves < 4:
        return
    Fleet.prepare()
    engine = Engine(problem)
    assert engine.load_routes(Fleet().starts(problem)[0], None)
    rng = np.random.default_rng(seed)
    n = problem.n_moves
    lo = int(rng.integers(0, n - 2))
    hi = int(rng.integers(lo + 2, n + 1))
    before = engine.S[0].copy()
    current = engine.levels()
    best = current.copy()
    best_order, best_crane = engine.S[0].copy(), engine.S[2].copy()
    history = np.tile(current, (20, 1))
    dirty = np.array([n, -1], np.int64)
    late_acceptance(
        engine.P, engine.S, engine.T, problem.eligible, 3, rng.random((400, 5)), engine.focus(),
        lo, hi, history, 0, current, best, best_order, best_crane, dirty, 2,
    )  # fmt: skip
    outside = np.r_[0:lo, hi:n]
    assert (engine.S[0][outside] == before[outside]).all()
    assert tuple(engine.levels()) == tuple(current)
    assert engine.load(best_order, best_crane)
    assert tuple(engine.levels()) == tuple(best)
