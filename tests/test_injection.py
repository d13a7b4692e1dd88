"""Formula injection (issue #23): texts from an instance or a TOS export that begin like
a spreadsheet formula are inert in every file yardopt writes, and yardopt reads its own
files back to the same texts.

CSV: an apostrophe before a text beginning with = + - @, a tab or a carriage return
(OWASP), taken off on reading; numbers stay numbers. Workbook: every text a text cell.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
from pathlib import Path

import openpyxl
import pandas as pd
import pytest

import yardopt
from cli import main
from yardopt.bench import RunSpec, run_sweep
from yardopt.commands.common import write_csv
from yardopt.day.sweep import RunFile
from yardopt.generate import with_cranes
from yardopt.io import instance_to_dict
from yardopt.io.cells import csv_text, neutralise, restore, restored_frame
from yardopt.io.excel import workbook_bytes
from yardopt.io.schedule import read_plan, trajectory_path, write_pair

from .conftest import DATA, INSTANCES

#: What the issue found written as live formulas (a container holds no space).
HOSTILE = ['=HYPERLINK("http://x","y")', "=cmd|'calc'!A0", "@SUM(1)", "+1+1", "-2+3"]


@pytest.mark.parametrize(
    ("text", "written"),
    [
        ('=HYPERLINK("http://x","y")', '\'=HYPERLINK("http://x","y")'),
        ("=cmd|' /C calc'!A0", "'=cmd|' /C calc'!A0"),
        ("@SUM(1)", "'@SUM(1)"),
        ("+A1", "'+A1"),
        ("-A1", "'-A1"),
        ("-2+3", "'-2+3"),
        ("\t=1", "'\t=1"),
        ("\r=1", "'\r=1"),
        ("'quoted", "''quoted"),  # the escape itself doubled: reading gives it back
        ("''", "'''"),
        ("-12.5", "-12.5"),  # a plain number: a spreadsheet reads a number, no formula
        ("+5", "+5"),
        ("-1e3", "-1e3"),
        ("-inf", "'-inf"),
        ("RMG1", "RMG1"),
        ("a=b", "a=b"),
        ("", ""),
    ],
)
def test_a_text_beginning_like_a_formula_gets_an_apostrophe(text, written):
    assert neutralise(text) == written
    assert restore(written) == text


def _hostile_day(tmp_path: Path, cranes: int = 2) -> Path:
    """ten_moves with containers, trucks, move fields (and a field's name) that begin
    like formulas, and one crane named so too."""
    data = instance_to_dict(yardopt.read_instance(INSTANCES / "ten_moves.yaml"))
    for k, move in enumerate(data["moves"]):
        move["container"] = f"{HOSTILE[k % len(HOSTILE)]}{k}"
        if move.get("truck"):
            move["truck"] = f"-TRK{k}"
        move["metadata"] = {"CUSTOMER": "=cmd|' /C calc'!A0", "=NOTE": "@x", "'q": "'"}
    path = tmp_path / "hostile.json"
    path.write_text(json.dumps(data))
    if cranes > 1:
        instance = with_cranes(yardopt.read_instance(path), cranes)
        yardopt.write_instance(instance, path)
    return path


def _formula_cells(path: Path) -> list[str]:
    book = openpyxl.load_workbook(path)
    return [
        f"{sheet.title}!{cell.coordinate}"
        for sheet in book
        for row in sheet.iter_rows()
        for cell in row
        if cell.data_type == "f"
    ]


def test_the_workbook_holds_texts_never_formulas(tmp_path, capsys):
    day = _hostile_day(tmp_path)
    out = tmp_path / "plan.xlsx"
    assert main(["solve", str(day), "--out", str(out), "-q"]) == 0
    assert _formula_cells(out) == []
    schedule = pd.read_excel(out, sheet_name="schedule")
    instance = yardopt.read_instance(day)
    assert set(schedule["container"]) == {m.container for m in instance.moves}
    assert "=NOTE" in schedule.columns and set(schedule["=NOTE"]) == {"@x"}


def test_the_plan_csv_is_inert_and_reads_back_the_same(tmp_path, capsys):
    day = _hostile_day(tmp_path)
    out = tmp_path / "plan.csv"
    assert main(["solve", str(day), "--out", str(out), "-q"]) == 0
    raw = pd.read_csv(out, dtype=str, keep_default_na=False)  # as a spreadsheet sees it
    for column in ["container", "truck", "CUSTOMER", "'=NOTE"]:
        assert not raw[column].str.match(r"[=+\-@\t\r]").any(), column
    assert "''q" in raw.columns  # the name beginning with the escape: doubled
    assert raw["pick_x"].str.match(r"^-?\d").all()  # numbers as numbers, no apostrophe
    plan = read_plan(out)
    instance = yardopt.read_instance(day)
    containers = dict(zip(plan.schedule["move"], plan.schedule["container"], strict=True))
    assert containers == {m.id: m.container for m in instance.moves}
    assert set(plan.schedule["=NOTE"]) == {"@x"} and set(plan.schedule["'q"]) == {"'"}
    assert main(["validate", str(day), "--schedule", str(out)]) == 0
    assert "valid schedule" in capsys.readouterr().out


def test_negative_numbers_stay_numbers(tmp_path, two_cranes):
    schedule = two_cranes.schedule.assign(pick_x=-12.5, container="-12")
    path = tmp_path / "plan.csv"
    write_pair(path, schedule, two_cranes.trajectories)
    row = path.read_text().splitlines()[1].split(",")
    header = path.read_text().splitlines()[0].split(",")
    assert row[header.index("pick_x")] == "-12.5" and row[header.index("container")] == "-12"
    plan = read_plan(path)
    assert (plan.schedule["pick_x"] == -12.5).all()
    assert pd.api.types.is_float_dtype(plan.schedule["pick_x"])
    assert (plan.schedule["container"] == "-12").all()


@pytest.fixture(scope="module")
def two_cranes():
    instance = with_cranes(yardopt.read_instance(INSTANCES / "ten_moves.yaml"), 2)
    return yardopt.solve(instance, "nearest")


def test_a_crane_named_like_a_formula_in_every_file(tmp_path, two_cranes):
    names = {"RMG1": "=cmd|' /C calc'!A0", "RMG2": "@SUM(1)"}
    schedule = two_cranes.schedule.assign(crane=two_cranes.schedule["crane"].map(names))
    paths = two_cranes.trajectories.assign(crane=two_cranes.trajectories["crane"].map(names))
    write_pair(tmp_path / "plan.csv", schedule, paths)
    plan = read_plan(tmp_path / "plan.csv")
    assert set(plan.schedule["crane"]) == set(names.values())
    assert plan.trajectories is not None and set(plan.trajectories["crane"]) == set(names.values())
    assert trajectory_path(tmp_path / "plan.csv").read_text().count("\n'=cmd") > 0
    renamed = dataclasses.replace(two_cranes, schedule=schedule)
    out = tmp_path / "plan.xlsx"
    out.write_bytes(workbook_bytes(renamed))
    assert _formula_cells(out) == []
    # a sheet name may not hold ' first or : * ? / \ [ ]
    assert openpyxl.load_workbook(out).sheetnames == [
        "schedule",
        "=cmd|' _C calc'!A0",
        "@SUM(1)",
        "KPIs",
    ]


def test_a_carriage_return_in_a_cell_is_quoted_and_read_back(tmp_path, two_cranes):
    schedule = two_cranes.schedule.assign(container="\rA\r\nB")
    path = tmp_path / "plan.csv"
    write_pair(path, schedule, two_cranes.trajectories)
    assert b'"\'\rA\r\nB"' in path.read_bytes() and path.read_bytes().count(b"\r\n") > 10
    assert (read_plan(path).schedule["container"] == "\rA\r\nB").all()


def test_commands_tables_go_out_inert(tmp_path):
    """simulate's runs and trains tables (and motion's replay) are written by
    yardopt.commands.common.write_csv."""
    frame = pd.DataFrame({"policy": ["=HYPERLINK(1)", "fcfs"], "lateness": [-1.5, 2.0]})
    write_csv(tmp_path / "runs.csv", frame)
    text = (tmp_path / "runs.csv").read_text()
    assert text == "policy,lateness\n'=HYPERLINK(1),-1.5\nfcfs,2.0\n"
    back = restored_frame(pd.read_csv(io.StringIO(text)))
    pd.testing.assert_frame_equal(back, frame, check_dtype=False)


def test_a_bench_table_is_inert_and_resumes(tmp_path):
    name = tmp_path / "=SUM(1)+@x.atsp"
    name.write_text((DATA / "tsplib" / "tiny.atsp").read_text())
    out = tmp_path / "runs.csv"
    spec = RunSpec(str(name), "nearest", 0, time_limit=5.0)
    first = run_sweep([spec], out=out)
    raw = pd.read_csv(out, dtype=str, keep_default_na=False)
    assert raw["instance"].tolist() == ["'=SUM(1)+@x"]
    again = run_sweep([spec], out=out)  # resumed: the run is found, not run again
    assert len(again) == 1 and again["instance"].tolist() == ["=SUM(1)+@x"]
    assert again["wall"].tolist() == pytest.approx(first["wall"].tolist())


def test_texts_a_workbook_cannot_hold_are_escaped(tmp_path, two_cranes):
    schedule = two_cranes.schedule.assign(container="a\x00b\x1b", note="x" * 40_000)
    out = tmp_path / "plan.xlsx"
    out.write_bytes(workbook_bytes(dataclasses.replace(two_cranes, schedule=schedule)))
    sheet = pd.read_excel(out, sheet_name="schedule")
    assert set(sheet["container"]) == {"a\\x00b\\x1b"}
    assert sheet["note"].str.len().max() == 32_767


def test_csv_text_keeps_a_table_as_it_was(tmp_path):
    frame = pd.DataFrame({"": ["-x", "'y"], "@n": [1, -2], "t": ["\t", None]})
    text = csv_text(frame)
    assert text.splitlines()[0] == "','@n,t"
    back = restored_frame(pd.read_csv(io.StringIO(text), keep_default_na=False))
    assert list(back.columns) == ["", "@n", "t"]
    assert back[""].tolist() == ["-x", "'y"] and back["@n"].tolist() == [1, -2]


def test_simulates_runs_file_is_inert_and_resumes_the_same_texts(tmp_path):
    # the instance's name goes into the options column: the user's text
    runs = RunFile(tmp_path / "runs.csv", ["policy", "seed", "options", "complete"])
    runs.read()
    row = {"policy": "static", "seed": 0, "options": "=HYPERLINK(\"http://x\",\"y\")",
           "complete": True}  # fmt: skip
    runs.append(row)
    line = (tmp_path / "runs.csv").read_text().splitlines()[1]
    assert next(csv.reader([line]))[2].startswith("'=")
    again = runs.read()
    assert again.loc[0, "options"] == row["options"] and again.loc[0, "seed"] == 0
