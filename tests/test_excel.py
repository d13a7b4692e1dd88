"""--out plan.xlsx: a real workbook with the schedule, work orders and KPIs."""

from __future__ import annotations

import json
from pathlib import Path

import openpyxl
import pandas as pd
import pytest

import yardopt
from cli import main
from yardopt.io import instance_to_dict
from yardopt.io.excel import sheet_name, sheet_names, workbook_bytes
from yardopt.tables import work_orders

DATA = Path(__file__).parent / "data"


def test_workbook_sheets_match_the_result(tmp_path):
    instance = yardopt.read_instance(DATA / "clock_day.yaml")
    result = yardopt.solve(instance, "nearest")
    out = tmp_path / "plan.xlsx"
    out.write_bytes(workbook_bytes(result, instance))
    book = openpyxl.load_workbook(out)
    assert book.sheetnames == ["schedule", "RMG1", "KPIs"]
    schedule = pd.read_excel(out, sheet_name="schedule")
    assert list(schedule["move"]) == list(result.schedule["move"])
    assert schedule["end"].tolist() == pytest.approx(result.schedule["end"].tolist())
    # clock times as Excel date-times on the terminal's wall clock
    first = result.schedule["pick_clock"].iloc[0]
    assert schedule["pick_clock"].iloc[0] == first.tz_localize(None)
    kpis = pd.read_excel(out, sheet_name="KPIs").set_index("kpi")["value"]
    assert kpis["moves"] == 3 and kpis["makespan"] == pytest.approx(result.kpis["makespan"])
    order = pd.read_excel(out, sheet_name="RMG1")
    assert list(order["move"]) == result.sequences["RMG1"]


def test_work_order_sheets_hold_whole_seconds(late_day, tmp_path):
    plan = yardopt.solve(late_day, "nearest")
    out = tmp_path / "late.xlsx"
    out.write_bytes(workbook_bytes(plan, late_day))
    numbers = work_orders(plan, late_day)
    for crane, table in numbers.items():
        sheet = pd.read_excel(out, sheet_name=crane, keep_default_na=False, na_values=[""])
        assert list(sheet["move"]) == list(table["move"])
        waits = table["truck wait (s)"].round()
        assert sheet["truck wait (s)"].isna().tolist() == waits.isna().tolist()
        assert sheet["truck wait (s)"].dropna().tolist() == waits.dropna().tolist()
        late = table["late (s)"].where(table["late (s)"] > 0.5)  # on time: blank
        assert sheet["late (s)"].isna().tolist() == late.isna().tolist()
        assert sheet["late (s)"].dropna().tolist() == late.dropna().round().tolist()
    assert sum(sheet_late > 0 for t in numbers.values() for sheet_late in t["late (s)"]) > 0


def test_sheet_names_follow_excel_rules():
    names = sheet_names(["RMG/1", "rmg/1", "x" * 40, "KPIs"], {"schedule", "KPIs"})
    assert names[0] == "RMG_1" and names[1] == "rmg_1 (2)"
    assert len(names[2]) == 31 and names[3] == "KPIs (2)"
    assert len({n.lower() for n in names} | {"schedule", "kpis"}) == 6


def test_cli_writes_xlsx(tmp_path, capsys):
    out = tmp_path / "plan.xlsx"
    assert main(["solve", str(DATA / "clock_day.yaml"), "--out", str(out), "-q"]) == 0
    assert openpyxl.load_workbook(out).sheetnames == ["schedule", "RMG1", "KPIs"]


def test_cli_refuses_unknown_output_type(tmp_path, capsys):
    assert main(["solve", str(DATA / "small.yaml"), "--out", str(tmp_path / "x.xls")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "unknown file type '.xls'" in err


@pytest.mark.parametrize(
    ("name", "sheet"),
    [
        ("History", "History_"),  # Excel keeps History for itself, in any case
        ("hIsToRy", "hIsToRy_"),
        ("'RMG1'", "RMG1"),  # no apostrophe first or last
        ("'''", "crane"),
        ("a'b", "a'b"),
        ("R[1]:*?/\\", "R_1______"),
        ("RMG\x001", "RMG_1"),
        ("x" * 30 + "'y", "x" * 30),  # cut to 31, then the apostrophe taken off
        ("", "crane"),
    ],
)
def test_a_sheet_name_excel_takes(name, sheet):
    assert sheet_name(name) == sheet


def test_sheet_names_stay_unique_after_cleaning():
    names = sheet_names(["'A'", "A", "a", "History", "history_"], {"schedule", "KPIs"})
    assert names == ["A", "A (2)", "a (3)", "History_", "history_ (2)"]


def test_a_nul_in_a_move_field_does_not_fail_the_workbook(tmp_path, capsys):
    """Import keeps such a field; the workbook writes it as its escape, after the
    solve as before it: never an internal error."""
    data = instance_to_dict(yardopt.read_instance(DATA / "clock_day.yaml"))
    data["moves"][0]["metadata"] = {"NOTE": "a\x00b", "History": "x"}
    day = tmp_path / "nul.json"
    day.write_text(json.dumps(data))
    out = tmp_path / "plan.xlsx"
    assert main(["solve", str(day), "--cranes", "1", "--out", str(out), "-q"]) == 0
    sheet = pd.read_excel(out, sheet_name="schedule")
    assert sheet["NOTE"].iloc[list(sheet["move"]).index(data["moves"][0]["id"])] == "a\\x00b"
