"""What a plan is judged by: the one component table and everything it reaches (the
kernels' indices, the bounds, the evaluator's KPIs, the help texts), objectives parsed
and resolved, costs compared, the truck-waiting rule, gaps."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import yardopt
from solvers import levels
from yardopt.objectives import (
    COMPONENT_HELP,
    COMPONENT_TABLE,
    COMPONENTS,
    KPI_OF,
    OBJECTIVE_HELP,
    OBJECTIVES,
    TIMED,
    Cost,
    Objective,
    gap_text,
    level_bounds,
    lexicographic_gap,
    objective,
    parse_objective,
    truck_waits,
)
from yardopt.timing.bounds import COMPONENT_BOUNDS, UNBOUNDED, component_bounds
from yardopt.timing.evaluate import KPI_UNITS

from .conftest import INSTANCES

# --------------------------------------------------------------------- the table


def test_the_table_is_the_one_source_of_the_component_lists():
    assert tuple(c.name for c in COMPONENT_TABLE) == COMPONENTS
    assert len(set(COMPONENTS)) == len(COMPONENTS)
    assert set(COMPONENT_HELP) == set(COMPONENTS) and all(COMPONENT_HELP.values())
    assert TIMED == {"lateness", "truck_waiting", "makespan"}
    assert set(KPI_OF) == set(COMPONENTS) - {"tour"}


def test_the_kernels_hold_the_components_in_the_tables_order():
    indices = {
        "lateness": levels.LATENESS,
        "truck_waiting": levels.WAITING,
        "empty_travel": levels.TRAVEL,
        "makespan": levels.MAKESPAN,
        "tour": levels.TOUR,
        "reassigned": levels.REASSIGNED,
    }
    assert set(indices) == set(COMPONENTS), "a new component needs its kernel index"
    assert all(COMPONENTS[i] == name for name, i in indices.items())
    assert levels.N_COMPONENTS == len(COMPONENTS)
    # Objective.matrix puts each weight in the component's kernel column
    matrix = parse_objective("lateness>truck_waiting=2,makespan").matrix()
    assert matrix[0, levels.LATENESS] == 1 and matrix[1, levels.WAITING] == 2
    assert matrix[1, levels.MAKESPAN] == 1 and matrix.sum() == 4


def test_every_component_has_a_bound_or_a_reason():
    for name in COMPONENTS:
        assert (name in COMPONENT_BOUNDS) != (name in UNBOUNDED), name
    assert all(UNBOUNDED.values())


def test_every_component_of_a_yard_plan_is_a_kpi_in_seconds():
    day = yardopt.read_instance(INSTANCES / "ten_moves.yaml")
    result = yardopt.solve(day, "nearest")
    for name, kpi in KPI_OF.items():
        assert KPI_UNITS.get(kpi) == "s", name
        if name != "reassigned":  # a re-plan's only
            assert kpi in result.kpis, name


def test_bounds_are_given_for_the_components_the_objective_uses(ten_moves):
    problem = yardopt.build_problem(ten_moves, objective="lateness>empty_travel")
    values, methods = component_bounds(problem)
    assert set(values) == set(methods) == {"lateness", "empty_travel"}
    assert all(v >= 0 for v in values.values())


def test_the_help_names_every_component_and_objective():
    from cli import build_parser

    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command")
    solve = commands.choices["solve"]
    option = next(a for a in solve._actions if "--objective" in a.option_strings)
    for name in (*COMPONENTS, *OBJECTIVES):
        assert name in option.help, name
    assert set(OBJECTIVE_HELP) == set(OBJECTIVES)


# --------------------------------------------------------------------- objectives


@pytest.mark.parametrize(
    ("text", "levels_"),
    [
        ("terminal", (("lateness",), ("truck_waiting",), ("empty_travel",), ("makespan",))),
        ("lateness>truck_waiting", (("lateness",), ("truck_waiting",))),
        ("makespan+0.5*truck_waiting", (("makespan", "truck_waiting"),)),
        ("lateness=1000,truck_waiting=1", (("lateness", "truck_waiting"),)),
        ("  tour ", (("tour",),)),
    ],
)
def test_objectives_parse_into_levels(text, levels_):
    parsed = parse_objective(text)
    assert tuple(tuple(c for c, _ in level) for level in parsed.levels) == levels_


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("", "non-empty"),
        ("speed", "unknown component 'speed'"),
        ("lateness=0", "must be a number > 0"),
        ("lateness=nan", "must be a number > 0"),
        ("lateness=x", "is not a number"),
        ("2*lateness=3", "cannot read"),
        ("lateness>lateness", "appears twice"),
        ("tour>makespan", "combines with nothing else"),
        ("lateness>>makespan", "cannot read ''"),
    ],
)
def test_bad_objectives_name_what_is_wrong(spec, message):
    with pytest.raises(yardopt.ModelError, match=message):
        parse_objective(spec)


def test_resolving_keeps_objectives_and_weighs_guo_et_al():
    terminal = OBJECTIVES["terminal"]
    assert objective(terminal) is terminal
    assert objective(None, default="makespan") is OBJECTIVES["makespan"]
    weighted = objective("makespan_waiting", waiting_weight=3.0)
    assert weighted.levels == ((("makespan", 1.0), ("truck_waiting", 3.0)),)
    with pytest.raises(yardopt.ModelError, match="waiting_weight"):
        objective("makespan_waiting", waiting_weight=-1.0)


def test_the_problem_builders_resolve_the_objective_with_their_default(ten_moves):
    from yardopt.generate import gcspet
    from yardopt.sources import as_source

    assert as_source(ten_moves).problem(None).objective.name == "terminal"
    assert as_source(gcspet(6, 2, 0.4, seed=1)).problem(None).objective.name == ("makespan_waiting")
    made = as_source(ten_moves).problem("lateness>makespan")
    assert made.objective.level_names == ("lateness", "makespan")
    assert as_source(made).problem(None) is made
    assert as_source(made).problem("makespan").objective.name == "makespan"


@given(
    st.lists(st.floats(0, 1e6), min_size=4, max_size=4),
    st.lists(st.floats(0, 1e6), min_size=4, max_size=4),
)
def test_costs_compare_level_by_level(a, b):
    names = ("lateness", "truck_waiting", "empty_travel", "makespan")
    ca, cb = Cost(a, names), Cost(b, names)
    assert (ca < cb) == (tuple(a) < tuple(b))
    assert ca.names == names and ca.scaled(0.1) == Cost([round(v * 0.1, 9) for v in a])


def test_a_weighted_level_is_the_weighted_sum_of_its_components():
    judged = Objective("mix", ((("lateness", 1000.0),), (("makespan", 1.0), ("empty_travel", 0.5))))
    cost = judged.evaluate({"lateness": 2.0, "makespan": 10.0, "empty_travel": 4.0})
    assert tuple(cost) == (2000.0, 12.0)
    assert level_bounds(judged, {"makespan": 8.0}) == Cost((0.0, 8.0))


# --------------------------------------------------------------------- truck waiting


def test_truck_waiting_runs_from_the_arrival_to_the_pick_or_the_drop():
    role = np.array([0, 1, 2, 1])
    pick = np.array([50.0, 50.0, 50.0, 30.0])
    end = np.array([80.0, 80.0, 80.0, 60.0])
    arrival = np.array([10.0, 10.0, 10.0, 40.0])
    # no truck; a delivering truck until the pick; a collecting one until the end;
    # a truck that came after the pick could happen waits a negative time (the
    # solvers never plan that: the pick waits for its release)
    assert list(truck_waits(role, pick, end, arrival)) == [0.0, 40.0, 70.0, -10.0]


def test_the_evaluator_and_the_problem_agree_on_truck_waiting(ten_moves):
    result = yardopt.solve(ten_moves, "nearest", objective="truck_waiting")
    exact = result.kpis["truck_wait_total"]
    assert result.objective is not None and result.objective[0] == pytest.approx(exact)
    # the solvers' 0.1 s grid rounds every time up: at most a step a move more
    assert exact <= result.cost[0] <= exact + 0.1 * ten_moves.n_moves
    rows = result.schedule.dropna(subset=["truck_wait"])
    assert rows["truck_wait"].sum() == pytest.approx(result.kpis["truck_wait_total"])


# --------------------------------------------------------------------- gaps


@pytest.mark.parametrize(
    ("cost", "bound", "gap"),
    [
        ((0, 100), (0, 80), 0.25),
        ((5, 100), (0, 80), math.inf),
        ((5, 100), (4, 100), 0.25),
        ((4, 80), (4, 80), 0.0),
    ],
)
def test_the_lexicographic_gap_is_that_of_the_first_level_not_proven(cost, bound, gap):
    assert lexicographic_gap(cost, bound) == gap


def test_gaps_read_as_percentages_or_unbounded():
    assert gap_text(0.1234) == "12.34 %"
    assert gap_text(math.inf) == "unbounded"
