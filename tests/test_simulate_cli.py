"""``yardopt simulate`` on a tiny day: every option and output checked before the first
run, the cost said up front, each run written as it ends and resumed, Ctrl-C keeping
the finished runs (exit 130), and ``--plot`` a PNG name for every command."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from cli import main

from .conftest import INSTANCES, ROOT

TEN = str(INSTANCES / "ten_moves.yaml")
#: two policies, short limits, news planned in every 10 minutes: a run in about a second
FAST = ["--policy", "static,nearest", "--plan-time", "0.2", "--replan-time", "0.05",
        "--every", "600"]  # fmt: skip


@pytest.fixture(scope="module")
def tiny(tmp_path_factory: pytest.TempPathFactory) -> str:
    """A day of nine moves, one crane, one train."""
    import yardopt
    from yardopt.generate import day

    path = tmp_path_factory.mktemp("tiny") / "tiny.yaml"
    yardopt.write_instance(day(1, 2, 4, 1, 4.0, tracks=1, seed=0), path)
    return str(path)


def _rows(path: Path) -> list[tuple[str, int]]:
    frame = pd.read_csv(path)
    assert (frame["complete"] == True).all()  # noqa: E712
    return list(zip(frame["policy"], frame["seed"], strict=True))


def test_each_run_is_written_and_the_same_command_resumes(tiny, tmp_path, capsys):
    out = tmp_path / "new" / "folder" / "runs.csv"  # made before the first run
    trains = tmp_path / "trains.csv"
    args = ["simulate", tiny, *FAST, "--out", str(out), "--trains-out", str(trains)]
    assert main([*args, "--runs", "2"]) == 0
    first = out.read_text().splitlines()
    assert _rows(out) == [("static", 0), ("nearest", 0), ("static", 1), ("nearest", 1)]
    err = capsys.readouterr().err
    assert err.startswith("simulate: 4 runs to do (2 days x 2 policies), about ")
    assert "re-plans a day" in err.splitlines()[0] and "~" in err.splitlines()[0]
    # one more day: only its two runs are run, the four written stay as they were
    assert main([*args, "--runs", "3"]) == 0
    captured = capsys.readouterr()
    assert "simulate: 2 runs to do (3 days x 2 policies, 4 of them done in" in captured.err
    assert "3 drawn days" in captured.out
    assert out.read_text().splitlines()[: len(first)] == first
    assert _rows(out)[4:] == [("static", 2), ("nearest", 2)]
    # every train of all six runs, the resumed ones too (kept in the runs file)
    assert set(zip(*pd.read_csv(trains)[["policy", "seed"]].T.values, strict=True)) == set(
        _rows(out)
    )
    # nothing left: nothing run, the file unchanged
    before = out.read_text()
    assert main([*args, "--runs", "3", "-q"]) == 0
    assert out.read_text() == before and capsys.readouterr().err == ""


def test_runs_of_other_options_are_kept_and_not_resumed(tiny, tmp_path, capsys):
    out = tmp_path / "runs.csv"
    args = ["simulate", tiny, *FAST, "--out", str(out), "--runs", "1", "-q"]
    assert main(args) == 0
    assert main([*args, "--slack", "60"]) == 0
    frame = pd.read_csv(out)
    assert len(frame) == 4 and frame["options"].nunique() == 2
    assert list(frame["options"].str.contains("slack=60.0")) == [False, False, True, True]


def test_a_last_line_cut_short_is_run_again(tiny, tmp_path):
    out = tmp_path / "runs.csv"
    args = ["simulate", tiny, *FAST, "--out", str(out), "--runs", "1", "-q"]
    assert main(args) == 0
    whole = out.read_text()
    line = whole.splitlines()[2]
    out.write_text(whole.splitlines(keepends=True)[0] + whole.splitlines(keepends=True)[1]
                   + line[: len(line) // 2])  # fmt: skip  # a power cut mid-line
    assert main(args) == 0
    assert _rows(out) == [("static", 0), ("nearest", 0)]


def test_a_file_that_is_not_a_runs_table_is_refused(tiny, tmp_path, capsys):
    out = tmp_path / "runs.csv"
    out.write_text("a,b\n1,2\n")
    assert main(["simulate", tiny, *FAST, "--out", str(out), "--runs", "1"]) == 2
    err = capsys.readouterr().err
    assert "runs.csv: is not a runs file" in err and err.count("\n") == 1
    assert out.read_text() == "a,b\n1,2\n"


@pytest.mark.parametrize(
    ("extra", "says"),
    [
        (["--every", "5000"], "--every: must be >= 0 s and shorter than the notices"),
        (["--deviation", "truck_notice=120"], "--every: must be >= 0 s and shorter"),
        (["--every", "-1"], "argument --every: must be a number >= 0"),
        (["--every", "nan"], "argument --every"),
        (["--stability", "inf"], "argument --stability"),
        (["--slack", "-5"], "argument --slack"),
        (["--runs", "0"], "argument --runs"),
        (["--seed", "-1"], "argument --seed"),
        (["--plan-time", "0"], "argument --plan-time"),
        (["--policy", "static,magic"], "--policy: unknown 'magic'"),
        (["--policy", "static,static"], "--policy: 'static' named twice"),
        (["--deviation", "truck=5"], "--deviation: 'truck=5': write truck=N(mean,sd)"),
        (["--plot", "{tmp}/runs.txt"], "argument --plot: writes a PNG"),
        (["--out", "{tmp}/runs.txt"], "--out: writes a .csv file"),
        (["--trains-out", "{tmp}/trains.png"], "--trains-out: writes a .csv file"),
        (["--trains-out", "{tmp}/r.csv"], "--trains-out: {tmp}/r.csv is already written by --out"),
        (["--out", "{tmp}/folder.csv"], "--out: {tmp}/folder.csv is not a file"),
        (["--out", "{tmp}/a_file/r.csv"], "--out: cannot make the folder {tmp}/a_file"),
    ],
)
def test_bad_options_are_refused_before_the_first_run(tiny, tmp_path, capsys, extra, says):
    (tmp_path / "a_file").write_text("")
    (tmp_path / "folder.csv").mkdir()
    extra = [e.replace("{tmp}", str(tmp_path)) for e in extra]
    args = ["simulate", tiny, *FAST, "--out", str(tmp_path / "r.csv"), *extra]
    assert main(args) == 2
    captured = capsys.readouterr()
    assert says.replace("{tmp}", str(tmp_path)) in captured.err
    assert captured.err.count("\n") == 1 and captured.out == ""
    assert not (tmp_path / "r.csv").exists() and not (tmp_path / "runs.txt").exists()


def test_quiet_says_nothing_up_front(tiny, tmp_path, capsys):
    args = ["simulate", tiny, *FAST, "--out", str(tmp_path / "r.csv"), "--runs", "1", "-q"]
    assert main(args) == 0
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize(
    ("command", "says"),
    [
        (["motion", "--distance", "10", "--cable-length", "5", "--plot", "{tmp}/x.txt"],
         "argument --plot: writes a PNG: name a .png file"),
        (["bench", TEN, "--solvers", "fcfs", "--seeds", "1", "--out", "{tmp}/b.csv",
          "--plot", "{tmp}/x.txt"], "argument --plot: writes a PNG"),
        (["simulate", TEN, "--plot", "{tmp}/x.jpg"], "argument --plot: writes a PNG"),
        (["solve", TEN, "--plot", "{tmp}/x.png"], "argument --plot: names a folder"),
        (["solve", TEN, "--plot", "{tmp}/a_file"], "argument --plot: names a folder"),
    ],
)  # fmt: skip
def test_plot_names_a_png_for_every_command(tmp_path, capsys, command, says):
    (tmp_path / "a_file").write_text("")
    assert main([c.replace("{tmp}", str(tmp_path)) for c in command]) == 2
    captured = capsys.readouterr()
    assert says in captured.err and captured.err.count("\n") == 1 and captured.out == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]  # nothing written


# ---------------------------------------------------------------- Ctrl-C and kill


def _start(
    tiny: str, out: Path, *, ignored: bool = False
) -> tuple[subprocess.Popen[str], list[str]]:
    """The command in a process of its own, with limits long enough that a run takes
    seconds and four take a while; returned once its first run is in ``out``.
    ``ignored``: started with Ctrl-C ignored, as a shell script's ``cmd &`` starts it."""
    args = [sys.executable, "-m", "yardopt", "simulate", tiny, "--policy", "static,replan",
            "--runs", "2", "--plan-time", "0.5", "--replan-time", "1", "--every", "600",
            "--out", str(out)]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(ROOT)}

    def ignore() -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)

    proc = subprocess.Popen(args, cwd=ROOT, env=env, text=True, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE,
                            preexec_fn=ignore if ignored else None)  # fmt: skip
    deadline = time.monotonic() + 240
    while not (out.exists() and len(out.read_text().splitlines()) >= 2):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no run finished in time"
        time.sleep(0.1)
    return proc, args[3:]


