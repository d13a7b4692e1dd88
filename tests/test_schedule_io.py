"""Schedule files (yardopt.io.schedule): a plan written is the plan read back, and a file
that is not a schedule is refused in one line naming the file (and the column)."""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import pandas as pd
import pytest

import yardopt
from tests.conftest import INSTANCES
from yardopt.errors import ModelError
from yardopt.generate import with_cranes
from yardopt.io import schedule as schedule_io
from yardopt.io.schedule import (
    NUMBER_COLUMNS,
    PLAN_COLUMNS,
    PLAN_ID,
    TRAJECTORY_COLUMNS,
    CellError,
    Plan,
    read_pair,
    read_plan,
    read_schedule,
    read_trajectories,
    trajectory_path,
    write_pair,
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


# ---------------------------------------------------------------- a plan is two files, one plan


def test_both_files_carry_one_plan_id_and_the_same_plan_gives_the_same_files(tmp_path, two_cranes):
    write_schedule(tmp_path / "a.csv", two_cranes)
    write_schedule(tmp_path / "b.csv", two_cranes)
    ids = {pd.read_csv(p)[PLAN_ID].iloc[0] for p in tmp_path.glob("*.csv")}
    assert len(ids) == 1  # four files, one id: a digest of the plan, not a draw
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    schedule, trajectories = read_pair(tmp_path / "a.csv")
    assert PLAN_ID not in schedule and trajectories is not None and PLAN_ID not in trajectories


@pytest.fixture(scope="module")
def other_plan(two_crane_day):
    return yardopt.solve(two_crane_day, "fcfs")


def test_a_write_cut_off_between_the_files_is_refused_naming_both(
    tmp_path, monkeypatch, two_cranes, other_plan
):
    path = tmp_path / "plan.csv"
    write_schedule(path, two_cranes)
    real = schedule_io.atomic_write

    def killed_at_the_schedule(target, content):  # SIGKILL after the first rename
        if Path(target) == path:
            raise KeyboardInterrupt
        real(target, content)

    monkeypatch.setattr(schedule_io, "atomic_write", killed_at_the_schedule)
    with pytest.raises(KeyboardInterrupt):
        write_schedule(path, other_plan)
    monkeypatch.undo()
    beside = trajectory_path(path)
    for read in (read_plan, read_pair):
        with pytest.raises(ModelError, match="belongs to another plan") as refused:
            read(path)
        text = str(refused.value)
        assert str(path) in text and str(beside) in text and "\n" not in text
    write_schedule(path, other_plan)  # written again: whole
    assert read_plan(path).trajectories is not None


def test_files_of_two_plans_side_by_side_are_refused(tmp_path, two_cranes, other_plan):
    write_schedule(tmp_path / "a.csv", two_cranes)
    write_schedule(tmp_path / "b.csv", other_plan)
    trajectory_path(tmp_path / "b.csv").replace(trajectory_path(tmp_path / "a.csv"))
    with pytest.raises(ModelError, match="belongs to another plan"):
        read_plan(tmp_path / "a.csv")
    # trajectories without the id beside a schedule with one: an older plan's
    frame = pd.read_csv(trajectory_path(tmp_path / "a.csv")).drop(columns=[PLAN_ID])
    frame.to_csv(trajectory_path(tmp_path / "a.csv"), index=False)
    with pytest.raises(ModelError, match=r"plan_id [0-9a-f]{16} and none"):
        read_plan(tmp_path / "a.csv")


def test_files_without_ids_are_read_as_they_are(tmp_path, two_cranes):
    path = tmp_path / "plan.csv"
    two_cranes.schedule.to_csv(path, index=False)
    two_cranes.trajectories.to_csv(trajectory_path(path), index=False)
    assert read_plan(path).trajectories is not None


def test_one_crane_removes_an_earlier_plans_trajectories(tmp_path, two_cranes):
    path = tmp_path / "plan.csv"
    write_schedule(path, two_cranes)
    one = yardopt.solve(yardopt.read_instance(INSTANCES / "ten_moves.yaml"), "nearest")
    write_schedule(path, one)
    assert not trajectory_path(path).exists()
    assert read_plan(path).trajectories is None


def test_a_move_field_named_plan_id_is_kept_beside_the_id(tmp_path, two_cranes):
    schedule = two_cranes.schedule.assign(plan_id="mine", meta_plan_id="also mine")
    path = tmp_path / "plan.csv"
    write_pair(path, schedule, two_cranes.trajectories)
    read = read_schedule(path)
    assert set(read["meta_meta_plan_id"]) == {"mine"} and set(read["meta_plan_id"]) == {"also mine"}
    assert read_plan(path).trajectories is not None


# ---------------------------------------------------------------- broken files: one line


def _plan_text(two_cranes) -> tuple[str, str]:
    buffer, paths = io.StringIO(), io.StringIO()
    two_cranes.schedule.to_csv(buffer, index=False)
    two_cranes.trajectories.to_csv(paths, index=False)
    return buffer.getvalue(), paths.getvalue()


def _longer_row(text: str, row: int) -> str:
    lines = text.splitlines()
    lines[row] += ",9"
    return "\n".join(lines) + "\n"


def _cell(text: str, row: int, column: str, value: str) -> str:
    frame = pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False)
    frame.loc[row - 1, column] = value
    return frame.to_csv(index=False)


