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


# ---------------------------------------------------------------- replan, simulate

DAY = str(DATA / "day_small.yaml")


@pytest.fixture(scope="module")
def day_plan(tmp_path_factory):
    folder = tmp_path_factory.mktemp("replan")
    plan = folder / "plan.csv"
    assert main(["solve", DAY, "--out", str(plan), "-q"]) == 0
    return folder, plan


def test_replan_writes_the_whole_day_valid_after_the_events(day_plan, capsys):
    import yardopt
    from yardopt.day.events import apply_events
    from yardopt.timing.validate import schedule_problems

    folder, plan = day_plan
    schedule = pd.read_csv(plan)
    gone = str(schedule[schedule["pick"] > 4000].iloc[0]["move"])
    events = folder / "events.csv"
    events.write_text(
        f"time,kind,move,crane,until\n3500,cancel,{gone},,\n3600,crane_down,,RMG1,5400\n"
    )
    out = folder / "new.csv"
    args = ["replan", DAY, "--plan", str(plan), "--events", str(events), "--now", "01:00",
            "--out", str(out), "--time-limit", "2"]  # fmt: skip
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert "re-planned at 3600 s" in printed and "reassigned_moves" in printed
    new = pd.read_csv(out)
    assert gone not in set(new["move"].astype(str))
    paths = pd.read_csv(folder / "new.trajectories.csv", keep_default_na=False)
    day = yardopt.read_instance(DAY)
    state = apply_events(day, yardopt.read_events(events), 3600)
    assert schedule_problems(state.instance, new, trajectories=paths, outages=state.outages) == []
    # the new plan is a plan: re-planning it again works too
    again = folder / "again.csv"
    assert main(["replan", DAY, "--plan", str(out), "--events", str(events), "--now", "5400",
                 "--out", str(again), "-q", "--solver", "nearest"]) == 0  # fmt: skip


@pytest.mark.parametrize(
    ("extra", "needle"),
    [
        (["--now", "25:99"], "--now"),
        (["--now", "-5"], "--now"),
        (["--now", "60", "--events", "no/such.csv"], "no such file"),
        (["--now", "60", "--stability", "-1"], "stability"),
        (["--now", "60", "--solver", "aco"], "aco"),
    ],
)
def test_replan_bad_input_exits_2_with_one_line(day_plan, extra, needle, capsys):
    folder, plan = day_plan
    args = ["replan", DAY, "--plan", str(plan), "--out", str(folder / "x.csv"), *extra]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err and needle in err


def test_replan_event_errors_name_the_file_and_row(day_plan, capsys):
    folder, plan = day_plan
    events = folder / "bad_events.csv"
    events.write_text("time,kind,crane,until\n100,crane_down,NOPE,900\n")
    args = ["replan", DAY, "--plan", str(plan), "--events", str(events), "--now", "200",
            "--out", str(folder / "x.csv")]  # fmt: skip
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert "bad_events.csv row 2" in err and "NOPE" in err


def test_simulate_writes_the_runs_and_a_figure(tmp_path, capsys):
    out, png = tmp_path / "runs.csv", tmp_path / "runs.png"
    trains = tmp_path / "trains.csv"
    args = ["simulate", DAY, "--policy", "static,nearest", "--runs", "2", "--plan-time", "0.5",
            "--every", "600", "--out", str(out), "--plot", str(png), "--trains-out",
            str(trains), "-q"]  # fmt: skip
    assert main(args) == 0
    per_train = pd.read_csv(trains)
    assert set(per_train["policy"]) == {"static", "nearest"} and set(per_train["seed"]) == {0, 1}
    assert (per_train["late"] >= 0).all() and len(per_train) == 2 * 2 * 3  # 3 trains
    runs = pd.read_csv(out)
    assert list(runs["policy"]) == ["static", "nearest", "static", "nearest"]
    assert list(runs["seed"]) == [0, 0, 1, 1]
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert "truck_wait_mean_mean" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "needle"),
    [(["--policy", "magic"], "--policy"), (["--deviation", "truck=5"], "truck=N(mean,sd)")],
)
def test_simulate_bad_input_exits_2(tmp_path, extra, needle, capsys):
    assert main(["simulate", DAY, "--out", str(tmp_path / "r.csv"), *extra]) == 2
    assert needle in capsys.readouterr().err


@pytest.mark.parametrize(
    "command",
    [
        ["solve", "{input}", "--out", "{input}"],
        ["report", "{input}", "--out", "{input}"],
        ["solve", "{input}", "--out", "{link}"],
    ],
)
def test_an_output_that_is_an_input_is_refused(tmp_path, command, capsys):
    source = tmp_path / "day.yaml"
    source.write_text((INSTANCES / "ten_moves.yaml").read_text())
    link = tmp_path / "link.yaml"
    link.symlink_to(source)
    before = source.read_text()
    args = [a.format(input=source, link=link) for a in command]
    assert main(args) == 2
    assert "is an input" in capsys.readouterr().err
    assert source.read_text() == before


def test_a_tour_written_over_its_tsplib_file_is_refused(tmp_path, capsys):
    path = tmp_path / "tiny.atsp"
    path.write_text((DATA / "tsplib" / "tiny.atsp").read_text())
    before = path.read_text()
    assert main(["tsp", str(path), "--tour", str(path)]) == 2
    assert "is an input" in capsys.readouterr().err
    assert path.read_text() == before


