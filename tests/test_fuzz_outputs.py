"""Fuzzing what yardopt writes (issue #23): any ids and move fields go through the plan
CSV with its trajectories and back unchanged, through the workbook as text cells and
never formulas; mutated plan and trajectory files read as typed frames or fail in one
line (a YardoptError), never another exception."""

from __future__ import annotations

import dataclasses
import io
import string
from pathlib import Path
from tempfile import TemporaryDirectory

import openpyxl
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

import yardopt
from yardopt.errors import YardoptError
from yardopt.generate import with_cranes
from yardopt.io.cells import csv_text, neutralise, restore, restored_frame, workbook_text
from yardopt.io.excel import SHEET_NAME_LIMIT, sheet_names, workbook_bytes
from yardopt.io.schedule import (
    NUMBER_COLUMNS,
    PLAN_ID,
    read_pair,
    read_plan,
    trajectory_path,
    write_pair,
)
from yardopt.timing.evaluate import SCHEDULE_COLUMNS

from .conftest import INSTANCES

#: Texts that begin as a spreadsheet formula would, or with the escape itself.
STARTS = st.sampled_from(["", "=", "+", "-", "@", "\t", "\r", "'", "''", "\r\n", " ="])
#: Any text (no half surrogate pairs: no UTF-8 file holds one), often formula-like.
TEXTS = st.builds(lambda a, b: a + b, STARTS, st.text(max_size=12))
#: An id: not empty (a schedule's move and crane are filled).
IDS = TEXTS.filter(bool)


@pytest.fixture(scope="module")
def plan() -> yardopt.Result:
    instance = with_cranes(yardopt.read_instance(INSTANCES / "ten_moves.yaml"), 2)
    return yardopt.solve(instance, "nearest")


def _renamed(plan, moves, cranes, containers, fields):
    """The plan's frames with these ids (and move fields as extra columns)."""
    old_moves = list(plan.schedule["move"])
    move_of = dict(zip(old_moves, moves, strict=True))
    crane_of = dict(zip(sorted(set(plan.schedule["crane"])), cranes, strict=True))
    schedule = plan.schedule.assign(
        move=plan.schedule["move"].map(move_of),
        crane=plan.schedule["crane"].map(crane_of),
        container=containers,
    )
    for k, (name, value) in enumerate(fields):
        schedule[name] = [value if (row + k) % 2 else "" for row in range(len(schedule))]
    paths = plan.trajectories.assign(
        crane=plan.trajectories["crane"].map(crane_of),
        move=plan.trajectories["move"].map(lambda m: move_of.get(m, "")),
    )
    return schedule, paths


#: A move's own fields: a name that is not a schedule column's, and its text.
FIELDS = st.lists(
    st.tuples(TEXTS.filter(lambda n: n not in SCHEDULE_COLUMNS and not n.startswith("meta_")),
              TEXTS),
    max_size=3,
    unique_by=lambda f: f[0],
)  # fmt: skip


@given(
    moves=st.lists(IDS, min_size=10, max_size=10, unique=True),
    cranes=st.lists(IDS, min_size=2, max_size=2, unique=True),
    containers=st.lists(TEXTS, min_size=10, max_size=10),
    fields=FIELDS,
)
def test_any_ids_go_through_the_plan_files_and_back(plan, moves, cranes, containers, fields):
    schedule, paths = _renamed(plan, moves, cranes, containers, fields)
    with TemporaryDirectory() as folder:
        path = Path(folder) / "plan.csv"
        write_pair(path, schedule, paths)
        back = read_plan(path)
        raw = pd.read_csv(path, dtype=str, keep_default_na=False)
    assert back.trajectories is not None
    assert list(back.schedule["move"]) == list(schedule["move"])
    assert list(back.schedule["crane"]) == list(schedule["crane"])
    assert list(back.schedule["container"].fillna("")) == list(schedule["container"])
    for name, _ in fields:  # a field named plan_id is kept beside the file's own
        read = back.schedule[name if name != PLAN_ID else f"meta_{PLAN_ID}"]
        assert list(read.fillna("")) == list(schedule[name])
    assert list(back.trajectories["crane"]) == list(paths["crane"])
    assert list(back.trajectories["move"]) == list(paths["move"])
    pd.testing.assert_series_equal(back.schedule["pick_x"], schedule["pick_x"])
    # no text cell a spreadsheet would run: each begins harmlessly (or is a plain number)
    for column in ("move", "crane", "container"):
        for cell in raw[column]:
            assert not cell.startswith(("=", "+", "-", "@", "\t", "\r")) or cell == neutralise(cell)


@given(st.text())
def test_any_text_is_neutralised_and_restored(text):
    written = neutralise(text)
    assert restore(written) == text
    assert not written.startswith(("=", "@", "\t", "\r"))
    frame = pd.DataFrame({"a": [text], "n": [-1.5]})
    back = restored_frame(pd.read_csv(io.StringIO(csv_text(frame)), dtype={"a": str},
                                      keep_default_na=False))  # fmt: skip
    assert back["a"].tolist() == [text] and back["n"].tolist() == [-1.5]


