"""yardopt import against hostile mappings and exports: templates are data, patterns
match in linear time, numbers read in the mapping's marks, no two kept fields meet in
one schedule column, every cell read is one line of text, and each refusal is one line
naming the mapping's field or the export's row and column."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import pytest
import yaml

from cli import main
from yardopt.errors import ModelError
from yardopt.io.tos import import_instance, parse_mapping
from yardopt.io.tos_mapping import read_number

TOS = Path(__file__).parents[1] / "instances" / "tos"
EXPORT, MAPPING, TERMINAL = TOS / "export.csv", TOS / "mapping.yaml", TOS / "terminal.yaml"
LINES = EXPORT.read_text().splitlines()[:6]  # the header and five work orders
HEADER = LINES[0].split(";")


def _mapping(**change: Any) -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(MAPPING.read_text())
    data.update(change)
    return data


def _export(tmp_path: Path, cells: dict[tuple[int, str], str] | None = None,
            header: list[str] | None = None, raw: str | None = None) -> Path:  # fmt: skip
    """The first five work orders with ``cells`` ((row of the file, column) -> text)
    replaced, written as they are (no quoting unless the text quotes itself)."""
    rows = [line.split(";") for line in LINES]
    if header is not None:
        rows[0] = header
    for (number, column), text in (cells or {}).items():
        rows[number - 1][HEADER.index(column)] = text
    path = tmp_path / "export.csv"
    path.write_text(raw if raw is not None else "\n".join(";".join(r) for r in rows) + "\n")
    return path


def _refused(export: Path, mapping: dict[str, Any]) -> str:
    with pytest.raises(ModelError) as err:
        import_instance(export, parse_mapping(mapping, "m.yaml"), TERMINAL)
    text = str(err.value)
    assert "\n" not in text and len(text) < 400, text
    return text


# ------------------------------------------------------------------ place templates


@pytest.mark.parametrize(
    ("template", "says"),
    [
        ("block {block.__class__} bay {bay}", "{block.__class__} is not a plain {name}"),
        ("block {block:>2000000000}", "{block:>2000000000} is not a plain"),
        ("block {} bay {bay}", "{} is not a plain"),
        ("block {zz[0]}", "{zz[0]} is not a plain"),
        ("block {block[0]}", "{block[0]} is not a plain"),
        ("block {", "not a place template"),
        ("block }", "not a place template"),
        ("block {block!z}", "{block!z} is not a plain"),
        ("block {block!r}", "{block!r} is not a plain"),
        ("block {block:d}", "{block:d} is not a plain"),
        ("block {block:{bay}}", "is not a plain"),
        ("block {0}", "{0} is not a plain"),
        ("block {lane}", "uses {lane}, which match does not name"),
        (None, "must be a text"),
        (7, "must be a text"),
        ("", "must be a text"),
        ("x" * 1001, "at most 1,000"),
    ],
)
def test_place_templates_are_plain_fields_of_named_groups(template, says):
    data = _mapping()
    data["places"][0]["place"] = template
    started = time.perf_counter()
    with pytest.raises(ModelError) as err:
        parse_mapping(data, "m.yaml")
    assert time.perf_counter() - started < 1
    text = str(err.value)
    assert text.startswith("m.yaml: places[0].place: ") and says in text and "\n" not in text


def test_braces_are_written_doubled_and_fields_are_only_substituted(tmp_path):
    data = _mapping()
    data["places"][0]["place"] = "block {block} bay {bay} row {row} tier {tier}{{}}"
    mapping = parse_mapping(data)
    assert mapping.places[0].apply("B1-03-02-1") == "block B1 bay 3 row 2 tier 1{}"
    data["places"][0]["place"] = "block {block} bay {bay} row {row} tier {tier}"
    rule = parse_mapping(data).places[0]
    # a digits-only group loses its zeros as text: no int(), whatever its length
    assert rule.apply("B1-" + "0" * 3000 + "7-02-1") == "block B1 bay 7 row 2 tier 1"
    assert rule.apply("B1-000-02-1") == "block B1 bay 0 row 2 tier 1"


@pytest.mark.parametrize("field", ["match", "place"])
@pytest.mark.parametrize("value", [None, 5, [], ""])
def test_a_rule_is_two_texts(field, value):
    data = _mapping()
    data["places"][0][field] = value
    with pytest.raises(ModelError, match=rf"^m\.yaml: places\[0\]\.{field}: must be a text"):
        parse_mapping(data, "m.yaml")


# ------------------------------------------------------------------ place patterns


@pytest.mark.parametrize(
    ("pattern", "says"),
    [
        (r"^(?P<block>B\d+)-(?P=block)$", "RE2 syntax"),  # a backreference
        (r"^(?P<block>B\d+)(?=-)", "RE2 syntax"),  # look-ahead
        (r"^(?<!x)(?P<block>B\d+)", "RE2 syntax"),  # look-behind
        (r"(", "not a regular expression"),
        (r"a{1001}", "not a regular expression"),
        (r"(?P<block>B)(?P<block>C)", "names the group 'block' twice"),
        ("(a|b)" * 300, "at most 1,000"),
    ],
)
def test_patterns_are_matched_by_re2_or_refused(pattern, says, capfd):
    data = _mapping()
    data["places"][0]["match"] = pattern
    with pytest.raises(ModelError) as err:
        parse_mapping(data, "m.yaml")
    text = str(err.value)
    assert text.startswith("m.yaml: places[0].match: ") and says in text and "\n" not in text
    assert capfd.readouterr().err == ""  # RE2 logs nothing of its own


@pytest.mark.parametrize(
    "pattern", [r"^(a+)+$", r"^(a|a)*$", r"^(a|aa)+$", r"^(\w+\s?)*$", r"^((a*)*b)$"]
)
def test_a_catastrophic_pattern_matches_in_linear_time(tmp_path, pattern):
    data = _mapping()
    data["places"].insert(0, {"match": pattern, "place": "block B1 bay 1 row 1 tier 1"})
    export = _export(tmp_path, {(2, "FROM_POS"): "a" * 35 + "!", (3, "TO_POS"): "a" * 199 + "!"})
    started = time.perf_counter()
    text = _refused(export, data)
    assert time.perf_counter() - started < 2
    assert "row 2.FROM_POS" in text and "no rule of the mapping's places" in text


def test_a_matching_catastrophic_pattern_still_reads(tmp_path):
    data = _mapping()
    data["places"].insert(0, {"match": r"^(a+)+$", "place": "block B1 bay 24 row 2 tier 1"})
    export = _export(tmp_path, {(2, "TO_POS"): "a" * 190})
    day = import_instance(export, parse_mapping(data), TERMINAL)
    assert (day.moves[0].destination.bay, day.moves[0].destination.row) == (24, 2)


# ------------------------------------------------------------------ place numbers


@pytest.mark.parametrize(
    ("code", "says"),
    [
        ("B1-2²-02-1", "bay must be a number, got '2²'"),
        ("B1-" + "1" * 5000 + "-02-1", "a place code of 5,008 characters (at most 200)"),
        ("B1-" + "9" * 190 + "-02-1", "has bays 1 to 107"),
    ],
)
def test_place_numbers_int_refuses_are_the_cells_error(tmp_path, code, says):
    data = _mapping()
    data["places"][0]["match"] = r"^(?P<block>B\d+)-(?P<bay>.+)-(?P<row>\d+)-(?P<tier>\d+)$"
    text = _refused(_export(tmp_path, {(3, "TO_POS"): code}), data)
    assert "export.csv: row 3.TO_POS: " in text and says in text, text


# ------------------------------------------------------------------ numbers


@pytest.mark.parametrize(
    ("cell", "decimal", "thousands", "value"),
    [
        ("13200", None, None, 13200),
        ("13,5", None, None, 13.5),
        ("13.25", None, None, 13.25),
        ("1234,567", None, None, 1234.567),  # four digits before: no grouping
        ("0,200", None, None, 0.2),  # a group never starts with 0
        ("13,200", None, ",", 13200),
        ("13,200.5", None, ",", 13200.5),
        ("1,234,567", None, ",", 1234567),
        ("13.200", None, ".", 13200),
        ("13.200,5", ",", ".", 13200.5),
        ("13,200", ",", None, 13.2),
        ("20.800", ".", None, 20.8),
        ("13 200,5", None, " ", 13200.5),
        ("13'200", ".", "'", 13200),
        ("-4", None, None, -4),
        ("1e3", None, None, 1000),
    ],
)
def test_numbers_read_in_the_stated_marks(cell, decimal, thousands, value):
    mapping = parse_mapping(_mapping(decimal=decimal, thousands=thousands))
    assert read_number(cell, mapping) == pytest.approx(value)


@pytest.mark.parametrize(
    ("cell", "decimal", "thousands", "says"),
    [
        ("13,200", None, None, "reads as 13.2 or as 13200"),
        ("20.800", None, None, "reads as 20.8 or as 20800"),
        ("1,234,567", None, None, "must be a number"),
        ("1.3.200", None, ".", "must be a number"),
        ("13,20", None, ",", "must be a number"),  # a group of two
        ("0.001", ",", ".", "must be a number"),  # no group begins with 0
        ("13.200", ",", None, "must be a number"),
        ("1_000", None, None, "must be a number"),
        ("nan", None, None, "must be a number"),
        ("inf", None, None, "must be a number"),
        ("9" * 400, None, None, "too large"),
        ("١٢", None, None, "must be a number"),  # Arabic-Indic digits
        ("heavy" * 1000, None, None, "5,000 characters"),
    ],
)
def test_ambiguous_or_foreign_numbers_are_refused(tmp_path, cell, decimal, thousands, says):
    data = _mapping(decimal=decimal, thousands=thousands)
    text = _refused(_export(tmp_path, {(4, "GROSS_KG"): cell}), data)
    assert text.startswith(f"{tmp_path / 'export.csv'}: row 4.GROSS_KG: ") and says in text


@pytest.mark.parametrize(
    ("change", "field", "says"),
    [
        ({"decimal": ";"}, "decimal", "must be '.' or ','"),
        ({"thousands": "_"}, "thousands", "must be one of"),
        ({"decimal": ",", "thousands": ","}, "thousands", "must differ"),
        ({"time_format": "%Q"}, "time_format", "%Q is not a strptime directive"),
        ({"time_format": "%d.%m.%Y %"}, "time_format", "a lone %"),
        ({"time_format": "%-d.%m"}, "time_format", "%- is not"),
        ({"time_format": "tomorrow"}, "time_format", "no date or time directive"),
        ({"time_format": "%%"}, "time_format", "no date or time directive"),
        ({"delimiter": '"'}, "delimiter", "printable character"),
        ({"delimiter": "\n"}, "delimiter", "printable character"),
        ({"keep": {"CUSTOMER": None}}, "keep.CUSTOMER", "must be the move field's name"),
        ({"keep": {"CUSTOMER": 5}}, "keep.CUSTOMER", "must be the move field's name"),
    ],
)
def test_invalid_marks_formats_and_keeps(change, field, says):
    with pytest.raises(ModelError) as err:
        parse_mapping(_mapping(**change), "m.yaml")
    text = str(err.value)
    assert text.startswith(f"m.yaml: {field}: ") and says in text and "\n" not in text


def test_a_time_format_mismatch_is_the_cells_error_and_seconds_are_seconds(tmp_path):
    text = _refused(_export(tmp_path, {(5, "TRUCK_ETA"): "tomorrow"}), _mapping())
    assert "row 5.TRUCK_ETA: 'tomorrow' does not match time_format" in text
    export = _export(tmp_path, {(5, "TRUCK_ETA"): "1800"})
    day = import_instance(export, parse_mapping(_mapping()), TERMINAL)
    assert day.moves[3].release == 1800


# ------------------------------------------------------------------ kept fields


def test_kept_fields_that_would_meet_in_one_schedule_column_are_refused(tmp_path):
    header = [{"CUSTOMER": "crane", "HAZMAT_CLASS": "meta_crane"}.get(h, h) for h in HEADER]
    export = _export(tmp_path, header=header)
    for keep in (None, ["crane", "meta_crane"]):
        text = _refused(export, _mapping(keep=keep))
        assert text.startswith("m.yaml: keep: columns 'crane' and 'meta_crane' would both be")
    text = _refused(export, _mapping(keep={"crane": "x", "meta_crane": "x"}))
    assert "columns 'crane' and 'meta_crane' are both kept as 'x'" in text
    text = _refused(export, _mapping(keep={"crane": "A\x00"}))
    assert "keep: column 'crane'" in text and "U+0000" in text


def test_renamed_kept_fields_both_come_back_in_the_schedule(tmp_path):
    header = [{"CUSTOMER": "crane", "HAZMAT_CLASS": "meta_crane"}.get(h, h) for h in HEADER]
    cells = {(n, "HAZMAT_CLASS"): f"H{n}" for n in range(2, 7)}
    export = _export(tmp_path, cells, header=header)
    mapping = tmp_path / "m.yaml"
    mapping.write_text(yaml.safe_dump(_mapping(keep={"crane": "tos_crane", "meta_crane": ""})))
    with pytest.raises(ModelError, match=r"keep\.meta_crane: must be the move field's name"):
        import_instance(export, mapping, TERMINAL)
    mapping.write_text(
        yaml.safe_dump(_mapping(keep={"crane": "tos_crane", "meta_crane": "meta_crane"}))
    )
    day, plan = tmp_path / "day.yaml", tmp_path / "plan.csv"
    args = ["import", str(export), "--mapping", str(mapping), "--terminal", str(TERMINAL)]
    assert main([*args, "--out", str(day)]) == 0
    assert main(["solve", str(day), "--solver", "nearest", "--out", str(plan), "-q"]) == 0
    import pandas as pd

    schedule = pd.read_csv(plan, keep_default_na=False).set_index("move")
    for number, line in enumerate(LINES[1:], start=2):
        row = line.split(";")
        assert schedule.loc[row[0], "tos_crane"] == row[HEADER.index("CUSTOMER")]
        assert schedule.loc[row[0], "meta_crane"] == f"H{number}"


# ------------------------------------------------------------------ cells


@pytest.mark.parametrize(
    "cell",
    ["Hu\x00pac", "Hu\x0cpac", "Hu\x85pac", "Hu\u2028pac", "Hu\u2029pac", '"Hu\npac"',
     '"Hu\r\npac"', "Hu\x1bpac", "Hu\tpac"],
)  # fmt: skip
@pytest.mark.parametrize("column", ["CUSTOMER", "CNTR_NO"])
def test_a_control_character_in_a_cell_read_is_refused_naming_it(tmp_path, cell, column):
    text = _refused(_export(tmp_path, {(3, column): cell}), _mapping(keep=None))
    inner = cell.strip('"')[2]
    assert f"row 3.{column}: holds U+{ord(inner):04X}, a control character" in text, text


def test_cells_not_read_may_hold_anything_and_rows_keep_their_first_line(tmp_path):
    # CUSTOMER is not kept: its quoted newline spans lines 3 and 4 of the file
    cells = {(3, "CUSTOMER"): '"Hu\x00\npac"', (4, "CNTR_NO"): ""}
    text = _refused(_export(tmp_path, cells), _mapping(keep=["TRAIN_NO"]))
    assert "row 5.CNTR_NO: is required" in text, text  # the record that starts on line 5
    day = import_instance(_export(tmp_path, {(3, "CUSTOMER"): '"Hu\x00\npac"'}),
                          parse_mapping(_mapping(keep=["TRAIN_NO"])), TERMINAL)  # fmt: skip
    assert day.n_moves == 5


def test_blanks_around_a_cell_are_padding(tmp_path):
    export = _export(tmp_path, {(2, "CUSTOMER"): " Hupac\t", (2, "CNTR_NO"): "\u2028AADU0082843 "})
    day = import_instance(export, parse_mapping(_mapping()), TERMINAL)
    assert dict(day.moves[0].metadata)["CUSTOMER"] == "Hupac"
    assert day.moves[0].container == "AADU0082843"


def test_cli_hostile_mapping_is_one_line_exit_2(tmp_path, capfd):
    data = _mapping()
    data["places"][0]["place"] = "{block.__class__.__mro__}"
    mapping = tmp_path / "m.yaml"
    mapping.write_text(yaml.safe_dump(data))
    args = ["import", str(EXPORT), "--mapping", str(mapping), "--terminal", str(TERMINAL)]
    assert main([*args, "--out", str(tmp_path / "d.yaml")]) == 2
    err = capfd.readouterr().err.strip()
    assert err.count("\n") == 0 and "places[0].place" in err and "object" not in err
    assert not (tmp_path / "d.yaml").exists()
