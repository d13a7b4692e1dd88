"""Benchmark figures: gap against time per solver, and convergence curves."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pandas as pd

from yardopt.plot.common import new_axes, plain_text, subplots


def _reference(row: Any) -> float:
    return row.optimum if row.optimum == row.optimum and row.optimum else row.bound


@plain_text
def plot_gaps(runs: pd.DataFrame, ax: Any = None) -> Any:
    """Final gap (%) against the time to the best solution, one colour per solver."""
    ax = new_axes(ax)
    done = runs[runs["valid"] == True]  # noqa: E712 - a column of booleans or NaN
    for solver, rows in done.groupby("solver", sort=False):
        ax.scatter(rows["time_to_best"], 100 * rows["gap"], label=solver, alpha=0.7, s=18)
    ax.set_xlabel("time to best (s)")
    ax.set_ylabel("gap (%)")
    ax.set_xscale("symlog", linthresh=0.01)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize="small")
    return ax.figure


@plain_text
def plot_convergence(runs: pd.DataFrame, ax: Any = None) -> Any:
    """Best gap (%) over time for every run, one colour per solver."""
    ax = new_axes(ax)
    colours: dict[str, Any] = {}
    for row in runs[runs["valid"] == True].itertuples():  # noqa: E712
        history = json.loads(row.history) if isinstance(row.history, str) else []
        reference = _reference(row)
        if not history or not reference:
            continue
        t = np.array([h[0] for h in history] + [row.wall])
        gap = 100 * (np.array([h[2] for h in history] + [history[-1][2]]) / reference - 1)
        line = ax.step(
            t,
            gap,
            where="post",
            alpha=0.5,
            linewidth=0.8,
            color=colours.get(row.solver),
            label=None if row.solver in colours else row.solver,
        )[0]
        colours.setdefault(row.solver, line.get_color())
    ax.set_xlabel("time (s)")
    ax.set_ylabel("best gap (%)")
    ax.set_xscale("symlog", linthresh=0.01)
    ax.grid(True, linewidth=0.3)
    ax.legend(fontsize="small")
    return ax.figure


@plain_text
def plot_bench(runs: pd.DataFrame) -> Any:
    """Both benchmark figures side by side."""
    fig, (left, right) = subplots(1, 2, figsize=(12, 4.5))
    plot_gaps(runs, left)
    plot_convergence(runs, right)
    return fig