@pytest.mark.parametrize(
    ("which", "mutate", "says"),
    [
        ("schedule", lambda s: s.replace(",", ',"', 7), "not a readable CSV file"),
        ("schedule", lambda s: _cell(s, 3, "pick", "abc"), "row 3, pick: 'abc' is not a finite"),
        ("schedule", lambda s: _cell(s, 2, "drop_x", "NaN"), "row 2, drop_x: 'NaN' is not a"),
        ("schedule", lambda s: _cell(s, 4, "end", "inf"), "row 4, end: 'inf' is not a finite"),
        ("schedule", lambda s: _cell(s, 1, "start", ""), "row 1, start: blank: a finite number"),
        ("schedule", lambda s: _cell(s, 5, "move", ""), "row 5, move: blank: a value is needed"),
        ("schedule", lambda s: _cell(s, 2, "due", "soon"), "row 2, due: 'soon' is not a finite"),
        ("schedule", lambda s: s.splitlines()[0] + "\n", "no moves: the file has its header"),
        ("schedule", lambda s: s.replace("pick_z", "pz", 1), "pick_z: column missing"),
        ("schedule", lambda s: _longer_row(s, 1), "more cells than the header"),
        ("schedule", lambda s: _longer_row(s, 3), "fields in line 4"),
        ("trajectories", lambda s: s.replace(",", ',"', 3), "not a readable CSV file"),
        ("trajectories", lambda s: _cell(s, 3, "t", "x"), "row 3, t: 'x' is not a finite"),
        ("trajectories", lambda s: _cell(s, 1, "x", ""), "row 1, x: blank: a finite number"),
        ("trajectories", lambda s: _cell(s, 2, "crane", ""), "row 2, crane: blank: a value"),
        ("trajectories", lambda s: s.replace("crane,t,x", "crane,t,y"), "x: column missing"),
        ("trajectories", lambda s: s.splitlines()[0] + "\n", "no rows: the file has its header"),
        ("trajectories", lambda s: "", "not a readable CSV file"),
    ],
)
def test_a_broken_plan_file_is_one_line_naming_file_row_and_column(
    tmp_path, two_cranes, which, mutate, says
):
    path = tmp_path / "plan.csv"
    schedule, paths = _plan_text(two_cranes)
    path.write_text(mutate(schedule) if which == "schedule" else schedule)
    trajectory_path(path).write_text(mutate(paths) if which == "trajectories" else paths)
    named = path if which == "schedule" else trajectory_path(path)
    with pytest.raises(ModelError, match=re.escape(says)) as refused:
        read_plan(path)
    assert str(refused.value).startswith(f"{named}: ") and "\n" not in str(refused.value)


def test_the_readers_give_typed_frames(tmp_path, two_cranes):
    path = tmp_path / "plan.csv"
    write_schedule(path, two_cranes)
    schedule = read_schedule(path)
    assert all(pd.api.types.is_numeric_dtype(schedule[c]) for c in NUMBER_COLUMNS)
    assert pd.api.types.is_integer_dtype(schedule["seq"])
    assert all(isinstance(v, str) for c in ("move", "crane", "container") for v in schedule[c])
    assert schedule["truck"].isna().any() and schedule["due"].isna().any()  # blank: none
    paths = read_trajectories(trajectory_path(path))
    assert list(paths.columns) == list(TRAJECTORY_COLUMNS)
    assert pd.api.types.is_float_dtype(paths["t"]) and "" in set(paths["move"])


def test_a_cell_problem_of_a_schedule_to_check_is_a_cell_error(tmp_path, two_cranes):
    path = tmp_path / "plan.csv"
    schedule, _ = _plan_text(two_cranes)
    path.write_text(_cell(schedule, 2, "pick", ""))
    assert read_schedule(path)["pick"].isna().sum() == 1  # a schedule to check: NaN
    path.write_text(_cell(schedule, 2, "pick", "later"))
    with pytest.raises(CellError, match="row 2, pick") as refused:
        read_schedule(path)
    assert refused.value.source == str(path) and refused.value.field == "row 2, pick"
