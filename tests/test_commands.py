"""The command package: a thin ``cli.py`` over one module per command, assembled into
one parser; what the commands share (argument types, the --out checks, the source with
its options, the printable streams); and the package on the top floor, imported by no
library module."""

from __future__ import annotations

import argparse
import ast
import io
import re
import subprocess
import sys

import pytest

import cli
import yardopt
from cli import main
from yardopt.commands import COMMANDS, build_parser
from yardopt.commands.common import (
    BadInput,
    Printable,
    check_out,
    count,
    positive_float,
    read_source,
    seed,
    write_plan,
)
from yardopt.commands.figures import FIGURES, write_figures

from .conftest import DATA, INSTANCES, ROOT

TEN = str(INSTANCES / "ten_moves.yaml")
GCSPET = str(DATA / "gcspet" / "example.dat")
TINY = str(DATA / "tsplib" / "tiny.atsp")
ORDER = ["solve", "report", "validate", "solvers", "bench", "tsp", "motion", "generate",
         "warmup", "import", "replan", "simulate", "serve"]  # fmt: skip


def test_cli_is_the_command_packages_entry_and_owns_the_streams(capsys):
    assert cli.build_parser is build_parser and cli.BadInput is BadInput
    lines: list[tuple[str, bool]] = []
    assert yardopt.commands.main(["solvers"], lambda text, err: lines.append((text, err))) == 0
    assert not any(err for _, err in lines) and any(t.startswith("fcfs ") for t, _ in lines)
    assert capsys.readouterr() == ("", "")  # every line went to the writer given
    with pytest.raises(RuntimeError, match="through the console script"):
        yardopt.commands.common.say("no script")


def test_every_module_adds_its_commands_in_the_listed_order():
    commands = next(a for a in build_parser()._actions if a.dest == "command")
    assert list(commands.choices) == ORDER
    assert all(callable(module.add_parser) for module in COMMANDS)
    for name, parser in commands.choices.items():
        assert callable(parser.get_default("run")), name


def test_python_m_yardopt_is_the_same_program():
    run = subprocess.run(
        [sys.executable, "-m", "yardopt", "--version"], capture_output=True, text=True, cwd=ROOT
    )
    assert run.returncode == 0 and run.stdout.strip() == yardopt.__version__


def _imports(path):
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.module


def test_the_commands_are_the_top_floor():
    for path in (ROOT / "yardopt").rglob("*.py"):
        parts = path.relative_to(ROOT).parts
        if parts[1] == "commands" or parts[1] == "__main__.py":
            continue
        for name in _imports(path):
            assert not name.startswith("yardopt.commands") and name != "cli", (path, name)


@pytest.mark.parametrize(
    ("parse", "text", "says"),
    [
        (positive_float, "0", "must be a positive number"),
        (positive_float, "-3", "must be a positive number"),
        (positive_float, "inf", "must be a positive number"),
        (positive_float, "nan", "must be a positive number"),
        (positive_float, "x", "not a number"),
        (count, "0", "must be >= 1"),
        (count, "1.5", "not a whole number"),
        (seed, "-1", "must be >= 0"),
    ],
)
def test_argument_types_refuse_by_name(parse, text, says):
    with pytest.raises(argparse.ArgumentTypeError, match=says):
        parse(text)


def test_argument_types_accept():
    assert positive_float("2.5") == 2.5 and count("3") == 3 and seed("0") == 0


@pytest.mark.parametrize(
    ("name", "says"),
    [
        ("plan.pdf", "unknown file type '.pdf' (.csv, .json)"),
        ("plan", "unknown file type '(none)'"),
        ("missing/plan.csv", "the folder"),
    ],
)
def test_an_out_that_cannot_be_written_is_refused(tmp_path, name, says):
    with pytest.raises(BadInput, match=re.escape(says)):
        check_out(str(tmp_path / name), (".csv", ".json"))


def test_an_out_that_can_be_written_passes(tmp_path):
    check_out(str(tmp_path / "PLAN.CSV"), (".csv",))
    check_out(None, (".csv",))


