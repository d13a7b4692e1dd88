"""Simulated days: deviations drawn per seed, policies run, the realised day validated."""

from __future__ import annotations

import math

import pandas as pd
import pytest

import yardopt
from tests.conftest import DATA
from yardopt.day.events import apply_events
from yardopt.day.simulation import Deviations, draw, parse_deviations, simulate, summary
from yardopt.errors import ModelError
from yardopt.timing.validate import schedule_problems

DEVIATIONS = "truck=N(0,600),train=N(0,900),noshow=0.05,breakdown=2@900,delay=0.1@120"


@pytest.fixture(scope="module")
def day():
    return yardopt.read_instance(DATA / "day_small.yaml")


def test_deviations_parse_with_defaults():
    dev = parse_deviations("truck=N(60,300), breakdown=0.5@1800")
    assert dev.truck == (60.0, 300.0) and dev.breakdown == (0.5, 1800.0)
    assert dev.train == Deviations().train
    assert parse_deviations(str(dev)) == dev


@pytest.mark.parametrize(
    ("text", "problem"),
    [
        ("truck=600", "truck=N\\(mean,sd\\)"),
        ("truck=N(0,-5)", "standard deviation"),
        ("noshow=1.5", "share"),
        ("breakdown=1", "RATE@REPAIR_S"),
        ("delay=0.1@0", "mean > 0"),
        ("colour=red", "unknown 'colour'"),
        ("truck_notice=0", "> 0"),
    ],
)
def test_bad_deviations(text, problem):
    with pytest.raises(ModelError, match=problem):
        parse_deviations(text)


def test_the_same_seed_draws_the_same_day(day):
    dev = parse_deviations(DEVIATIONS)
    assert draw(day, dev, 4) == draw(day, dev, 4)
    assert draw(day, dev, 4) != draw(day, dev, 5)


def test_drawn_days_keep_trains_apart_on_their_tracks(day):
    dev = parse_deviations("train=N(0,3000)")
    for seed in range(5):
        known = list(draw(day, dev, seed).events)
        # applying every event must leave a consistent day (one train a track at a time)
        apply_events(day, known, math.inf)


@pytest.mark.parametrize("policy", ["static", "replan", "nearest"])
def test_a_realised_day_is_valid_and_repeatable(day, policy):
    # iteration limits, not time limits: the same seed gives the same day on any machine
    runs = [
        simulate(day, policy, DEVIATIONS, seed=2, iterations=(300, 30), every=600) for _ in range(2)
    ]
    run = runs[0]
    known = list(draw(day, parse_deviations(DEVIATIONS), 2).events)
    state = apply_events(day, known, math.inf)
    problems = schedule_problems(
        state.instance, run.schedule, trajectories=run.trajectories, outages=state.outages
    )
    assert problems == []
    assert run.kpis["dropped_moves"] == day.n_moves - state.instance.n_moves
    assert len(run.latencies) > 0 and run.row()["policy"] == policy
    pd.testing.assert_frame_equal(runs[0].schedule, runs[1].schedule)
    assert runs[0].kpis == runs[1].kpis


def test_static_keeps_the_morning_order(day):
    from yardopt.day.simulation import _morning

    dev = parse_deviations(DEVIATIONS)
    known = [e for e in draw(day, dev, 1).events if e.time <= 0]
    morning = _morning(apply_events(day, known, 0.0).instance, "fleet", 1.0, (300, 30), 1)
    run = simulate(day, "static", dev, seed=1, iterations=(300, 30), every=600)
    for crane, rows in run.schedule.groupby("crane"):
        planned = morning.schedule[morning.schedule["crane"] == crane].sort_values("seq")
        done = list(rows.sort_values("seq")["move"])
        assert [m for m in planned["move"] if m in set(done)] == done


def test_summary_per_policy(day):
    rows = [
        simulate(day, p, "truck=N(0,300)", seed=s, iterations=(200, 20), every=600).row()
        for p in ("static", "fcfs")
        for s in (0, 1)
    ]
    table = summary(pd.DataFrame(rows))
    assert list(table["policy"]) == ["static", "fcfs"]
    assert (table["runs"] == 2).all()
    assert {"truck_wait_mean_mean", "late_trains_sd", "latency_p95_s"} <= set(table.columns)


@pytest.mark.parametrize(
    ("kwargs", "problem"), [({"policy": "magic"}, "unknown policy"), ({"every": 5000.0}, "every")]
)
def test_bad_simulation_arguments(day, kwargs, problem):
    args = {"policy": "static", "deviations": ""} | kwargs
    with pytest.raises(ModelError, match=problem):
        simulate(day, **args)