@pytest.mark.parametrize("ignored", [False, True], ids=["foreground", "started_ignoring_it"])
def test_ctrl_c_keeps_the_finished_runs_shows_them_and_exits_130(tiny, tmp_path, ignored):
    out = tmp_path / "runs.csv"
    proc, _ = _start(tiny, out, ignored=ignored)
    proc.send_signal(signal.SIGINT)  # once
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    done = _rows(out)
    assert 1 <= len(done) < 4  # stopped, not run to the end
    assert f"yardopt: interrupted: {len(done)} of 4 runs done, kept in {out}" in stderr
    assert "Traceback" not in stderr
    assert "drawn days" in stdout and "truck_wait_mean_mean" in stdout  # the finished runs


def test_a_killed_sweep_resumes_where_it_stopped(tiny, tmp_path):
    out = tmp_path / "runs.csv"
    proc, args = _start(tiny, out)
    proc.kill()  # no chance to tidy up
    proc.communicate(timeout=60)
    kept = out.read_text().splitlines()
    done = _rows(out)  # a readable table of whole runs
    assert len(done) >= 1
    assert main([*args, "-q"]) == 0
    assert out.read_text().splitlines()[: len(kept)] == kept
    assert sorted(_rows(out)) == sorted((p, s) for p in ("static", "replan") for s in range(2))