def test_replan_refuses_to_write_over_its_plan(day_plan, capsys):
    _, plan = day_plan
    before = plan.read_text()
    assert main(["replan", DAY, "--plan", str(plan), "--now", "60", "--out", str(plan)]) == 2
    assert plan.read_text() == before


def test_validate_reports_a_time_that_is_not_a_number(tmp_path, capsys):
    out = tmp_path / "plan.csv"
    main(["solve", TEN, "--out", str(out), "-q"])
    frame = pd.read_csv(out).astype({"drop": object})
    frame.loc[2, "drop"] = "abc"
    frame.to_csv(out, index=False)
    assert main(["validate", TEN, "--schedule", str(out)]) == 1
    captured = capsys.readouterr()
    assert "is not a finite number" in captured.out and "Traceback" not in captured.err


def test_control_characters_in_names_are_printed_as_escapes(tmp_path, capsys):
    path = tmp_path / "odd.yaml"
    text = (INSTANCES / "ten_moves.yaml").read_text()
    path.write_text(text.replace("name: ten_moves", 'name: "ten\\e[2Jmoves"', 1))
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr().out
    assert "\x1b" not in out and "ten\\x1b[2Jmoves" in out


def test_validate_takes_cranes_like_solve(tmp_path, capsys):
    out = tmp_path / "plan.csv"
    assert main(["solve", TEN, "--cranes", "2", "--out", str(out), "-q"]) == 0
    assert main(["validate", TEN, "--cranes", "2", "--schedule", str(out)]) == 0
    assert "valid schedule" in capsys.readouterr().out


@pytest.mark.parametrize("keep", ["header only", "one crane"])
def test_validate_with_trajectories_cut_short(tmp_path, keep, capsys):
    two = str(INSTANCES / "prncs_55_2rmg.yaml")
    out = tmp_path / "plan.csv"
    assert main(["solve", two, "--out", str(out), "-q"]) == 0
    beside = tmp_path / "plan.trajectories.csv"
    lines = beside.read_text().splitlines()
    kept = (
        lines[:1]
        if keep == "header only"
        else [lines[0], *(x for x in lines[1:] if "RMG2" not in x)]
    )
    beside.write_text("\n".join(kept) + "\n")
    assert main(["validate", two, "--schedule", str(out)]) == 1
    captured = capsys.readouterr()
    assert "empty trajectory" in captured.out and "internal error" not in captured.err


def test_warmup_readies_the_solvers(capsys):
    assert main(["warmup", "--solvers", "aco,nearest"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("aco: ready, compiled") and "no kernels" in out[1]
    assert main(["warmup", "--solvers", "acx"]) == 2


def test_solve_states_its_default_time_limit(capsys):
    assert main(["solve", "--help"]) == 0
    assert "(default: 30.0)" in " ".join(capsys.readouterr().out.split())


@pytest.mark.parametrize(
    ("command", "out", "says"),
    [
        ("solve", "plan.pdf", "unknown file type '.pdf'"),
        ("solve", "missing/plan.csv", "does not exist"),
        ("report", "plan.pdf", "unknown file type '.pdf'"),
        ("report", "missing/plan.html", "does not exist"),
    ],
)
def test_outputs_that_cannot_be_written_are_refused_before_any_work(
    tmp_path, capsys, command, out, says
):
    assert main([command, TEN, "--out", str(tmp_path / out)]) == 2
    captured = capsys.readouterr()
    assert says in captured.err and captured.err.count("\n") == 1 and captured.out == ""


# ---------------------------------------------------------------- what a file's kind writes

GCSPET = str(DATA / "gcspet" / "example.dat")


def test_a_gcspet_plan_is_written_as_its_sched_and_validated(tmp_path, capsys):
    sched = tmp_path / "plan.sched"
    assert main(["solve", GCSPET, "--out", str(sched), "-q"]) == 0
    capsys.readouterr()
    assert main(["validate", GCSPET, "--schedule", str(sched)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith(f"{GCSPET}: valid GCSPET instance: 10 jobs, 4 cranes")
    assert out[1].startswith(f"{sched}: valid schedule, last trajectory point at t = ")


@pytest.mark.parametrize(
    ("instance", "out", "says"),
    [
        (TEN, "plan.sched", "--out: .sched files hold GCSPET schedules only"),
        (GCSPET, "plan.xlsx", "--out: unknown file type '.xlsx' (.csv, .json, .sched)"),
        (str(DATA / "tsplib" / "tiny.atsp"), "plan.csv", "--out: this problem has no schedule"),
    ],
)
def test_a_plan_file_the_kind_does_not_write_is_refused(tmp_path, capsys, instance, out, says):
    assert main(["solve", instance, "--out", str(tmp_path / out), "-q"]) == 2
    err = capsys.readouterr().err
    assert says in err and err.count("\n") == 1
    assert not list(tmp_path.iterdir())


def test_the_schedule_of_a_gcspet_plan_as_csv(tmp_path, capsys):
    out = tmp_path / "plan.csv"
    assert main(["solve", GCSPET, "--out", str(out), "-q"]) == 0
    frame = pd.read_csv(out)
    assert len(frame) == 10 and {"job", "position", "start", "end"} <= set(frame.columns)
    assert (tmp_path / "plan.trajectories.csv").exists()  # four cranes on the rails