@pytest.mark.parametrize(
    ("instance", "options", "says"),
    [
        (TEN, {"rails": "open"}, "ten_moves.yaml: --rails applies to GCSPET files"),
        (GCSPET, {"cranes": 2}, "--cranes applies to yard instances, not gcspet files"),
        (TINY, {"cranes": 2}, "--cranes applies to yard instances, not tsplib files"),
    ],
)
def test_an_option_the_file_does_not_take_is_bad_input(instance, options, says):
    args = argparse.Namespace(instance=instance, **options)
    with pytest.raises(BadInput, match=says):
        read_source(args)


def test_the_source_with_its_options():
    assert read_source(argparse.Namespace(instance=TEN, cranes=2)).n_cranes == 2
    assert read_source(argparse.Namespace(instance=GCSPET, rails="open")).instance.rails == "open"
    assert read_source(argparse.Namespace(instance=TINY)).kind == "tsplib"  # no options


def test_a_plan_file_the_source_does_not_write_is_the_outs_fault(tmp_path):
    source = read_source(argparse.Namespace(instance=TEN))
    result = yardopt.solve(source, "nearest")
    with pytest.raises(BadInput, match=r"^--out: \.sched files hold GCSPET schedules only$"):
        write_plan(source, result, tmp_path / "plan.sched")


def test_figures_are_drawn_for_the_kinds_in_the_table(tmp_path):
    assert set(FIGURES) == {"yard", "gcspet"}
    source = read_source(argparse.Namespace(instance=TINY))
    results = {"nearest": yardopt.solve(source, "nearest")}
    folder = tmp_path / "figures"
    with pytest.raises(BadInput, match="figures are drawn for yard and GCSPET plans"):
        write_figures(source, results, folder)
    assert not folder.exists()  # refused before anything is made


def test_a_gcspet_plan_is_drawn_along_the_rails(tmp_path):
    source = read_source(argparse.Namespace(instance=GCSPET))
    written = write_figures(source, {"nearest": yardopt.solve(source, "nearest")}, tmp_path)
    assert [p.name for p in written] == ["time_space.png"]
    assert written[0].read_bytes()[:4] == b"\x89PNG"


def test_printed_control_characters_become_escapes():
    buffer = io.StringIO()
    stream = Printable(buffer)
    text = "a\x1b[2Jb\x07\tc\n"
    assert stream.write(text) == len(text)
    assert buffer.getvalue() == "a\\x1b[2Jb\\x07\tc\n" and stream.raw is buffer
    assert stream.isatty() is False


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["solve", GCSPET, "--out", "x.csv", "--cranes", "2"], "--cranes applies"),
        (["report", GCSPET, "--out", "x.html"], "report applies to yard instances"),
        (["validate", TINY], "validate checks yard and GCSPET files"),
        (["solve", TINY, "--plot", "figs", "-q"], "figures are drawn for yard and GCSPET plans"),
        (["solve", TINY, "--out", "t.csv", "-q"], "--out: this problem has no schedule to write"),
        (["solve", TEN, "--compare", "nearest", "-q"], "--compare: nearest is the solver itself"),
        (["tsp", TEN], "tsp takes TSPLIB .tsp or .atsp files"),
        (["replan", TEN, "--plan", "p.csv", "--now", "0", "--out", "n.sched"],
         "unknown file type '.sched' (.csv, .json, .xlsx)"),
        (["generate", "gcspet", "--out", "g.dat"], "--moves (the jobs) is required"),
        (["import", "e.csv", "--mapping", "m", "--terminal", "t", "--out", "x.txt"],
         "an instance file is .yaml or .json"),
        (["bench", TINY, "--solvers", "nope"], "unknown solver 'nope'"),
        (["simulate", TEN, "--policy", ""], "--policy: unknown '(none)'"),
    ],
)  # fmt: skip
def test_what_a_command_does_not_take_is_one_line_exit_2(tmp_path, monkeypatch, capsys, args,
                                                          says):  # fmt: skip
    monkeypatch.chdir(tmp_path)
    assert main(args) == 2
    captured = capsys.readouterr()
    assert captured.err.count("\n") == 1 and says in captured.err
    assert "Traceback" not in captured.err
