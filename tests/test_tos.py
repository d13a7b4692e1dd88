"""yardopt import: a terminal operating system's CSV export through a mapping file."""

from __future__ import annotations

import csv
import random
from pathlib import Path

import pytest
import yaml

import yardopt
from cli import main
from yardopt.errors import ModelError
from yardopt.io.tos import import_instance, parse_mapping, read_mapping

TOS = Path(__file__).parents[1] / "instances" / "tos"
EXPORT, MAPPING, TERMINAL = TOS / "export.csv", TOS / "mapping.yaml", TOS / "terminal.yaml"


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle, delimiter=";"))


def _write(path: Path, rows: list[dict[str, str]], delimiter: str = ";") -> Path:
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]), delimiter=delimiter)
        writer.writeheader()
        writer.writerows(rows)
    return path


def test_shipped_export_imports_with_clock_times_and_metadata():
    instance = import_instance(EXPORT, MAPPING, TERMINAL)
    rows = _rows(EXPORT)
    assert instance.n_moves == len(rows) and instance.start is not None
    by_id = {m.id: m for m in instance.moves}
    for row in rows:
        move = by_id[row["WORK_ORDER"]]
        assert move.container == row["CNTR_NO"]
        assert move.weight == pytest.approx(int(row["GROSS_KG"]) / 1000)
        meta = dict(move.metadata)
        assert meta["CUSTOMER"] == row["CUSTOMER"] and meta["TRAIN_NO"] == row["TRAIN_NO"]
        assert "GROSS_KG" not in meta  # mapped columns are fields, not metadata
        if row["FROM_POS"].startswith("B1-"):
            _, bay, row_, tier = row["FROM_POS"].split("-")
            assert (move.origin.bay, move.origin.row, move.origin.tier) == (
                int(bay), int(row_), int(tier))  # fmt: skip
        if row["TRUCK_ETA"]:
            day, clock_time = row["TRUCK_ETA"].split(" ")
            h, m, s = map(int, clock_time.split(":"))
            assert day == "04.05.2026"
            assert move.release == pytest.approx(3600 * (h - 6) + 60 * m + s)


def test_relabelled_columns_shuffled_rows_and_another_delimiter_give_the_same_moves(tmp_path):
    rows = _rows(EXPORT)
    random.Random(3).shuffle(rows)
    renamed = [{f"X_{k}": v for k, v in r.items()} for r in rows]
    export = _write(tmp_path / "other.csv", renamed, delimiter=",")
    data = yaml.safe_load(MAPPING.read_text())
    data["columns"] = {k: f"X_{v}" for k, v in data["columns"].items()}
    data["keep"] = [f"X_{k}" for k in data["keep"]]
    del data["delimiter"]  # guessed from the header
    moved = import_instance(export, parse_mapping(data), TERMINAL)
    original = {m.id: m for m in import_instance(EXPORT, MAPPING, TERMINAL).moves}
    for move in moved.moves:
        twin = original[move.id]
        assert (move.origin, move.destination, move.release, move.weight, move.truck) == (
            twin.origin, twin.destination, twin.release, twin.weight, twin.truck)  # fmt: skip
        assert [v for _, v in move.metadata] == [v for _, v in twin.metadata]


def test_imported_day_solves_and_its_fields_come_back_in_the_schedule(tmp_path, capsys):
    day, plan = tmp_path / "day.yaml", tmp_path / "plan.csv"
    args = ["import", str(EXPORT), "--mapping", str(MAPPING), "--terminal", str(TERMINAL)]
    assert main([*args, "--out", str(day), "--csv"]) == 0
    assert "208 moves" in capsys.readouterr().out
    assert (tmp_path / "day.moves.csv").is_file()
    assert main(["solve", str(day), "--out", str(plan), "-q"]) == 0
    assert main(["validate", str(day), "--schedule", str(plan), "-q"]) == 0
    import pandas as pd

    schedule = pd.read_csv(plan, keep_default_na=False)
    rows = {r["WORK_ORDER"]: r for r in _rows(EXPORT)}
    for row in schedule.itertuples():
        assert row.CUSTOMER == rows[row.move]["CUSTOMER"]


def test_written_day_reads_back_equal(tmp_path):
    instance = import_instance(EXPORT, MAPPING, TERMINAL)
    for csv_moves in (False, True):
        out = tmp_path / f"day_{csv_moves}.yaml"
        yardopt.write_instance(instance, out, moves_csv=csv_moves)
        again = yardopt.read_instance(out)
        assert again.moves == instance.moves and again.start == instance.start


