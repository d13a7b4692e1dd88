"""The yardopt command: exit codes, one-line errors, outputs written atomically."""

from __future__ import annotations

import json
import subprocess
import sys

import pandas as pd
import pytest

from cli import main

from .conftest import DATA, INSTANCES, ROOT

TEN = str(INSTANCES / "ten_moves.yaml")


def test_solve_prints_kpis_and_compares(capsys):
    assert main(["solve", TEN, "--compare", "fcfs", "-q"]) == 0
    out = capsys.readouterr().out
    assert "makespan" in out and "fcfs" in out and "%" in out


def test_solve_writes_a_schedule_the_validator_accepts(tmp_path, capsys):
    out = tmp_path / "plan.csv"
    assert main(["solve", TEN, "--out", str(out), "-q"]) == 0
    frame = pd.read_csv(out)
    assert len(frame) == 10
    assert main(["validate", TEN, "--schedule", str(out)]) == 0
    assert "valid schedule" in capsys.readouterr().out


def test_validate_reports_a_broken_schedule(tmp_path, capsys):
    out = tmp_path / "plan.csv"
    main(["solve", TEN, "--out", str(out), "-q"])
    frame = pd.read_csv(out)
    frame.loc[0, "arrive"] -= 10
    frame.to_csv(out, index=False)
    assert main(["validate", TEN, "--schedule", str(out)]) == 1
    assert "INVALID" in capsys.readouterr().out


def test_json_output(capsys):
    assert main(["solve", TEN, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["solver"] == "nearest" and data["kpis"]["moves"] == 10


@pytest.mark.parametrize(
    "args",
    [
        ["solve", str(DATA / "invalid" / "zero_speed.yaml")],
        ["solve", "no/such/file.yaml"],
        ["solve", TEN, "--solver", "magic"],
        ["solve", TEN, "--time-limit", "-3"],
        ["validate", TEN, "--schedule", "no/such.csv"],
        ["generate", "mixed", "--moves", "5", "--flatcars", "3", "--out", "x.yaml"],
        ["solve"],
    ],
)
def test_bad_input_exits_2_with_one_line(args, capsys):
    with pytest.raises(SystemExit) as caught:
        raise SystemExit(main(args))
    assert caught.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err


def test_console_script_no_traceback_on_bad_input():
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "cli.py"),
            "solve",
            str(DATA / "invalid" / "duplicate_drop.yaml"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().endswith("is already the drop of move M1")
    assert "Traceback" not in proc.stderr


def test_generate_then_solve(tmp_path, capsys):
    out = tmp_path / "gen.yaml"
    assert (
        main(["generate", "mixed", "--moves", "40", "--seed", "3", "--out", str(out), "--csv"]) == 0
    )
    assert (tmp_path / "gen.moves.csv").exists()
    assert main(["solve", str(out), "-q"]) == 0


def test_solvers_lists_the_baselines(capsys):
    assert main(["solvers"]) == 0
    out = capsys.readouterr().out
    assert "fcfs" in out and "nearest" in out


def test_motion_compares_every_family(tmp_path, capsys):
    csv, png = tmp_path / "zv.csv", tmp_path / "m.png"
    args = [
        "motion",
        "--distance",
        "30",
        "--cable-length",
        "12",
        "--swing-limit",
        "0.5",
        "--csv",
        str(csv),
        "--plot",
        str(png),
    ]
    assert main(args) == 0
    out = capsys.readouterr().out
    for family in ("trapezoid", "swing_limited", "period_matched", "zv", "zvd"):
        assert family in out
    frame = pd.read_csv(csv)
    assert list(frame.columns) == ["t", "x", "v", "a", "theta"]
    assert frame["x"].iloc[-1] == pytest.approx(30.0)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_motion_rejects_bad_numbers(capsys):
    assert main(["motion", "--distance", "-5", "--cable-length", "12"]) == 2


def test_tsp_writes_a_tour(tmp_path, capsys):
    tour = tmp_path / "t.tour"
    tiny = str(DATA / "tsplib" / "tiny.atsp")
    assert (
        main(["tsp", tiny, "--time-limit", "1", "--optimum", "10", "--tour", str(tour), "-q"]) == 0
    )
    out = capsys.readouterr().out
    assert "tour cost 10" in out and "gap 0.000 %" in out
    assert tour.read_text().splitlines()[-2:] == ["-1", "EOF"]


def test_tsp_rejects_a_malformed_file(capsys):
    bad = str(DATA / "tsplib" / "bad" / "short_matrix.atsp")
    assert main(["tsp", bad]) == 2
    assert "matrix too short" in capsys.readouterr().err