@given(
    cranes=st.lists(st.text(min_size=1), min_size=2, max_size=2, unique=True),
    containers=st.lists(st.text(), min_size=10, max_size=10),
    fields=st.lists(
        st.tuples(st.text(min_size=1), st.text()), max_size=2, unique_by=lambda f: f[0]
    ),
)
def test_any_texts_make_a_workbook_of_text_cells(plan, cranes, containers, fields):
    moves = list(plan.schedule["move"])
    fields = [(n, v) for n, v in fields if n not in plan.schedule.columns]
    schedule, _ = _renamed(plan, moves, cranes, containers, fields)
    with TemporaryDirectory() as folder:
        out = Path(folder) / "plan.xlsx"
        out.write_bytes(workbook_bytes(dataclasses.replace(plan, schedule=schedule)))
        book = openpyxl.load_workbook(out)
    cells = [c for sheet in book for row in sheet.iter_rows() for c in row]
    assert not [c.coordinate for c in cells if c.data_type == "f"]
    assert book.sheetnames[0] == "schedule" and book.sheetnames[-1] == "KPIs"
    assert len(book.sheetnames) == 4 and len({n.lower() for n in book.sheetnames}) == 4
    sheet = book["schedule"]
    header = [c.value for c in sheet[1]]
    column = header.index("container") + 1
    shown = [sheet.cell(row=r, column=column).value or "" for r in range(2, 12)]
    assert shown == [workbook_text(c) for c in containers]


@given(st.lists(st.text(), min_size=1, max_size=6))
def test_sheet_names_are_ones_excel_takes(names):
    made = sheet_names(names, {"schedule", "KPIs"})
    assert len({n.lower() for n in made} | {"schedule", "kpis"}) == len(made) + 2
    for name in made:
        assert 0 < len(name) <= SHEET_NAME_LIMIT and name.lower() != "history"
        assert not set(name) & set("[]:*?/\\") and not name.startswith("'")
        assert not name.endswith("'") and all(ord(c) >= 32 for c in name)


# ---------------------------------------------------------------- mutated files


def _plan_texts(plan) -> tuple[str, str]:
    with TemporaryDirectory() as folder:
        path = Path(folder) / "plan.csv"
        write_pair(path, plan.schedule, plan.trajectories)
        return path.read_text(), trajectory_path(path).read_text()


#: What a damaged file might hold where a cell was.
DAMAGE = st.sampled_from(
    ["", '"', ",", "\n", "abc", "NaN", "inf", "-", "'", "1e999", "\x00", "\r", "=1", "  ", '"a""']
)


@st.composite
def mutated(draw, text: str) -> str:
    """``text`` with a few characters replaced, cut, or a damaged cell put in."""
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["cell", "cut", "chars", "line"]))
        at = draw(st.integers(0, max(len(text) - 1, 0)))
        if kind == "cell":
            end = text.find(",", at)
            text = text[:at] + draw(DAMAGE) + (text[end:] if end >= 0 else "")
        elif kind == "cut":
            text = text[:at]
        elif kind == "chars":
            text = text[:at] + draw(st.text(string.printable + "\x00é", max_size=4)) + text[at:]
        else:
            lines = text.split("\n")
            del lines[draw(st.integers(0, len(lines) - 1))]
            text = "\n".join(lines)
    return text


@given(data=st.data(), which=st.sampled_from(["schedule", "trajectories", "both"]))
def test_mutated_plan_files_are_one_line_or_typed_frames(plan, data, which):
    schedule, paths = _plan_texts(plan)
    if which in ("schedule", "both"):
        schedule = data.draw(mutated(schedule))
    if which in ("trajectories", "both"):
        paths = data.draw(mutated(paths))
    with TemporaryDirectory() as folder:
        path = Path(folder) / "plan.csv"
        path.write_bytes(schedule.encode("utf-8"))
        trajectory_path(path).write_bytes(paths.encode("utf-8"))
        for read in (read_plan, lambda p: read_pair(p)):
            try:
                got = read(path)
            except YardoptError as err:
                assert "\n" not in str(err) and str(err).startswith(folder)
                continue
            frames = (got.schedule, got.trajectories) if hasattr(got, "schedule") else got
            _typed(*frames)


def _typed(schedule: pd.DataFrame, trajectories: pd.DataFrame | None) -> None:
    """A frame as the readers promise: numbers in number columns, text in the others."""
    for column in schedule.columns:
        values = schedule[column]
        if column in NUMBER_COLUMNS:
            assert pd.api.types.is_numeric_dtype(values), column
        else:
            assert all(isinstance(v, str) or pd.isna(v) for v in values), column
    assert all(isinstance(v, str) for v in schedule.get("move", []))
    if trajectories is not None:
        for column in ("t", "x"):
            assert pd.api.types.is_numeric_dtype(trajectories[column])
            assert trajectories[column].notna().all()
        assert all(isinstance(v, str) for v in trajectories["crane"])
