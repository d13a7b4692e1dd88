"""An instance file's text read into Python values: YAML or JSON by suffix, a key given
twice refused, every error one line naming the file, numbers read as a planner writes
them (no base 60, no octal)."""

from __future__ import annotations

import datetime as dt

import pytest

from yardopt.errors import ModelError
from yardopt.io.instance_file import load_document


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("a.yaml", "a: 1\na: 2\n", "not valid YAML: line 2: key 'a' given twice"),
        ("a.yaml", "a: [1, 2\n", "not valid YAML: line 2"),
        ("a.json", '{"a": 1, "a": 2}', "not valid JSON: key 'a' given twice"),
        ("a.json", '{"a": 1,\n}', "not valid JSON: line 2: Expecting property name"),
        ("a.json", "[" * 100_000 + "]" * 100_000, "nested too deeply to be an instance"),
    ],
)
def test_bad_documents_are_one_line_errors_naming_the_file(tmp_path, name, text, message):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ModelError) as caught:
        load_document(path)
    assert str(caught.value).startswith(f"{path}: {message}")
    assert "\n" not in str(caught.value)


def test_yaml_and_json_read_the_same_values(tmp_path):
    (tmp_path / "a.yml").write_text("name: demo\nmoves: [{id: M1, weight: 2.5}]\n")
    (tmp_path / "a.json").write_text('{"name": "demo", "moves": [{"id": "M1", "weight": 2.5}]}')
    assert load_document(tmp_path / "a.yml") == load_document(tmp_path / "a.json")
    assert load_document(tmp_path / "a.yml") == {
        "name": "demo",
        "moves": [{"id": "M1", "weight": 2.5}],
    }


def test_a_file_that_is_not_utf8_is_named(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_bytes(b"a: \xff\xfe\n")
    with pytest.raises(ModelError, match=r"a.yaml: cannot read: UnicodeDecodeError$"):
        load_document(path)


def test_a_missing_file_is_named(tmp_path):
    with pytest.raises(ModelError, match="no such file"):
        load_document(tmp_path / "nothing.yaml")


@pytest.mark.parametrize(
    ("scalar", "value"),
    [
        ("12:30", "12:30"),  # YAML 1.1: 750 (base 60)
        ("13:45:00", "13:45:00"),  # 49,500
        ("7:05", "7:05"),  # 425
        ("1:30.5", "1:30.5"),  # 90.5 (a base-60 float)
        ("07:30:15.5", "07:30:15.5"),  # 27,015.5
        ("-1:30", "-1:30"),  # -90
        ("0700", "0700"),  # 448 (octal)
        ("010", "010"),  # 8
        ("007", "007"),  # 7: an id keeps its zeros
        ("07:30", "07:30"),  # a text in YAML 1.1 too
        ("0", 0),
        ("-5", -5),
        ("+7", 7),
        ("1_000", 1000),
        ("0x1F", 31),
        ("1.5", 1.5),
        ("010.5", 10.5),
        (".5", 0.5),
        ("1.0e+3", 1000.0),
        ("2026-05-04", dt.date(2026, 5, 4)),
        ("yes", True),
        ("~", None),
    ],
)
def test_yaml_numbers_are_read_as_a_planner_writes_them(tmp_path, scalar, value):
    path = tmp_path / "a.yaml"
    path.write_text(f"a: {scalar}\nb: [{scalar}]\n")
    assert load_document(path) == {"a": value, "b": [value]}


@pytest.mark.parametrize("scalar", ["!!int 12:30", "!!float 1:30.5", "!!int 010"])
def test_a_tag_does_not_bring_base_60_or_octal_back(tmp_path, scalar):
    path = tmp_path / "a.yaml"
    path.write_text(f"x: 1\na: {scalar}\n")
    with pytest.raises(ModelError, match=r"not valid YAML: line 2: '.*' is not read as a number"):
        load_document(path)


def test_nan_and_inf_stay_numbers_for_the_fields_to_refuse(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("a: [.nan, .inf, -.inf]\n")
    a = load_document(path)["a"]
    assert a[0] != a[0] and a[1:] == [float("inf"), float("-inf")]


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ('{"name": "\\ud800"}', "name"),
        ('{"moves": [{"id": "M1"}, {"id": "x\\udfff"}]}', "moves[1].id"),
        ('{"moves": [{"metadata": {"\\ud83d": "v"}}]}', "moves[0].metadata"),
        ('"\\udc00"', "(the document)"),
    ],
)
def test_half_a_surrogate_pair_is_refused_naming_the_field(tmp_path, text, field):
    # JSON may escape half a pair; no UTF-8 file, workbook or database can hold it, so
    # it was refused only when a plan was written, after the solve
    path = tmp_path / "day.json"
    path.write_text(text)
    with pytest.raises(ModelError, match="holds half a surrogate pair") as caught:
        load_document(path)
    assert caught.value.field == field


def test_a_whole_surrogate_pair_is_a_character(tmp_path):
    path = tmp_path / "day.json"
    path.write_text('{"name": "\\ud83d\\ude00"}')
    assert load_document(path) == {"name": "\U0001f600"}
