"""Malformed input files, generated: every one ends in a result or in one clear line.

Valid files of each format (instance YAML and JSON, moves CSV, TSPLIB, GCSPET, events)
are cut, spliced and sprinkled with odd bytes and values; the command that reads them
must exit 0 (the file still made sense), 1 (a checked schedule is invalid) or 2 with
one line on stderr, and never report an internal error or print a traceback.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cli import main

from .conftest import DATA

ODD = ["", "-1", "0", "1e308", "nan", "inf", "abc", "[]", "{}", ":", ",", "\x00", "ÿ", "9" * 30]


def _mutations(text: str) -> st.SearchStrategy[str]:
    """The text cut short, a line dropped or doubled, a token replaced by an odd one."""
    lines = text.splitlines()

    @st.composite
    def mutate(draw: st.DrawFn) -> str:
        out = list(lines)
        for _ in range(draw(st.integers(1, 3))):
            kind = draw(st.sampled_from(["cut", "drop", "double", "token", "bytes"]))
            if not out:
                break
            i = draw(st.integers(0, len(out) - 1))
            if kind == "cut":
                joined = "\n".join(out)
                out = joined[: draw(st.integers(0, len(joined)))].splitlines()
            elif kind == "drop":
                del out[i]
            elif kind == "double":
                out.insert(i, out[i])
            elif kind == "token":
                words = out[i].replace(",", " , ").replace(":", " : ").split(" ")
                j = draw(st.integers(0, max(0, len(words) - 1)))
                if words:
                    words[j] = draw(st.sampled_from(ODD))
                out[i] = " ".join(words).replace(" , ", ",").replace(" : ", ": ")
            else:
                at = draw(st.integers(0, len(out[i])))
                out[i] = out[i][:at] + draw(st.text(max_size=4)) + out[i][at:]
        return "\n".join(out) + "\n"

    return mutate()


FUZZ = settings(
    max_examples=int(os.environ.get("YARDOPT_FUZZ_EXAMPLES", "25")),
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def _run(args: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    code = main(args)
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (code, err)
    assert "internal error" not in err and "Traceback" not in err, err
    if code == 2:
        assert len(err.strip().splitlines()) == 1, err


def _write(path: Path, text: str) -> Path:
    path.write_bytes(text.encode("utf-8", errors="surrogatepass"))
    return path


@FUZZ
@given(text=_mutations((DATA / "small.yaml").read_text()))
def test_instance_yaml(tmp_path_factory, capsys, text):
    path = _write(tmp_path_factory.mktemp("fuzz") / "x.yaml", text)
    _run(["validate", str(path)], capsys)


@FUZZ
@given(text=_mutations(json.dumps(json.loads(json.dumps(__import__("yaml").safe_load(
    (DATA / "small.yaml").read_text()))), indent=1)))  # fmt: skip
def test_instance_json(tmp_path_factory, capsys, text):
    path = _write(tmp_path_factory.mktemp("fuzz") / "x.json", text)
    _run(["validate", str(path)], capsys)


@FUZZ
@given(text=_mutations((DATA / "small_moves.csv").read_text()))
def test_moves_csv(tmp_path_factory, capsys, text):
    folder = tmp_path_factory.mktemp("fuzz")
    _write(folder / "small_moves.csv", text)
    _write(folder / "x.yaml", (DATA / "small_csv.yaml").read_text())
    _run(["validate", str(folder / "x.yaml")], capsys)


@FUZZ
@given(text=_mutations((DATA / "tsplib" / "tiny.atsp").read_text()))
def test_tsplib(tmp_path_factory, capsys, text):
    path = _write(tmp_path_factory.mktemp("fuzz") / "x.atsp", text)
    _run(["tsp", str(path), "--time-limit", "0.2", "--solver", "nearest"], capsys)


@FUZZ
@given(text=_mutations((DATA / "gcspet" / "hand.dat").read_text()))
def test_gcspet(tmp_path_factory, capsys, text):
    path = _write(tmp_path_factory.mktemp("fuzz") / "x.dat", text)
    _run(["solve", str(path), "--solver", "nearest", "-q"], capsys)


EVENTS = (
    "time,kind,move,truck,train,crane,at,until,extra\n"
    "600,truck_arrival,M1,,,,900,,\n"
    "700,crane_down,,,,C1,800,1400,\n"
    "800,cancel,M2,,,,,,\n"
)


@pytest.fixture(scope="module")
def plan(tmp_path_factory):
    folder = tmp_path_factory.mktemp("plan")
    out = folder / "plan.csv"
    assert main(["solve", str(DATA / "small.yaml"), "--out", str(out), "-q"]) == 0
    return out


@FUZZ
@given(text=_mutations(EVENTS))
def test_events(tmp_path_factory, capsys, plan, text):
    folder = tmp_path_factory.mktemp("fuzz")
    path = _write(folder / "events.csv", text)
    _run(["replan", str(DATA / "small.yaml"), "--plan", str(plan), "--events", str(path),
          "--now", "1000", "--out", str(folder / "new.csv"), "--solver", "nearest", "-q"],
         capsys)  # fmt: skip


TOS = Path(__file__).parents[1] / "instances" / "tos"
# the shipped export's first 25 work orders: enough for every kind of row
EXPORT = "\n".join((TOS / "export.csv").read_text().splitlines()[:26]) + "\n"


@FUZZ
@given(text=_mutations(EXPORT))
def test_tos_export(tmp_path_factory, capsys, text):
    folder = tmp_path_factory.mktemp("fuzz")
    path = _write(folder / "export.csv", text)
    _run(["import", str(path), "--mapping", str(TOS / "mapping.yaml"), "--terminal",
          str(TOS / "terminal.yaml"), "--out", str(folder / "day.yaml")], capsys)  # fmt: skip


@FUZZ
@given(text=_mutations((TOS / "mapping.yaml").read_text()))
def test_tos_mapping(tmp_path_factory, capsys, text):
    folder = tmp_path_factory.mktemp("fuzz")
    path = _write(folder / "mapping.yaml", text)
    _run(["import", str(TOS / "export.csv"), "--mapping", str(path), "--terminal",
          str(TOS / "terminal.yaml"), "--out", str(folder / "day.yaml")], capsys)  # fmt: skip
