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