@pytest.mark.parametrize(
    ("change", "field", "says"),
    [
        ({"columns": None}, "columns", "is required"),
        ({"columns": {"id": "A"}}, "columns.container", "is required"),
        ({"columns": {"colour": "A"}}, "columns.colour", "not a move field"),
        ({"places": [{"match": "(", "place": "x"}]}, "places[0].match", "regular expression"),
        ({"places": [{"match": "(?P<a>.)", "place": "{b}"}]}, "places[0].place", "{b}"),
        ({"weight_unit": "stone"}, "weight_unit", "must be one of"),
        ({"delimiter": ";;"}, "delimiter", "one character"),
        ({"keep": "ALL"}, "keep", "list of column names"),
        ({"colour": 1}, "colour", "unknown field"),
    ],
)
def test_invalid_mappings(change, field, says):
    data = yaml.safe_load(MAPPING.read_text())
    for key, value in change.items():
        if value is None:
            data.pop(key)
        else:
            data[key] = value
    with pytest.raises(ModelError) as err:
        parse_mapping(data, "m.yaml")
    text = str(err.value)
    assert text.startswith(f"m.yaml: {field}") and says in text and "\n" not in text


@pytest.mark.parametrize(
    ("edit", "where", "says"),
    [
        (lambda r: r[3].update(FROM_POS="Q9-1"), "row 5.FROM_POS", "no rule of the mapping"),
        (lambda r: r[6].update(TRUCK_ETA="tomorrow"), "row 8.TRUCK_ETA", "time_format"),
        (lambda r: r[2].update(GROSS_KG="heavy"), "row 4.GROSS_KG", "must be a number"),
        (lambda r: r[2].update(CNTR_NO=""), "row 4.CNTR_NO", "is required"),
        (lambda r: r[9].update(CNTR_NO=r[1]["CNTR_NO"]), "row 11.CNTR_NO", "already moved"),
        (lambda r: r[0].update(LENGTH_FT="30"), "row 2.LENGTH_FT", "must be one of"),
    ],
)
def test_bad_rows_name_the_row_and_column(tmp_path, edit, where, says):
    rows = _rows(EXPORT)
    edit(rows)
    export = _write(tmp_path / "export.csv", rows)
    with pytest.raises(ModelError) as err:
        import_instance(export, MAPPING, TERMINAL)
    text = str(err.value)
    assert text.startswith(f"{export}: {where}") and says in text, text


def test_missing_column_names_the_mapping(tmp_path):
    rows = [{k: v for k, v in r.items() if k != "CUTOFF"} for r in _rows(EXPORT)]
    export = _write(tmp_path / "export.csv", rows)
    with pytest.raises(ModelError, match=r"mapping\.yaml: columns\.due: column 'CUTOFF' is not in"):
        import_instance(export, MAPPING, TERMINAL)


def test_cli_bad_import_is_one_line_exit_2(tmp_path, capsys):
    export = tmp_path / "cut.csv"
    export.write_text(EXPORT.read_text().splitlines()[0] + "\nWO1;ABCU1\n")
    args = ["import", str(export), "--mapping", str(MAPPING), "--terminal", str(TERMINAL)]
    assert main([*args, "--out", str(tmp_path / "d.yaml")]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "row 2" in err and "cells" in err
    assert main([*args, "--out", str(tmp_path / "d.txt")]) == 2
    assert not (tmp_path / "d.yaml").exists()


def test_read_mapping_rejects_duplicate_keys(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text("columns: {id: A, container: B, from: C, to: D}\ncolumns: {}\n")
    with pytest.raises(ModelError, match=r"m\.yaml"):
        read_mapping(path)


def test_rows_keep_their_numbers_in_the_file_past_blank_lines(tmp_path):
    lines = EXPORT.read_text().splitlines()
    lines.insert(2, "")  # a blank line after the first work order: row 3 of the file
    bad = lines[5].split(";")
    bad[1] = lines[1].split(";")[1]  # row 6 takes row 2's container
    lines[5] = ";".join(bad)
    export = tmp_path / "export.csv"
    export.write_text("\n".join(lines) + "\n")
    with pytest.raises(ModelError, match=r"row 6\.CNTR_NO: container"):
        import_instance(export, MAPPING, TERMINAL)
    lines[5] = ";".join([*bad[:5], "Q9-1", *bad[6:]])
    export.write_text("\n".join(lines) + "\n")
    with pytest.raises(ModelError, match=r"row 6\.FROM_POS: .*no rule of the mapping"):
        import_instance(export, MAPPING, TERMINAL)
