"""Schedule figures: a Gantt chart per crane and the cranes' time-space chart."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import pandas as pd

from yardopt.plot.common import new_axes, plain_text, subplots

#: Colours of the Gantt chart's parts, also its legend.
PARTS = {
    "hoist / lower": "#9e9ac8",
    "empty travel": "#c6dbef",
    "waiting for truck": "#fdae6b",
    "interference wait": "#e6550d",
    "handling": "#74c476",
    "loaded travel": "#2171b5",
}


def _frames(plan: Any) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """The timeline and trajectories of a Result, a Schedule or a bare timeline."""
    if isinstance(plan, pd.DataFrame):
        return plan, None
    timeline = getattr(plan, "schedule", None)
    if timeline is None:
        timeline = getattr(plan, "timeline", None)
    if timeline is None:
        raise ValueError("plot: this result has no schedule (solve a yard instance)")
    return timeline, getattr(plan, "trajectories", None)


def _segments(row: Any) -> list[tuple[str, float, float]]:
    """(part, start, length) of one move, in the order the crane does them."""
    out = []
    t = row.start
    lift, lower = row.empty_lift, row.empty_lower
    xy = max(row.empty_travel - lift - lower, 0.0)
    out += [("hoist / lower", t, lift), ("empty travel", t + lift, xy)]
    out.append(("hoist / lower", t + lift + xy, lower))
    arrive = row.arrive
    interference = getattr(row, "interference_wait", 0.0) or 0.0
    truck_until = max(arrive, row.pick - interference)
    out.append(("waiting for truck", arrive, truck_until - arrive))
    out.append(("interference wait", truck_until, row.pick - truck_until))
    lock = row.drop - row.pick - row.loaded_travel
    t = row.pick
    out.append(("handling", t, lock))
    t += lock
    lift, lower = row.loaded_lift, row.loaded_lower
    xy = max(row.loaded_travel - lift - lower, 0.0)
    out += [("hoist / lower", t, lift), ("loaded travel", t + lift, xy)]
    out += [("hoist / lower", t + lift + xy, lower), ("handling", row.drop, row.end - row.drop)]
    return [(part, s, d) for part, s, d in out if d > 1e-9]


@plain_text
def plot_gantt(plan: Any, ax: Any = None, *, labels: bool | None = None) -> Any:
    """Each crane's moves on a time line, every move split into its parts.

    Parts: hoist/lower, empty travel, waiting for the truck, interference wait
    (another crane in the way), handling (lock, unlock) and loaded travel.
    Release times are marked with a triangle, due times with a red tick.

    Parameters
    ----------
    plan
        A :class:`yardopt.Result` (after :func:`yardopt.solve`), a schedule, or its
        timeline DataFrame.
    labels
        Write move ids on the bars (default: when there are at most 40 moves).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    timeline, _ = _frames(plan)
    cranes = list(dict.fromkeys(timeline["crane"].astype(str)))
    ax = new_axes(ax, (11, 1.5 + 0.9 * len(cranes)))
    labels = len(timeline) <= 40 if labels is None else labels
    for k, crane in enumerate(cranes):
        rows = timeline[timeline["crane"].astype(str) == crane]
        # one collection per part and crane: a day's thousands of moves draw in a second
        bars: dict[str, list[tuple[float, float]]] = {part: [] for part in PARTS}
        for row in rows.itertuples(index=False):
            for part, start, length in _segments(row):
                bars[part].append((start, length))
            if labels:
                ax.text((row.pick + row.drop) / 2, k, str(row.move), ha="center",
                        va="center", fontsize=6, color="white")  # fmt: skip
        for part, spans in bars.items():
            if spans:
                ax.broken_barh(spans, (k - 0.3, 0.6), facecolors=PARTS[part], linewidth=0)
        ax.vlines(rows["start"], k - 0.32, k + 0.32, color="white", linewidth=0.6)
        released = rows["release"].dropna()  # NaN when none
        ax.plot(released, [k + 0.42] * len(released), marker="v", color="#636363",
                markersize=3, linestyle="none")  # fmt: skip
        ax.vlines(rows["due"].dropna(), k - 0.45, k + 0.45, color="#cb181d", linewidth=0.8)
        if "lateness" in rows:
            for row in rows[rows["lateness"] > 0.5].itertuples(index=False):  # ends late
                ax.add_patch(Rectangle((row.start, k - 0.36), row.end - row.start, 0.72,
                                       fill=False, edgecolor="#cb181d", linewidth=1.2))  # fmt: skip
                ax.plot(row.end, k - 0.42, marker="x", color="#cb181d", markersize=4)
    ax.set_yticks(range(len(cranes)), cranes)
    ax.invert_yaxis()
    _clock_axis(ax, timeline)
    ax.set_xlim(0, float(timeline["end"].max()) * 1.01)
    ax.grid(True, axis="x", linewidth=0.3)
    handles: list[Any] = [Patch(color=c, label=p) for p, c in PARTS.items()]
    handles += [
        Line2D([], [], marker="v", color="#636363", linestyle="none", markersize=4,
               label="truck arrives / box released"),
        Line2D([], [], color="#cb181d", linewidth=0.8, label="due (train departs)"),
        Patch(fill=False, edgecolor="#cb181d", linewidth=1.2, label="late move"),
    ]  # fmt: skip
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.18 - 0.1 / len(cranes)),
              ncol=5, fontsize="small", frameon=False)  # fmt: skip
    ax.set_title(f"Crane work plan: makespan {timeline['end'].max():,.0f} s", fontsize="medium")
    return ax.figure


