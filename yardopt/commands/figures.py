"""``yardopt solve --plot``: a plan's figures, drawn by the source's kind.

Figures need matplotlib, which stays out of the sources: this table of figure makers
by kind is where the command line knows what each kind of plan is drawn as.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import yardopt
from yardopt.commands.common import BadInput, plotting, save_png
from yardopt.sources import Source

#: A figure maker: (:mod:`yardopt.plot`, the source, the results by solver, the first
#: the plan's) -> figures by file name.
FigureMaker = Callable[[ModuleType, Source, dict[str, yardopt.Result]], dict[str, Any]]


def _yard_figures(
    plot: ModuleType, source: Source, results: dict[str, yardopt.Result]
) -> dict[str, Any]:
    """The cranes' Gantt chart, their paths along the rails, and the yard map (both
    plans side by side with ``--compare``)."""
    instance = source.instance
    main = next(iter(results.values()))
    safety = instance.terminal.safety_distance if len(instance.cranes) > 1 else None
    return {
        "gantt.png": plot.plot_gantt(main),
        "time_space.png": plot.plot_time_space(main, safety_distance=safety),
        "yard_map.png": plot.plot_yard_compare(instance, dict(reversed(list(results.items()))))
        if len(results) > 1
        else plot.plot_yard_map(instance, main),
    }


def _gcspet_figures(
    plot: ModuleType, source: Source, results: dict[str, yardopt.Result]
) -> dict[str, Any]:
    """No yard layout: the cranes along the rails only, in bays and time units."""
    main = next(iter(results.values()))
    safety = float(source.instance.safety + 1)
    fig = plot.plot_time_space(main, safety_distance=safety, units=("bays", "time units"))
    return {"time_space.png": fig}


#: What each kind of source's plans are drawn as.
FIGURES: dict[str, FigureMaker] = {"yard": _yard_figures, "gcspet": _gcspet_figures}


def write_figures(source: Source, results: dict[str, yardopt.Result], folder: Path) -> list[Path]:
    """The plan's figures as PNG files in ``folder`` (made if missing; atomically, one by
    one); the first result is the plan's."""
    plot = plotting()
    draw = FIGURES.get(source.kind)
    if draw is None:
        raise BadInput("--plot: figures are drawn for yard and GCSPET plans")
    folder.mkdir(parents=True, exist_ok=True)
    return [save_png(fig, folder / name) for name, fig in draw(plot, source, results).items()]
