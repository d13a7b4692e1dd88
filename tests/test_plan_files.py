"""Plan files: written by suffix (a schedule CSV with trajectories beside it, JSON,
a workbook, GCSPET's .sched), refused by name where a source cannot write them, and
checked against their instance by the validator or GCSPET's rules."""

from __future__ import annotations

import json
from dataclasses import replace

import pandas as pd
import pytest

import yardopt
from yardopt.generate import with_cranes
from yardopt.io.gcspet import read_gcspet, read_sched
from yardopt.plan_files import (
    PLAN_SUFFIXES,
    SCHEDULE_SUFFIXES,
    DoesNotApply,
    PlanCheck,
    cannot_write,
    check_sched_file,
    check_schedule_file,
    same_jobs,
    write_sched_file,
    write_schedule_file,
)

from .conftest import DATA

GCSPET = DATA / "gcspet" / "example.dat"
SCHED = DATA / "gcspet" / "example.sched"


@pytest.fixture(scope="module")
def two_cranes(ten_moves):
    instance = with_cranes(ten_moves, 2)
    return instance, yardopt.solve(instance, "fcfs")


def test_the_suffixes():
    assert SCHEDULE_SUFFIXES == (".csv", ".json", ".xlsx")
    assert PLAN_SUFFIXES == (*SCHEDULE_SUFFIXES, ".sched")


@pytest.mark.parametrize(
    ("name", "suffixes", "says"),
    [
        ("plan.sched", SCHEDULE_SUFFIXES, ".sched files hold GCSPET schedules only"),
        ("plan.sched", (), ".sched files hold GCSPET schedules only"),
        ("plan.csv", (), "this problem has no schedule to write"),
        ("plan.pdf", SCHEDULE_SUFFIXES, "unknown file type '.pdf' (.csv, .json, .xlsx)"),
        ("plan", SCHEDULE_SUFFIXES, "unknown file type '(none)' (.csv, .json, .xlsx)"),
        ("PLAN.PDF", SCHEDULE_SUFFIXES, "unknown file type '.pdf'"),
    ],
)
def test_what_cannot_be_written_says_why(name, suffixes, says):
    err = cannot_write(name, suffixes)
    assert isinstance(err, DoesNotApply) and isinstance(err, yardopt.ModelError)
    assert says in err.problem and err.field == "" and err.source == name
    assert str(err).startswith(f"{name}: ")


def test_a_schedule_csv_carries_its_trajectories_beside_it(two_cranes, tmp_path):
    instance, result = two_cranes
    path = tmp_path / "plan.csv"
    write_schedule_file(result, path)
    assert len(pd.read_csv(path)) == instance.n_moves
    beside = tmp_path / "plan.trajectories.csv"
    assert set(pd.read_csv(beside)["crane"]) == {"RMG1", "RMG2"}
    check = check_schedule_file(instance, path)
    assert check == PlanCheck(summary=f"makespan {result.kpis['makespan']:,.1f} s")
    assert check.valid


def test_json_and_workbook(ten_moves, tmp_path):
    result = yardopt.solve(ten_moves, "nearest")
    write_schedule_file(result, tmp_path / "plan.json")
    data = json.loads((tmp_path / "plan.json").read_text())
    assert data["solver"] == "nearest" and len(data["schedule"]) == 10
    write_schedule_file(result, tmp_path / "plan.xlsx", ten_moves)
    assert (tmp_path / "plan.xlsx").read_bytes()[:2] == b"PK"  # a zip: the workbook


@pytest.mark.parametrize("name", ["plan.sched", "plan.pdf", "plan"])
def test_a_schedule_file_of_another_type_is_refused(ten_moves, tmp_path, name):
    result = yardopt.solve(ten_moves, "nearest")
    with pytest.raises(DoesNotApply):
        write_schedule_file(result, tmp_path / name)
    assert not list(tmp_path.iterdir())


def test_a_result_without_a_schedule_has_nothing_to_write(ten_moves, tmp_path):
    result = replace(yardopt.solve(ten_moves, "nearest"), schedule=None)
    with pytest.raises(DoesNotApply, match="no schedule to write"):
        write_schedule_file(result, tmp_path / "plan.csv")


def test_a_broken_schedule_lists_its_problems(ten_moves, tmp_path):
    path = tmp_path / "plan.csv"
    write_schedule_file(yardopt.solve(ten_moves, "nearest"), path)
    frame = pd.read_csv(path)
    frame.loc[0, "arrive"] -= 10
    frame.to_csv(path, index=False)
    check = check_schedule_file(ten_moves, path)
    assert check.problems and not check.valid and check.summary == ""


