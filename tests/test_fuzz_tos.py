"""TOS exports and mappings, generated: every import ends in an instance or in one
clear line, and soon.

Mappings are drawn field by field (valid values, near misses and junk: templates with
format specs and attribute lookups, catastrophic and unsupported patterns, strptime
formats with unknown directives, marks, keeps that rename or collide), exports are the
shipped one with cells replaced by odd text (control characters, numbers in other
marks, huge digit runs, quoted line breaks, codes that backtrack). The importer must
give an :class:`~yardopt.model.Instance` or raise a one-line
:class:`~yardopt.errors.YardoptError`, never another exception, within a bound.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cli import main
from yardopt.errors import ModelError, YardoptError
from yardopt.io.tos import import_instance, parse_mapping
from yardopt.io.tos_mapping import read_number
from yardopt.model import Instance

TOS = Path(__file__).parents[1] / "instances" / "tos"
TERMINAL = TOS / "terminal.yaml"
SHIPPED: dict[str, Any] = yaml.safe_load((TOS / "mapping.yaml").read_text())
LINES = (TOS / "export.csv").read_text().splitlines()[:13]  # the header and 12 orders
HEADER = LINES[0].split(";")
#: Seconds one import may take at most (a few rows take well under one).
BOUND = 10.0

FUZZ = settings(
    max_examples=int(os.environ.get("YARDOPT_FUZZ_EXAMPLES", "25")),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

# ------------------------------------------------------------------ strategies

_junk = st.one_of(
    st.none(), st.integers(), st.booleans(), st.floats(), st.text(max_size=8),
    st.lists(st.integers(), max_size=2), st.dictionaries(st.text(max_size=3), st.integers(),
                                                         max_size=2),
)  # fmt: skip


def _joined(pieces: list[str], at_most: int = 8) -> st.SearchStrategy[str]:
    return st.lists(st.one_of(st.sampled_from(pieces), st.text(max_size=3)), max_size=at_most).map(
        "".join
    )


PATTERN_PIECES = [
    "^", "$", "(?P<block>B\\d+)", "-", "(?P<bay>\\d+)", "(?P<row>\\d+)", "(?P<tier>\\d+)",
    "(?P<bay>.+)", "(?P<wagon>TR\\d+W\\d+)", "(?P<slot>[A-Z])", "(a+)+", "(a|a)*", "\\w+",
    ".*", "(?P<x>", ")", "(", "[", "]", "(?=x)", "(?P=bay)", "\\1", "{1001}", "{2,}", "*",
    "+?", "(?i)", "\\Z", "(?P<block>x)",
]  # fmt: skip
PATTERNS = st.one_of(
    st.sampled_from([r["match"] for r in SHIPPED["places"]] + [r"^(a+)+$", r"^(\w+\s?)*$"]),
    _joined(PATTERN_PIECES),
    _junk,
)
TEMPLATE_PIECES = [
    "block ", "{block}", " bay ", "{bay}", " row {row} tier {tier}", "flatcar {wagon} slot {slot}",
    "{", "}", "{{", "}}", "{}", "{0}", "{block:>2000000000}", "{block!r}", "{block!z}",
    "{block:d}", "{block.__class__}", "{zz[0]}", "{bay:{row}}", "{x}", "lane L1 x 5",
]  # fmt: skip
TEMPLATES = st.one_of(
    st.sampled_from([r["place"] for r in SHIPPED["places"]]), _joined(TEMPLATE_PIECES), _junk
)
RULES = st.lists(
    st.one_of(
        st.sampled_from(SHIPPED["places"]),
        st.fixed_dictionaries({"match": PATTERNS, "place": TEMPLATES}),
        _junk,
    ),
    max_size=4,
)
TIME_FORMATS = st.one_of(
    st.just(SHIPPED["time_format"]),
    _joined(["%d", ".", "%m", "%Y", " ", "%H", ":", "%M", "%S", "%Q", "%", "%%", "%-d", "%z"]),
    _junk,
)
COLUMNS = st.one_of(
    st.just(SHIPPED["columns"]),
    st.dictionaries(
        st.sampled_from(["id", "container", "from", "to", "size_ft", "weight", "release", "due",
                         "truck", "cranes", "not_before", "colour"]),
        st.one_of(st.sampled_from(HEADER), st.text(max_size=4)),
        max_size=11,
    ).map(lambda c: {**SHIPPED["columns"], **c}),
    _junk,
)  # fmt: skip
KEEPS = st.one_of(
    st.none(),
    st.lists(st.sampled_from([*HEADER, "crane", "meta_crane", "MISSING"]), max_size=5),
    st.dictionaries(
        st.sampled_from(HEADER),
        st.one_of(st.sampled_from(["crane", "meta_crane", "x", "", "A\x00"]), _junk),
        max_size=4,
    ),
    _junk,
)
MARKS = st.sampled_from([None, ".", ",", "", " ", "'", "\u00a0", "_", ";", 1])


@st.composite
def mappings(draw: st.DrawFn) -> dict[str, Any]:
    """A mapping drawn field by field around the shipped one."""
    data: dict[str, Any] = dict(SHIPPED)
    draws: dict[str, st.SearchStrategy[Any]] = {
        "columns": COLUMNS,
        "places": st.one_of(RULES, _junk),
        "time_format": TIME_FORMATS,
        "weight_unit": st.sampled_from(["t", "kg", "lb", "stone", None]),
        "decimal": MARKS,
        "thousands": MARKS,
        "keep": KEEPS,
        "delimiter": st.sampled_from([";", ",", "\t", '"', "\n", ";;", None]),
    }
    for key in draw(st.sets(st.sampled_from(sorted(draws)), max_size=4)):
        data[key] = draw(draws[key])
    if draw(st.integers(0, 9)) == 0:
        data[draw(st.sampled_from(["colour", "Places"]))] = 1  # an unknown key
    return data


CELLS = st.one_of(
    st.sampled_from([
        "", " ", "\x00", "Hu\x00pac", "a\x0cb", "a\x85b", "a\u2028b", "a\u2029b", '"a\nb"',
        '"a;b"', '"a""b"', '"', "13,200", "20.800", "13.200,5", "1,234,567", "1e3", "nan",
        "inf", "-1", "9" * 400, "1" * 5000, "2²", "٣", "B1-2²-02-1", "B1-" + "1" * 5000 + "-02-1",
        "a" * 35 + "!", "TR02W01-A", "B1-03-02-1", "LANE-L1-12.5", "04.05.2026 07:19:52",
        "31.02.2026 07:00:00", "25:00", "1800", "{block}", "%Q", "Q9-1",
    ]),
    st.text(max_size=12),
    st.integers(-(10**30), 10**30).map(str),
)  # fmt: skip


@st.composite
def exports(draw: st.DrawFn) -> str:
    """The shipped export's first rows with a few cells (or the header's) replaced."""
    rows = [line.split(";") for line in LINES]
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, len(rows) - 1))
        j = draw(st.integers(0, len(HEADER) - 1))
        rows[i][j] = draw(
            st.sampled_from(["crane", "meta_crane", "TO_POS", ""]) if i == 0 else CELLS
        )
    if draw(st.booleans()):
        del rows[draw(st.integers(1, len(rows) - 1))][draw(st.integers(0, len(HEADER) - 1))]
    end = draw(st.sampled_from(["\n", "\r\n", "\r"]))
    return end.join(";".join(r) for r in rows) + end


# ------------------------------------------------------------------ the checks


def _one_line_or_instance(call: Callable[[], Instance]) -> None:
    started = time.perf_counter()
    try:
        result = call()
    except YardoptError as err:
        text = str(err)
        assert text and "\n" not in text and "\r" not in text, repr(text)
    else:
        assert isinstance(result, Instance) and result.n_moves > 0
    assert time.perf_counter() - started < BOUND


def _write(folder: Path, text: str) -> Path:
    path = folder / "export.csv"
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    return path


@FUZZ
@given(data=mappings())
def test_any_mapping_on_the_export(tmp_path_factory, data):
    path = _write(tmp_path_factory.mktemp("fuzz"), "\n".join(LINES) + "\n")
    _one_line_or_instance(lambda: import_instance(path, parse_mapping(data, "m.yaml"), TERMINAL))


@FUZZ
@given(text=exports(), data=st.one_of(st.just(SHIPPED), mappings()))
def test_any_export_under_a_mapping(tmp_path_factory, text, data):
    path = _write(tmp_path_factory.mktemp("fuzz"), text)
    _one_line_or_instance(lambda: import_instance(path, parse_mapping(data, "m.yaml"), TERMINAL))


@FUZZ
@given(text=exports(), data=mappings())
def test_the_command_on_both(tmp_path_factory, capsys, text, data):
    folder = tmp_path_factory.mktemp("fuzz")
    export = _write(folder, text)
    mapping = folder / "m.yaml"
    mapping.write_text(yaml.safe_dump(data, allow_unicode=True))
    started = time.perf_counter()
    code = main(["import", str(export), "--mapping", str(mapping), "--terminal", str(TERMINAL),
                 "--out", str(folder / "day.yaml")])  # fmt: skip
    err = capsys.readouterr().err
    assert time.perf_counter() - started < BOUND
    assert code in (0, 2), (code, err)
    assert "internal error" not in err and "Traceback" not in err, err
    if code == 2:
        assert len(err.strip().splitlines()) == 1, err
        assert not (folder / "day.yaml").exists()


# ------------------------------------------------------------------ properties


_MARKED = st.sampled_from([(".", ","), (",", "."), (".", " "), (",", " "), (".", "'"), (",", "")])


@FUZZ
@given(whole=st.integers(0, 10**15), fraction=st.integers(0, 999), marks=_MARKED)
def test_numbers_written_in_stated_marks_read_back(whole, fraction, marks):
    decimal, thousands = marks
    grouped = f"{whole:,}".replace(",", thousands) if thousands else str(whole)
    cell = f"{grouped}{decimal}{fraction:03d}"
    mapping = parse_mapping({**SHIPPED, "decimal": decimal, "thousands": thousands})
    assert read_number(cell, mapping) == pytest.approx(whole + fraction / 1000, rel=1e-12)


@FUZZ
@given(cell=st.one_of(CELLS, st.from_regex(r"[+-]?[0-9]{1,7}([.,][0-9]{1,4})?", fullmatch=True)))
def test_an_unstated_number_is_one_that_reads_one_way(cell):
    """With no marks stated, a number read is the same under every statement that
    reads it: the importer never picks between two readings."""
    unstated = parse_mapping({**SHIPPED, "decimal": None, "thousands": None})
    try:
        value = read_number(cell, unstated)
    except ModelError as err:
        assert "\n" not in str(err)
        return
    for decimal, thousands in ((".", ","), (",", ".")):
        stated = parse_mapping({**SHIPPED, "decimal": decimal, "thousands": thousands})
        try:
            assert read_number(cell, stated) == value
        except ModelError:
            pass


@FUZZ
@given(template=st.one_of(_joined(TEMPLATE_PIECES, 12), st.text(max_size=30)),
       code=st.from_regex(r"B[0-9]{1,3}-[0-9]{1,6}-[0-9]{1,2}-[0-9]", fullmatch=True))  # fmt: skip
def test_a_template_is_only_ever_substituted(template, code):
    rule = {"match": r"^(?P<block>B\d+)-(?P<bay>\d+)-(?P<row>\d+)-(?P<tier>\d+)$",
            "place": template}  # fmt: skip
    try:
        mapping = parse_mapping({**SHIPPED, "places": [rule]})
    except ModelError as err:
        assert str(err).startswith("mapping: places[0].place: ") and "\n" not in str(err)
        return
    block, bay, row, tier = code.split("-")
    groups = {"block": block, "bay": bay.lstrip("0") or "0", "row": row.lstrip("0") or "0",
              "tier": tier}  # fmt: skip
    # an accepted template holds plain fields only, so str.format is a safe oracle here
    assert mapping.places[0].apply(code) == template.format(**groups)
