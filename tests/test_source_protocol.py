"""What a source answers for its kind, so that no caller tests the kind: the plan files
it writes and how, how a written plan is checked, which options apply, and a line
describing it."""

from __future__ import annotations

import re

import numpy as np
import pytest

import yardopt
from yardopt.plan_files import SCHEDULE_SUFFIXES, DoesNotApply
from yardopt.sources import GcspetSource, ProblemSource, TsplibSource, YardSource, read_source

from .conftest import DATA, INSTANCES

TEN = INSTANCES / "ten_moves.yaml"
GCSPET = DATA / "gcspet" / "example.dat"
TINY = DATA / "tsplib" / "tiny.atsp"


def _problem_source():
    return ProblemSource(yardopt.Problem.from_matrix(np.array([[0, 3], [4, 0]]), "two"))


@pytest.mark.parametrize(
    ("source", "suffixes"),
    [
        (lambda: read_source(TEN), SCHEDULE_SUFFIXES),
        (lambda: read_source(GCSPET), (".csv", ".json", ".sched")),
        (lambda: read_source(TINY), ()),
        (_problem_source, ()),
    ],
)
def test_each_kind_says_which_plan_files_it_writes(source, suffixes):
    assert source().plan_suffixes == suffixes


@pytest.mark.parametrize(
    ("path", "options", "field", "says"),
    [
        (TEN, {"rails": "open"}, "rails", "applies to GCSPET files"),
        (TEN, {"rails": "open", "cranes": 2}, "rails", "applies to GCSPET files"),
        (GCSPET, {"cranes": 2}, "cranes", "applies to yard instances, not gcspet files"),
        (GCSPET, {"rails": "open", "cranes": 2}, "cranes", "not gcspet files"),
        (TINY, {"rails": "open"}, "rails", "applies to GCSPET files"),
        (TINY, {"cranes": 3}, "cranes", "applies to yard instances, not tsplib files"),
    ],
)
def test_an_option_that_does_not_apply_is_refused_by_name(path, options, field, says):
    with pytest.raises(DoesNotApply, match=says) as caught:
        read_source(path).with_options(**options)
    assert caught.value.field == field


def test_the_options_that_apply():
    yard = read_source(TEN)
    assert yard.with_options() is yard and yard.with_options(rails=None, cranes=None) is yard
    two = yard.with_options(cranes=2)
    assert isinstance(two, YardSource) and two.n_cranes == 2 and yard.n_cranes == 1
    gcspet = read_source(GCSPET)
    opened = gcspet.with_options(rails="open")
    assert isinstance(opened, GcspetSource) and opened.instance.rails == "open"
    assert gcspet.instance.rails == "bounded"
    tsplib = read_source(TINY)
    assert tsplib.with_options() is tsplib
    problem = _problem_source()
    assert problem.with_options() is problem
    with pytest.raises(DoesNotApply, match="not problem files"):
        problem.with_options(cranes=2)


def test_each_kind_describes_itself():
    assert read_source(TEN).describe().startswith("instance 'ten_moves': 10 moves, 1 crane(s)")
    assert read_source(GCSPET).describe() == (
        "GCSPET instance: 10 jobs, 4 cranes, 5 truck jobs; rails bounded, jobs numbered 0 to "
        "9 in column order"
    )
    assert "nodes" in read_source(TINY).describe()
    assert _problem_source().describe() == "problem 'two': 1 moves, 1 crane(s)"  # node 0 the depot


@pytest.mark.parametrize("suffix", SCHEDULE_SUFFIXES)
def test_a_yard_plan_is_written_by_its_suffix(tmp_path, suffix):
    source = read_source(TEN)
    path = tmp_path / f"plan{suffix}"
    source.write_plan(yardopt.solve(source, "nearest"), path)
    assert path.stat().st_size > 0


def test_a_yard_plan_written_and_checked(tmp_path):
    source = read_source(TEN).with_options(cranes=2)
    result = yardopt.solve(source, "fcfs")
    path = tmp_path / "plan.csv"
    source.write_plan(result, path)
    check = source.check_plan(path)
    assert check.valid and check.summary.startswith("makespan ")
    # the same plan checked against one crane's instance breaks its rules
    assert not read_source(TEN).check_plan(path).valid


def test_a_gcspet_plan_written_and_checked(tmp_path):
    source = read_source(GCSPET)
    result = yardopt.solve(source, "nearest")
    for suffix in source.plan_suffixes:
        source.write_plan(result, tmp_path / f"plan{suffix}")
    says = re.escape("unknown file type '.xlsx' (.csv, .json, .sched)")
    with pytest.raises(DoesNotApply, match=says):
        source.write_plan(result, tmp_path / "plan.xlsx")  # its jobs have no work orders
    check = source.check_plan(tmp_path / "plan.sched", instance_file="example.dat")
    assert check.valid and "last trajectory point" in check.summary
    other = read_source(DATA / "gcspet" / "hand.dat")
    assert other.check_plan(tmp_path / "plan.sched").mismatch == (
        f"its instance lines are not {other.name}"
    )


@pytest.mark.parametrize(
    ("name", "says"),
    [("plan.sched", ".sched files hold GCSPET schedules only"), ("plan.pdf", "unknown file type")],
)
def test_a_yard_source_refuses_what_it_cannot_write(tmp_path, name, says):
    source = read_source(TEN)
    with pytest.raises(DoesNotApply, match=says):
        source.write_plan(yardopt.solve(source, "nearest"), tmp_path / name)


@pytest.mark.parametrize(
    ("name", "says"),
    [
        ("tour.csv", "this problem has no schedule to write"),
        ("tour.xlsx", "this problem has no schedule to write"),
        ("tour.sched", ".sched files hold GCSPET schedules only"),
    ],
)
def test_a_tsplib_source_writes_no_plan_file(tmp_path, name, says):
    source = read_source(TINY)
    assert isinstance(source, TsplibSource)
    with pytest.raises(DoesNotApply, match=says):
        source.write_plan(yardopt.solve(source, "nearest"), tmp_path / name)
    with pytest.raises(yardopt.ModelError, match="tsplib plans have no file to check"):
        source.check_plan(tmp_path / name)
    assert not list(tmp_path.iterdir())
