"""The progress display: a live line on a terminal, best-so-far lines elsewhere."""

from __future__ import annotations

import io
from pathlib import Path

import yardopt
from cli import main
from yardopt.objectives import Cost
from yardopt.progress import ProgressDisplay
from yardopt.solver import Progress

DATA = Path(__file__).parent / "data"
NAMES = ("lateness", "truck_waiting")


def _progress(t: float, best: float) -> Progress:
    return Progress("fleet", t, int(10 * t), Cost((0.0, best), NAMES), "s",
                    Cost((0.0, 100.0), NAMES), 10.0)  # fmt: skip


def test_lines_where_stderr_is_not_a_terminal():
    stream = io.StringIO()
    with ProgressDisplay(stream, every=3600) as show:
        for t, best in ((0.1, 500.0), (0.2, 400.0), (0.3, 300.0)):
            show(_progress(t, best))
    lines = stream.getvalue().splitlines()
    # the first improvement, then (within the hour) only where the search ended
    assert len(lines) == 2
    assert "best 0 | 500 s" in lines[0] and "gap 400.00 %" in lines[0]
    assert "best 0 | 300 s" in lines[1] and "gap 200.00 %" in lines[1]


def test_lines_keep_coming_while_nothing_improves():
    import time

    stream = io.StringIO()
    with ProgressDisplay(stream, every=0.2) as show:
        show(_progress(0.1, 500.0))
        time.sleep(0.9)
    lines = stream.getvalue().splitlines()
    assert len(lines) >= 3 and all("best 0 | 500 s" in line for line in lines)
    clocks = [float(line.split("]")[1].split("s")[0]) for line in lines]
    assert clocks == sorted(clocks) and clocks[-1] >= 0.6  # the clock moves on


def test_live_display_shows_elapsed_remaining_best_and_gap():
    stream = io.StringIO()
    with ProgressDisplay(stream, live=True) as show:
        show(_progress(1.0, 200.0))
    text = stream.getvalue()
    assert "[fleet]" in text and "best 0 | 200 s" in text and "gap 100.00 %" in text
    assert "<" in text  # elapsed<remaining of the 10 s limit


def test_solve_tells_the_callbacks_in_seconds_with_the_bound():
    heard: list[Progress] = []
    result = yardopt.solve(DATA / "small.yaml", "aco", max_iterations=5, callbacks=[heard.append])
    assert heard and heard[-1].best == result.history[-1][2]
    assert heard[-1].time_unit == "s" and heard[-1].bound is not None
    assert heard[-1].bound <= heard[-1].best


def test_quiet_solve_writes_nothing_on_stderr(capsys):
    assert main(["solve", str(DATA / "small.yaml"), "--solver", "aco", "--iterations", "5",
                 "-q"]) == 0  # fmt: skip
    assert capsys.readouterr().err == ""
    assert main(["solve", str(DATA / "small.yaml"), "--solver", "aco", "--iterations", "5"]) == 0
    assert "[aco]" in capsys.readouterr().err  # stderr is not a terminal here: lines