@pytest.mark.parametrize("beside", ["missing", "empty"])
def test_several_cranes_need_their_trajectories(two_cranes, tmp_path, beside):
    instance, result = two_cranes
    path = tmp_path / "plan.csv"
    write_schedule_file(result, path)
    trajectories = tmp_path / "plan.trajectories.csv"
    if beside == "missing":
        trajectories.unlink()
    else:
        trajectories.write_text("")
    with pytest.raises(yardopt.ModelError, match="trajectories written beside the schedule"):
        check_schedule_file(instance, path)


@pytest.mark.parametrize(
    ("content", "says"), [(None, "no such file"), ("a,b\n1\n\x00,\n", "not a readable CSV")]
)
def test_an_unreadable_schedule_is_bad_input(ten_moves, tmp_path, content, says):
    path = tmp_path / "plan.csv"
    if content is not None:
        path.write_bytes(b"\xff\xfe" + content.encode())
    with pytest.raises(yardopt.ModelError, match=says):
        check_schedule_file(ten_moves, path)


def test_a_sched_file_round_trip(tmp_path):
    source = yardopt.read_source(GCSPET)
    result = yardopt.solve(source, "nearest")
    path = tmp_path / "plan.sched"
    write_sched_file(source.instance, source.problem(None), result, path)
    claimed, paths = read_sched(path)
    assert same_jobs(claimed, source.instance) and len(paths) == source.n_cranes
    check = check_sched_file(source.instance, path, "example.dat")
    assert check.valid and check.summary.startswith("last trajectory point at t = ")


def test_the_shipped_sched_file_is_valid():
    check = check_sched_file(read_gcspet(GCSPET), SCHED, "example.dat")
    assert check == PlanCheck(summary="last trajectory point at t = 32")


def test_a_sched_file_of_another_instance_is_not_this_ones(tmp_path):
    other = yardopt.read_source(DATA / "gcspet" / "hand.dat")
    path = tmp_path / "other.sched"
    write_sched_file(other.instance, other.problem(None), yardopt.solve(other, "fcfs"), path)
    check = check_sched_file(read_gcspet(GCSPET), path, "example.dat")
    assert check == PlanCheck(mismatch="its instance lines are not example.dat")
    assert not check.valid


def test_a_sched_file_breaking_gcspets_rules_lists_its_problems(tmp_path):
    lines = SCHED.read_text().splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith("t,"))
    lines[i] = "t," + ",".join("0" for _ in lines[i].split(",")[1:])
    path = tmp_path / "bad.sched"
    path.write_text("\n".join(lines) + "\n")
    check = check_sched_file(read_gcspet(GCSPET), path, "example.dat")
    assert check.problems and not check.mismatch and not check.valid


def test_same_jobs_by_column_or_by_id():
    instance = read_gcspet(GCSPET)
    claimed, _ = read_sched(SCHED)
    assert same_jobs(claimed, instance)
    moved = replace(instance, arrival=instance.arrival + 1)
    assert not same_jobs(claimed, moved)
    fewer = read_gcspet(DATA / "gcspet" / "hand.dat")
    assert not same_jobs(claimed, fewer)


@pytest.mark.parametrize("cranes", [1, 2])
def test_a_cell_that_is_not_a_number_is_a_problem_of_the_plan(ten_moves, tmp_path, cranes):
    instance = with_cranes(ten_moves, cranes) if cranes > 1 else ten_moves
    path = tmp_path / "plan.csv"
    write_schedule_file(yardopt.solve(instance, "fcfs"), path)
    frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    frame.loc[2, "drop"] = "abc"
    frame.to_csv(path, index=False)
    check = check_schedule_file(instance, path)
    assert check.problems == ("row 3, drop: 'abc' is not a finite number",)
    assert not check.valid


def test_a_cell_of_the_trajectories_names_their_file(two_cranes, tmp_path):
    instance, result = two_cranes
    path = tmp_path / "plan.csv"
    write_schedule_file(result, path)
    beside = tmp_path / "plan.trajectories.csv"
    frame = pd.read_csv(beside, dtype=str, keep_default_na=False)
    frame.loc[0, "t"] = "soon"
    frame.to_csv(beside, index=False)
    assert check_schedule_file(instance, path).problems == (
        f"{beside}: row 1, t: 'soon' is not a finite number",
    )


def test_a_schedule_beside_another_plans_trajectories_is_bad_input(two_cranes, tmp_path):
    instance, result = two_cranes
    write_schedule_file(result, tmp_path / "plan.csv")
    write_schedule_file(yardopt.solve(instance, "nearest"), tmp_path / "new.csv")
    (tmp_path / "new.trajectories.csv").replace(tmp_path / "plan.trajectories.csv")
    with pytest.raises(yardopt.ModelError, match="belongs to another plan") as refused:
        check_schedule_file(instance, tmp_path / "plan.csv")
    assert "plan.csv" in str(refused.value) and "plan.trajectories.csv" in str(refused.value)
