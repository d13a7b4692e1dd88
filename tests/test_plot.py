"""Every figure against a baseline image (matplotlib's image comparison, with a tolerance).

Regenerate the baselines after an intended change with
``YARDOPT_NEW_BASELINES=1 python -m pytest tests/test_plot.py`` and look at them.
"""

from __future__ import annotations

import json
import os

import pandas as pd
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.testing.compare import compare_images  # noqa: E402

import yardopt  # noqa: E402
from tests.conftest import DATA  # noqa: E402
from yardopt.generate import with_cranes  # noqa: E402
from yardopt.motion.compare import compare_profiles  # noqa: E402
from yardopt.plot import (  # noqa: E402
    plot_convergence,
    plot_crane_maps,
    plot_gantt,
    plot_gaps,
    plot_motion,
    plot_time_space,
    plot_yard_compare,
    plot_yard_map,
)

BASELINE = DATA / "baseline"
#: RMS difference (0-255 scale) allowed: fonts and anti-aliasing vary between builds.
TOLERANCE = 6.0


@pytest.fixture(scope="module")
def plans(ten_moves):
    # deterministic solvers, so the pictures are the same on every run
    two = with_cranes(ten_moves, 2)
    return {
        "one": (ten_moves, yardopt.solve(ten_moves, "nearest"), yardopt.solve(ten_moves, "fcfs")),
        "two": (two, yardopt.solve(two, "nearest"), yardopt.solve(two, "fcfs")),
    }


def _runs() -> pd.DataFrame:
    rows = []
    for solver, scale in (("aco", 0.0), ("ortools", 0.02)):
        for seed in range(3):
            history = [[0.01 * (seed + 1), 1, 110.0], [0.5 + seed, 5, 100.0 * (1 + scale)]]
            rows.append({"solver": solver, "valid": True, "gap": scale + 0.001 * seed,
                         "time_to_best": 0.5 + seed, "wall": 5.0, "optimum": 100.0,
                         "bound": 95.0, "history": json.dumps(history)})  # fmt: skip
    return pd.DataFrame(rows)


def _check(fig, name, tmp_path):
    fig.set_dpi(60)
    actual = tmp_path / f"{name}.png"
    fig.savefig(actual, dpi=60)
    plt.close(fig)
    expected = BASELINE / f"{name}.png"
    if os.environ.get("YARDOPT_NEW_BASELINES"):
        expected.write_bytes(actual.read_bytes())
    assert expected.exists(), f"no baseline {expected}: run with YARDOPT_NEW_BASELINES=1"
    result = compare_images(str(expected), str(actual), tol=TOLERANCE)
    assert result is None, result


@pytest.mark.parametrize("cranes", ["one", "two"])
def test_gantt(plans, cranes, tmp_path):
    _, plan, _ = plans[cranes]
    _check(plot_gantt(plan), f"gantt_{cranes}", tmp_path)


@pytest.mark.parametrize("cranes", ["one", "two"])
def test_time_space(plans, cranes, tmp_path):
    inst, plan, _ = plans[cranes]
    _check(plot_time_space(plan, safety_distance=inst.terminal.safety_distance),
           f"time_space_{cranes}", tmp_path)  # fmt: skip


@pytest.mark.parametrize("cranes", ["one", "two"])
def test_yard_map(plans, cranes, tmp_path):
    inst, plan, _ = plans[cranes]
    _check(plot_yard_map(inst, plan), f"yard_map_{cranes}", tmp_path)


@pytest.mark.parametrize("cranes", ["one", "two"])
def test_crane_maps(plans, cranes, tmp_path):
    inst, plan, _ = plans[cranes]
    _check(plot_crane_maps(inst, plan, moves=6), f"crane_maps_{cranes}", tmp_path)


def test_crane_maps_number_the_chosen_moves(plans):
    inst, plan, _ = plans["two"]
    crane = plan.schedule["crane"].iloc[-1]
    fig = plot_crane_maps(inst, plan, moves=3, start=1, cranes=[crane])
    numbers = sorted(t.get_text() for t in fig.axes[0].texts if t.get_text().isdigit())
    assert numbers == ["2", "3", "4"] and len(fig.axes) == 1
    with pytest.raises(ValueError, match="no crane"):
        plot_crane_maps(inst, plan, cranes=["RMG9"])


def test_gantt_marks_late_moves_and_reads_the_clock(late_day):
    import dataclasses
    import datetime as dt

    start = dt.datetime(2026, 5, 4, 6, 0, tzinfo=dt.UTC)
    late = dataclasses.replace(late_day, start=start)
    plan = yardopt.solve(late, "nearest")
    assert plan.kpis["due_violations"] > 0
    fig = plot_gantt(plan)
    ax = fig.axes[0]
    outlined = [p for p in ax.patches if not p.get_fill()]
    assert len(outlined) == plan.kpis["due_violations"]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"truck arrives / box released", "due (train departs)", "late move"} <= set(legend)
    fig.canvas.draw()
    assert ax.get_xlabel().startswith("clock time (2026-05-04")
    assert all(":" in t.get_text() for t in ax.get_xticklabels() if t.get_text())


def test_yard_compare(plans, tmp_path):
    inst, plan, base = plans["one"]
    _check(plot_yard_compare(inst, {"fcfs": base, "nearest": plan}), "yard_compare", tmp_path)


def test_motion(tmp_path):
    _, _, runs = compare_profiles(20.0, 1.67, 0.3, 12.0, 2.0, 0.5)
    _check(plot_motion(runs, swing_limit_deg=2.0), "motion", tmp_path)


def test_bench_figures(tmp_path):
    _check(plot_gaps(_runs()), "gaps", tmp_path)
    _check(plot_convergence(_runs()), "convergence", tmp_path)


def test_figures_draw_on_a_given_axis(plans):
    inst, plan, _ = plans["two"]
    fig, axes = plt.subplots(2, 1)
    assert plot_gantt(plan, axes[0]) is fig
    assert plot_yard_map(inst, plan, axes[1]) is fig
    assert len(axes[0].collections) > 0 and len(axes[1].patches) > 0
    plt.close(fig)


def test_a_problem_without_schedule_is_refused():
    with pytest.raises(ValueError, match="no schedule"):
        plot_gantt(object())


def test_a_dollar_in_a_name_is_a_dollar_sign(ten_moves):
    import dataclasses

    import yardopt
    from yardopt.plot import plot_gantt

    crane = dataclasses.replace(ten_moves.cranes[0], id="RMG$x$1")
    inst = dataclasses.replace(ten_moves, cranes=(crane,))
    fig = plot_gantt(yardopt.solve(inst, "nearest"))
    labels = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    assert labels == ["RMG$x$1"]
    fig.canvas.draw()  # mathtext would fail or swallow the label here
    assert all(not t._parse_math for t in fig.axes[0].get_yticklabels())
