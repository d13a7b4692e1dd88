"""One field of an instance file read (or written): what each reader takes, and the
one-line error naming the field's path for what it refuses."""

from __future__ import annotations

import pytest

from yardopt import Slot
from yardopt.errors import ModelError
from yardopt.io.instance_file import fields


@pytest.mark.parametrize(
    ("reader", "value", "message"),
    [
        (fields.number, "3", "a.b: must be a number, got '3'"),
        (fields.number, True, "a.b: must be a number, got True"),
        (fields.integer, 2.5, "a.b: must be a whole number, got 2.5"),
        (fields.integer, False, "a.b: must be a whole number, got False"),
        (fields.integer, 10**400, "a.b: must be a whole number, got one too large"),
        (fields.number, 10**400, "a.b: must be a number, got one too large for a float"),
        (fields.number, "0100", "a.b: must be a number, got '0100'"),  # YAML's loader keeps it
        (fields.text, None, "a.b: must be a text, got None"),
        (fields.text, ["x"], "a.b: must be a text, got ['x']"),
        (fields.listed, {"x": 1}, "a.b: must be a list, got dict"),
        (fields.number_range, [1, 2, 3], "a.b: must be [min, max], got [1, 2, 3]"),
        (fields.number_range, [1, "x"], "a.b[1]: must be a number, got 'x'"),
    ],
)
def test_readers_refuse_with_the_fields_path(reader, value, message):
    with pytest.raises(ModelError) as caught:
        reader(value, "a.b")
    assert str(caught.value) == message


@pytest.mark.parametrize(
    ("reader", "value", "expected"),
    [
        (fields.number, 3, 3.0),
        (fields.integer, 3.0, 3),
        (fields.text, 7, "7"),
        (fields.text, "W07", "W07"),
        (fields.listed, [1], [1]),
        (fields.number_range, [0, 2.5], (0.0, 2.5)),
    ],
)
def test_readers_return_the_value(reader, value, expected):
    result = reader(value, "a.b")
    assert result == expected and type(result) is type(expected)


def test_mapping_wants_its_required_keys_and_no_others():
    assert fields.mapping({"id": 1, "y": 2}, "t", ("id",), ("y",)) == {"id": 1, "y": 2}
    with pytest.raises(ModelError, match=r"^t: must be a mapping, got list$"):
        fields.mapping([], "t", ("id",))
    with pytest.raises(ModelError, match=r"^t.z: unknown field \(allowed: id, y\)$"):
        fields.mapping({"id": 1, "z": 2}, "t", ("id",), ("y",))
    with pytest.raises(ModelError, match=r"^t.id: is required$"):
        fields.mapping({"id": None}, "t", ("id",))
    # at the top of a file the path is the key alone
    with pytest.raises(ModelError, match=r"^terminal: is required$"):
        fields.mapping({}, "", ("terminal",))


def test_build_puts_the_models_field_under_the_path():
    with pytest.raises(ModelError, match=r"^tracks\[0\].flatcars\[1\].offset: must be >= 0"):
        fields.build("tracks[0].flatcars[1]", Slot, id="A", offset=-1.0)
    assert fields.build("x", Slot, id="A", offset=1.0) == Slot("A", 1.0)


@pytest.mark.parametrize(
    ("value", "shown"),
    [(3.0, 3), (2.5, 2.5), (1 / 3, 0.333333), (-0.0, 0), (1e16, 1e16), (7, 7)],
)
def test_numbers_are_written_plainly(value, shown):
    written = fields.written(value)
    assert written == shown and type(written) is type(shown)