# ---------------------------------------------------------------- sweeps kept on disk


@pytest.fixture(scope="module")
def tiny():
    from yardopt.generate import day

    return day(1, 2, 4, 1, 4.0, tracks=1, seed=0)


#: iteration limits: the runs repeat themselves, and take a fraction of a second
QUICK = {"iterations": (50, 10), "every": 600.0}


@pytest.mark.parametrize(
    ("kwargs", "problem"),
    [
        ({"every": 900.0}, "every: must be >= 0 s and shorter than the notices"),
        ({"stability": -1.0}, "stability"),
        ({"slack": math.inf}, "slack"),
        ({"iterations": (10, 0)}, "iterations"),
        ({"policies": ["static", "static"]}, "policy"),
        ({"runs": 0}, "runs"),
        ({"seed": -1}, "seed"),
    ],
)
def test_a_sweep_checks_its_options_before_the_morning_plan(tiny, tmp_path, kwargs, problem):
    from yardopt.day.simulation import run_days

    args = {"policies": ["static"], "runs": 1, **QUICK, "out": tmp_path / "r.csv"} | kwargs
    with pytest.raises(ModelError, match=problem):
        run_days(tiny, **args)
    assert not (tmp_path / "r.csv").exists()  # refused before anything was written


def test_run_days_resumes_the_runs_of_the_same_options(tiny, tmp_path):
    from yardopt.day.simulation import RUN_COLUMNS, run_days, simulate_runs, trains_of

    out = tmp_path / "runs.csv"
    first = run_days(tiny, ["static", "fcfs"], runs=2, out=out, **QUICK)
    assert not first.interrupted and first.resumed == 0 and len(first.table) == 4
    told: list[tuple[str, int]] = []

    def on_run(run, done, todo):
        told.append((run.policy, run.seed))

    again = run_days(tiny, ["static", "fcfs"], runs=3, out=out, **QUICK, on_run=on_run)
    assert told == [("static", 2), ("fcfs", 2)] and again.resumed == 4
    assert list(pd.read_csv(out).columns) == list(RUN_COLUMNS)
    # what the file gives back is what was run: the same rows as a sweep without a file
    fresh = simulate_runs(tiny, ["static", "fcfs"], runs=3, **QUICK)
    numbers = [c for c in fresh.columns if not c.startswith("latency")]
    pd.testing.assert_frame_equal(again.table[numbers], fresh[numbers], check_dtype=False)
    assert len(trains_of(again.table)) == 6  # one train a run


def test_a_ctrl_c_a_solve_swallows_is_still_seen():
    import os
    import signal

    from yardopt.day.sweep import Interrupts

    with Interrupts() as seen:
        assert not seen.pending()
        # a solve's own handler: the first Ctrl-C only asks the solver for its best
        previous = signal.signal(signal.SIGINT, lambda signum, frame: None)
        try:
            os.kill(os.getpid(), signal.SIGINT)
        finally:
            signal.signal(signal.SIGINT, previous)
        assert seen.pending()
        assert not seen.pending()  # told once


def test_a_ctrl_c_ignored_since_the_start_interrupts_a_sweep():
    import os
    import signal

    from yardopt.day.sweep import Interrupts

    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # a script's `cmd &`
    try:
        with pytest.raises(KeyboardInterrupt), Interrupts():
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):  # the handler runs between two bytecodes
                pass
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN  # as it was
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_sweep_stops_at_a_ctrl_c_that_lands_inside_a_re_plan(tiny, tmp_path, monkeypatch):
    import os
    import signal

    import yardopt.day.simulation as simulation

    real, calls = simulation.replan, []

    def replan(*args, **kwargs):
        calls.append(1)
        if len(calls) == 6:  # in the second day: caught where a solve catches it
            previous = signal.signal(signal.SIGINT, lambda signum, frame: None)
            try:
                os.kill(os.getpid(), signal.SIGINT)
            finally:
                signal.signal(signal.SIGINT, previous)
        return real(*args, **kwargs)

    monkeypatch.setattr(simulation, "replan", replan)
    out = tmp_path / "runs.csv"
    done = simulation.run_days(tiny, ["static"], runs=4, out=out, **QUICK)
    assert done.interrupted and 1 <= len(done.table) < 4
    assert list(pd.read_csv(out)["seed"]) == list(done.table["seed"])  # what is done, kept
    calls[:] = [1] * 5  # the next re-plan is where the Ctrl-C lands again
    with pytest.raises(KeyboardInterrupt):  # simulate_runs, without a file, raises it
        simulation.simulate_runs(tiny, ["static"], runs=2, **QUICK)
