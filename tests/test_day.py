"""A terminal's day: the generator, the default objective, and plans judged as the
terminal judges them (no train late where a plan can avoid it, then truck waiting)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import yardopt
from cli import main
from yardopt import InvalidArgument
from yardopt.generate import day
from yardopt.objectives import COMPONENTS, Objective

from .conftest import DATA, INSTANCES


@pytest.fixture(scope="module")
def small_day():
    return day(trains=2, wagons=3, truck_moves=4, cranes=2, hours=8.0, tracks=2, seed=4)


def test_the_day_is_what_was_asked_for(small_day):
    inst = day(trains=6, wagons=10, truck_moves=40, cranes=3, hours=24.0, seed=1)
    assert len(inst.terminal.trains) == 6 and len(inst.cranes) == 3
    assert 6 * 10 * 2 * 2 * 0.5 < inst.n_moves - 40 <= 6 * 10 * 2 * 2
    # trains on one track come one after the other
    for track, trains in itertools.groupby(
        sorted(inst.terminal.trains, key=lambda t: (t.track, t.arrival)), key=lambda t: t.track
    ):
        trains = list(trains)
        assert all(a.departure <= b.arrival for a, b in itertools.pairwise(trains)), track
    # unloading is released at the arrival, every box of a train due at its departure
    for i in range(inst.n_moves):
        train = inst.train_of(i)
        if train is None:
            continue
        release, due = inst.window(i)
        t = next(t for t in inst.terminal.trains if t.id == train)
        assert release >= t.arrival and due == t.departure
    # the box a slot brings comes off before the one it takes
    assert inst.precedences
    for first, second in inst.precedences:
        assert inst.moves[first].origin == inst.moves[second].destination
    assert any("600-750 m" in a for a in inst.assumptions)
    assert any("80 ft" in a for a in inst.assumptions)


def test_same_seed_same_day():
    a, b = day(3, 5, 10, 2, seed=7), day(3, 5, 10, 2, seed=7)
    assert a.moves == b.moves and a.terminal == b.terminal
    assert day(3, 5, 10, 2, seed=8).moves != a.moves


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"trains": 0}, "trains must be"),
        ({"wagons": 40}, "do not fit"),
        ({"trains": 40, "tracks": 1, "hours": 10.0}, "less than 1.5 h"),
        ({"truck_moves": -1}, "truck_moves"),
    ],
)
def test_impossible_days_are_refused(kwargs, message):
    with pytest.raises(InvalidArgument, match=message):
        day(**({"trains": 2, "wagons": 3, "truck_moves": 2, "cranes": 1} | kwargs))


def test_generate_day_on_the_command_line(tmp_path, capsys):
    out = tmp_path / "day.yaml"
    assert main(["generate", "day", "--trains", "2", "--wagons", "4", "--truck-moves", "5",
                 "--cranes", "2", "--hours", "10", "--out", str(out)]) == 0  # fmt: skip
    assert "2 trains" in capsys.readouterr().out
    inst = yardopt.read_instance(out)  # the file round-trips, trains and all
    assert len(inst.terminal.trains) == 2 and inst.precedences


def test_the_shipped_day_is_the_readme_day():
    inst = yardopt.read_instance(INSTANCES / "day_800_3rmg.yaml")
    assert 750 <= inst.n_moves <= 850 and len(inst.cranes) == 3
    assert len(inst.terminal.trains) >= 6


# --------------------------------------------------------------------- the objective


@settings(max_examples=200)
@given(
    st.lists(st.integers(0, 10**6), min_size=4, max_size=4),
    st.lists(st.integers(0, 10**6), min_size=4, max_size=4),
    st.lists(st.floats(1e-3, 1e3), min_size=3, max_size=3),
)
def test_a_later_component_never_buys_an_earlier_one(a, b, weights):
    # whatever the weights inside the later levels, the first differing level decides
    objective = Objective(
        "test",
        (
            (("lateness", 1.0),),
            (("truck_waiting", weights[0]), ("makespan", weights[1])),
            (("empty_travel", weights[2]),),
        ),
    )
    plan_a = dict(zip(("lateness", "truck_waiting", "makespan", "empty_travel"), a, strict=True))
    plan_b = dict(zip(("lateness", "truck_waiting", "makespan", "empty_travel"), b, strict=True))
    cost_a, cost_b = objective.evaluate(plan_a), objective.evaluate(plan_b)
    if a[0] != b[0]:
        assert (cost_a < cost_b) == (a[0] < b[0])


def test_objectives_are_parsed_and_explained():
    terminal = yardopt.parse_objective("terminal")
    assert terminal.level_names == ("lateness", "truck_waiting", "empty_travel", "makespan")
    weighted = yardopt.parse_objective("lateness=1000,truck_waiting=1,empty_travel=0.1")
    assert not weighted.lexicographic and weighted.uses == {
        "lateness", "truck_waiting", "empty_travel"
    }  # fmt: skip
    mixed = yardopt.parse_objective("lateness > makespan + 0.5*truck_waiting")
    assert mixed.levels == ((("lateness", 1.0),), (("makespan", 1.0), ("truck_waiting", 0.5)))
    assert set(COMPONENTS) >= terminal.uses


@pytest.mark.parametrize(
    "text", ["", "happiness", "lateness=-1", "lateness=abc", "2*lateness=3", "lateness>lateness"]
)
def test_bad_objectives_are_one_line_errors(text):
    with pytest.raises(yardopt.ModelError):
        yardopt.parse_objective(text)


# --------------------------------------------------------------------- the plans


@pytest.mark.parametrize("weight", [0.001, 1.0, 1000.0])
def test_no_plan_buys_truck_waiting_with_lateness(small_day, weight):
    # the optimum of the first level, proven by the exact model, is what the search
    # reaches however much truck waiting weighs after it
    objective = f"lateness>truck_waiting={weight:g}"
    best = yardopt.solve(
        small_day, "exact", objective=objective, time_limit=30, options={"workers": 1}
    )
    assert best.bound is not None and best.bound[0] == best.cost[0]  # level one proven
    fleet = yardopt.solve(small_day, "fleet", objective=objective, time_limit=3, seed=0)
    assert fleet.cost[0] == best.cost[0]
    assert fleet.kpis["lateness"] == pytest.approx(fleet.cost[0], abs=1)


def _tiny_days():
    out = []
    for seed in range(6):
        inst = day(trains=1, wagons=2, truck_moves=2, cranes=2, hours=3.0, tracks=1, seed=seed)
        out.append(inst)
    return out


@pytest.mark.parametrize("which", range(6))
def test_deadlines_hold_where_a_plan_can_hold_them(which):
    inst = _tiny_days()[which]
    best = yardopt.solve(inst, "exact", time_limit=30, options={"workers": 1})
    assert best.status == "optimal" or best.cost[0] == best.bound[0]
    fleet = yardopt.solve(inst, "fleet", time_limit=2, seed=0)
    # never a late train the optimum avoids (and never later than the optimum)
    assert fleet.cost[0] == best.cost[0]
    assert fleet.cost <= yardopt.solve(inst, "nearest").cost


def test_late_trains_are_named_with_the_reason():
    inst = yardopt.read_instance(DATA / "train_small.yaml")
    import dataclasses

    train = inst.terminal.trains[0]
    tight = dataclasses.replace(train, departure=train.arrival + 300)
    late = dataclasses.replace(inst, terminal=dataclasses.replace(inst.terminal, trains=(tight,)))
    result = yardopt.solve(late, "nearest")
    assert result.trains is not None and result.trains.iloc[0]["late"] > 0
    lines = result.late_trains()
    assert lines and "TR1" in lines[0] and "cannot leave on time in any plan" in lines[0]
    assert "TR1" in result.summary()


def test_fleet_improves_truck_waiting_without_breaking_deadlines():
    inst = day(trains=3, wagons=6, truck_moves=20, cranes=2, hours=10.0, seed=2)
    nearest = yardopt.solve(inst, "nearest")
    fcfs = yardopt.solve(inst, "fcfs")
    fleet = yardopt.solve(inst, "fleet", time_limit=5, seed=0)
    assert fleet.cost[0] <= min(nearest.cost[0], fcfs.cost[0])
    if fleet.cost[0] == nearest.cost[0]:
        assert fleet.cost[1] < nearest.cost[1]
    assert np.isfinite(fleet.kpis["truck_wait_mean"])
