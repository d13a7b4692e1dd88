"""Schedule files (yardopt.io.schedule): a plan written is the plan read back, and a file
that is not a schedule is refused in one line naming the file (and the column)."""

from __future__ import annotations

import json
import re

import pandas as pd
import pytest

import yardopt
from tests.conftest import INSTANCES
from yardopt.errors import ModelError
from yardopt.generate import with_cranes
from yardopt.io.schedule import (
    PLAN_COLUMNS,
    Plan,
    read_plan,
    read_schedule,
    read_trajectories,
    trajectory_path,
    write_schedule,
)


@pytest.fixture(scope="module")
def two_crane_day():
    return with_cranes(yardopt.read_instance(INSTANCES / "ten_moves.yaml"), 2)


@pytest.fixture(scope="module")
def two_cranes(two_crane_day):
    return yardopt.solve(two_crane_day, "nearest")


def test_the_trajectories_sit_beside_the_schedule(tmp_path):
    assert trajectory_path(tmp_path / "plan.csv") == tmp_path / "plan.trajectories.csv"
    assert trajectory_path("out/a.b.csv").name == "a.b.trajectories.csv"


def test_a_written_plan_reads_back_the_same(tmp_path, two_crane_day, two_cranes):
    path = tmp_path / "plan.csv"
    write_schedule(path, two_cranes)
    assert trajectory_path(path).is_file()
    plan = read_plan(path)
    pd.testing.assert_frame_equal(
        plan.schedule[list(PLAN_COLUMNS)],
        two_cranes.schedule[list(PLAN_COLUMNS)].astype({"move": str, "crane": str}),
        check_dtype=False,
    )
    assert plan.trajectories is not None
    written = two_cranes.trajectories.astype({"move": str, "crane": str})
    pd.testing.assert_frame_equal(plan.trajectories, written, check_dtype=False)
    # the re-planned day is itself a plan: re-planning from the file works
    now = float(plan.schedule["pick"].median())
    again = yardopt.replan(two_crane_day, plan, [], now, solver="static")
    assert len(again.schedule) == len(plan.schedule)


def test_one_crane_writes_no_trajectories(tmp_path):
    result = yardopt.solve(yardopt.read_instance(INSTANCES / "ten_moves.yaml"), "nearest")
    path = tmp_path / "one.csv"
    write_schedule(path, result)
    assert not trajectory_path(path).exists()
    assert read_plan(path).trajectories is None


def test_json_holds_the_whole_result(tmp_path, two_cranes):
    path = tmp_path / "plan.json"
    write_schedule(path, two_cranes)
    payload = json.loads(path.read_text())
    assert payload["solver"] == "nearest"
    assert len(payload["schedule"]) == len(two_cranes.schedule)


def test_a_move_named_like_a_missing_value_keeps_its_name(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("crane,move,pick,due\nR1,NA,1.5,\nR1,null,2.0,3\n")
    schedule = read_schedule(path)
    assert list(schedule["move"]) == ["NA", "null"]
    assert schedule["due"].isna().tolist() == [True, False]


def test_trajectory_marks_are_text_and_blank_where_no_move(tmp_path):
    path = tmp_path / "t.trajectories.csv"
    path.write_text("crane,t,x,move\n1,0,0,\n1,5,3.5,007\n")
    paths = read_trajectories(path)
    assert list(paths["move"]) == ["", "007"] and list(paths["crane"]) == ["1", "1"]


@pytest.mark.parametrize(
    ("content", "problem"),
    [
        ("", "not a readable CSV file"),
        ("crane,seq\nRMG1,0\n", "move: column missing (a schedule from yardopt solve --out)"),
        (",".join(c for c in PLAN_COLUMNS if c != "drop_z") + "\n", "drop_z: column missing"),
        ('crane,"seq\nRMG1,0\n', "not a readable CSV file"),
        (b"\xff\xfe\x00bad", "not a readable CSV file"),
    ],
)
def test_a_file_that_is_not_a_plan_is_named(tmp_path, content, problem):
    path = tmp_path / "plan.csv"
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    with pytest.raises(ModelError, match=re.escape(problem)) as refused:
        read_plan(path)
    assert str(refused.value).startswith(f"{path}: ")
    assert len(str(refused.value).splitlines()) == 1


@pytest.mark.parametrize(("name", "problem"), [("nothing.csv", "no such file"), ("", "regular")])
def test_a_missing_file_or_a_folder_is_named(tmp_path, name, problem):
    path = tmp_path / name
    with pytest.raises(ModelError, match=problem):
        read_plan(path)


def test_unreadable_trajectories_beside_a_plan_name_their_file(tmp_path, two_cranes):
    path = tmp_path / "plan.csv"
    write_schedule(path, two_cranes)
    trajectory_path(path).write_bytes(b"")
    with pytest.raises(ModelError, match="not a readable CSV") as refused:
        read_plan(path)
    assert str(trajectory_path(path)) in str(refused.value)


def test_what_cannot_be_written_is_refused(tmp_path, two_cranes):
    with pytest.raises(ModelError, match=re.escape("unknown file type '.txt'")):
        write_schedule(tmp_path / "plan.txt", two_cranes)
    tour = yardopt.solve(yardopt.Problem.from_matrix([[0, 1], [1, 0]]), "nearest")
    with pytest.raises(ModelError, match="no schedule to write"):
        write_schedule(tmp_path / "tour.csv", tour)


def test_a_plan_from_what_callers_hold(two_cranes):
    schedule, paths = two_cranes.schedule, two_cranes.trajectories
    held = Plan.of(two_cranes)
    assert held.schedule is schedule and held.trajectories is paths
    assert Plan.of(schedule).trajectories is None
    assert Plan.of((schedule, paths)).trajectories is paths
    plan = Plan(schedule)
    assert Plan.of(plan) is plan
    with pytest.raises(ModelError, match="must be a Result, a schedule or a Plan"):
        Plan.of("plan.csv")
    tour = yardopt.solve(yardopt.Problem.from_matrix([[0, 1], [1, 0]]), "nearest")
    with pytest.raises(ModelError, match="no schedule"):
        Plan.of(tour)


def test_the_public_names_stay_where_they_were():
    from yardopt.day import replanning

    assert yardopt.Plan is Plan and replanning.Plan is Plan
    assert yardopt.read_plan is read_plan and replanning.read_plan is read_plan
