"""An instance file's text read into Python values: YAML or JSON by suffix, a key given
twice refused, every error one line naming the file."""

from __future__ import annotations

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