def _clock_axis(ax: Any, timeline: pd.DataFrame) -> None:
    """Time in seconds, labelled with the clock where the schedule has one."""
    if "pick_clock" not in timeline or timeline["pick_clock"].isna().all():
        ax.set_xlabel("time (s)")
        return
    from matplotlib.ticker import FuncFormatter, MultipleLocator

    first = timeline["pick_clock"].first_valid_index()
    origin = timeline.at[first, "pick_clock"] - pd.to_timedelta(timeline.at[first, "pick"], "s")
    span = float(timeline["end"].max())
    fmt = "%H:%M" if span < 86400 else "%a %H:%M"
    # ticks on round clock times: every 5 min to 12 h, at most about 12 of them
    step = next((s for s in (300, 600, 900, 1800, 3600, 7200, 10800, 21600, 43200)
                 if span / s <= 12), 86400)  # fmt: skip
    of_day = origin.hour * 3600 + origin.minute * 60 + origin.second
    ax.xaxis.set_major_locator(MultipleLocator(step, offset=(-of_day) % step))
    ax.xaxis.set_major_formatter(
        FuncFormatter(lambda x, _: (origin + pd.to_timedelta(x, "s")).strftime(fmt))
    )
    ax.set_xlabel(f"clock time ({origin.strftime('%Y-%m-%d')}, {origin.strftime('%Z') or 'local'})")


def _paths(timeline: pd.DataFrame, trajectories: pd.DataFrame | None) -> dict[str, pd.DataFrame]:
    """Gantry position against time per crane: the trajectories, or (one crane) the
    timeline's events joined by straight lines."""
    if trajectories is not None:
        return {
            str(c): rows[["t", "x", "move"]].reset_index(drop=True)
            for c, rows in trajectories.groupby(trajectories["crane"].astype(str), sort=False)
        }
    out = {}
    for crane, rows in timeline.groupby(timeline["crane"].astype(str), sort=False):
        points = []
        for r in rows.itertuples(index=False):
            points += [(r.start, r.from_x, ""), (r.arrive, r.pick_x, ""),
                       (r.pick, r.pick_x, r.move),
                       (r.end, r.drop_x, r.move)]  # fmt: skip
        out[crane] = pd.DataFrame(points, columns=["t", "x", "move"])
    return out


@plain_text
def plot_time_space(
    plan: Any,
    ax: Any = None,
    *,
    safety_distance: float | None = None,
    units: tuple[str, str] = ("m", "s"),
) -> Any:
    """Gantry position (x) of every crane against time; moves in progress drawn thick.

    With several cranes a second panel shows the gap between neighbours over time
    against ``safety_distance``: they never cross and never come closer. ``units``
    names length and time on the axes (GCSPET: bays and time units).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.collections import LineCollection

    timeline, trajectories = _frames(plan)
    paths = _paths(timeline, trajectories)
    several = len(paths) > 1
    gap_ax = None
    if ax is None and several:
        _, (ax, gap_ax) = subplots(2, 1, figsize=(11, 6), sharex=True, height_ratios=(3, 1))
    ax = new_axes(ax, (11, 4.5))
    colours = ["#08519c", "#a50f15", "#006d2c", "#54278f", "#8c2d04", "#252525"]
    for k, (crane, path) in enumerate(paths.items()):
        colour = colours[k % len(colours)]
        ax.plot(path["t"], path["x"], color=colour, linewidth=0.9, label=crane)
        busy = path["move"].astype(str).to_numpy()
        t, x = path["t"].to_numpy(float), path["x"].to_numpy(float)
        # the stretches in a move, as one collection (a day has thousands)
        inside = (busy[:-1] == busy[1:]) & ~np.isin(busy[:-1], ("", "nan", "-1"))
        stretches = [[(t[i], x[i]), (t[i + 1], x[i + 1])] for i in np.flatnonzero(inside)]
        if stretches:
            ax.add_collection(LineCollection(stretches, colors=colour, linewidths=3.2,
                                             capstyle="butt"))  # fmt: skip
    length, clock = units
    ax.set_ylabel(f"gantry position x ({length})")
    ax.legend(loc="upper right", fontsize="small")
    ax.grid(True, linewidth=0.3)
    ax.set_title("Cranes along the rails (thick: a move in progress)", fontsize="medium")
    if gap_ax is not None:
        names = list(paths)
        grid = np.unique(np.concatenate([p["t"].to_numpy(float) for p in paths.values()]))
        for left, right in itertools.pairwise(names):
            a, b = paths[left], paths[right]
            gap = np.interp(grid, b["t"], b["x"]) - np.interp(grid, a["t"], a["x"])
            gap_ax.plot(grid, gap, linewidth=0.9, label=f"{left} to {right}")
            i = int(np.argmin(gap))
            gap_ax.annotate(f"closest {gap[i]:.1f}", (grid[i], gap[i]), fontsize=7,
                            xytext=(4, 4), textcoords="offset points")  # fmt: skip
        if safety_distance is not None:
            gap_ax.axhline(safety_distance, color="#cb181d", linestyle="--", linewidth=0.8,
                           label="safety distance")  # fmt: skip
        gap_ax.set_ylabel(f"gap ({length})")
        gap_ax.set_ylim(bottom=0)
        gap_ax.legend(loc="upper right", fontsize="small")
        gap_ax.grid(True, linewidth=0.3)
        gap_ax.set_xlabel(f"time ({clock})")
        if clock == "s":
            _clock_axis(gap_ax, timeline)
    else:
        ax.set_xlabel(f"time ({clock})")
        if clock == "s":
            _clock_axis(ax, timeline)
    return ax.figure
