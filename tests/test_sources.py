"""Sources: every kind of input gives the problem solvers see and re-checks a result
with something independent of the solver (the evaluator and validator, GCSPET's rules,
the file's own matrix)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import yardopt
from yardopt.generate import gcspet
from yardopt.io.gcspet import read_gcspet
from yardopt.io.tsplib import read_tsplib
from yardopt.sources import (
    READERS,
    GcspetSource,
    ProblemSource,
    TsplibSource,
    YardSource,
    as_source,
    read_source,
)

from .conftest import DATA, INSTANCES

GCSPET = DATA / "gcspet" / "example.dat"
TINY = DATA / "tsplib" / "tiny.atsp"


@pytest.mark.parametrize(
    ("path", "kind"),
    [
        (INSTANCES / "ten_moves.yaml", "yard"),
        (DATA / "small.yaml", "yard"),
        (GCSPET, "gcspet"),
        (TINY, "tsplib"),
    ],
)
def test_files_are_read_by_their_suffix(path, kind):
    source = read_source(path)
    assert source.kind == kind and source.n_moves > 0 and source.n_cranes >= 1
    assert path.suffix in READERS
    assert as_source(str(path)).kind == kind  # a path as text is read the same way


@pytest.mark.parametrize("name", ["plan.txt", "day", "day.YAML.bak"])
def test_an_unknown_suffix_names_the_known_ones(tmp_path, name):
    path = tmp_path / name
    path.write_text("x")
    with pytest.raises(yardopt.ModelError, match=r"unknown file type .*\.atsp"):
        read_source(path)


def test_every_input_kind_has_its_adapter(ten_moves):
    problem = yardopt.Problem.from_matrix(np.array([[0, 3], [4, 0]]), "two")
    adapted = {
        YardSource: ten_moves,
        GcspetSource: read_gcspet(GCSPET),
        TsplibSource: read_tsplib(TINY),
        ProblemSource: problem,
    }
    for kind, thing in adapted.items():
        assert isinstance(as_source(thing), kind)
    source = as_source(ten_moves)
    assert as_source(source) is source  # a source of the caller's own passes through


@pytest.mark.parametrize("thing", [42, None, {"moves": []}, [1, 2]])
def test_anything_else_is_refused_by_name(thing):
    with pytest.raises(yardopt.ModelError, match="instance: cannot solve a"):
        as_source(thing)


def test_a_yard_plan_is_re_timed_by_the_evaluator_and_validated(ten_moves):
    result = yardopt.solve(ten_moves, "nearest")
    assert result.schedule is not None and len(result.schedule) == ten_moves.n_moves
    again = as_source(ten_moves).attach(
        yardopt.build_problem(ten_moves), replace(result, schedule=None, kpis=None)
    )
    assert again.kpis == result.kpis
    assert again.components == result.components


def test_a_yard_plan_that_breaks_a_rule_is_a_bug_not_a_result(ten_moves, monkeypatch):
    import yardopt.sources as sources

    result = yardopt.solve(ten_moves, "nearest")
    monkeypatch.setattr(sources, "schedule_problems", lambda *a, **k: ["move M01 late"])
    with pytest.raises(yardopt.SolverError, match="invalid schedule: move M01 late"):
        as_source(ten_moves).attach(yardopt.build_problem(ten_moves), result)


def test_a_tour_is_re_costed_from_the_files_matrix():
    source = read_source(TINY)
    result = yardopt.solve(source, "nearest")
    problem = source.problem(None)
    lying = replace(result, cost=yardopt.Cost((result.cost[0] - 1,), ("tour",)))
    with pytest.raises(yardopt.SolverError, match="the file's matrix"):
        source.attach(problem, lying)
    not_a_tour = replace(result, routes=((1, 1),))
    with pytest.raises(yardopt.SolverError, match="not a permutation"):
        source.attach(problem, not_a_tour)


def test_a_tsplib_file_has_one_objective():
    with pytest.raises(yardopt.ModelError, match="one objective, tour"):
        read_source(TINY).problem("makespan")
    assert read_source(TINY).problem("tour").objective.name == "tour"


def test_a_gcspet_plan_is_checked_against_gcspets_rules_and_says_its_rails():
    instance = gcspet(8, 2, 0.4, seed=3)
    result = yardopt.solve(instance, "nearest")
    assert "rails bounded (GCSPET.jl's crane zones)" in result.message
    assert set(result.schedule["kind"]) <= {"truck load", "truck unload", "train load",
                                            "train unload"}  # fmt: skip
    assert result.kpis["makespan"] == result.schedule["end"].max()


def test_a_bare_problem_is_costed_by_itself():
    problem = yardopt.Problem.from_matrix(np.array([[0, 3, 9], [4, 0, 2], [1, 8, 0]]), "three")
    result = yardopt.solve(problem, "nearest")
    assert result.components == {"tour": result.cost[0]}
    assert as_source(problem).problem(None) is problem
