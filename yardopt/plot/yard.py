"""The yard map: tracks, flatcars and slots, truck lanes, blocks, and the cranes' paths."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from yardopt.model import Instance
from yardopt.plot.common import new_axes, plain_text, subplots
from yardopt.plot.schedule import _frames

#: One colour per crane (paths), in rail order.
CRANE_COLOURS = ("#08519c", "#a50f15", "#006d2c", "#54278f", "#8c2d04", "#252525")


def _layout(instance: Instance, ax: Any) -> None:
    from matplotlib.patches import Rectangle

    t = instance.terminal
    left = 0.012 * t.rails_length  # labels clear of a crane starting at x = 0
    for track in t.tracks:
        ax.axhline(track.y, color="#969696", linewidth=0.6, zorder=0)
        ax.text(left, track.y + 1.5, f"track {track.id}", fontsize=6, color="#636363")
        for car in track.flatcars:
            ax.add_patch(Rectangle((car.x, track.y - 1.3), car.length, 2.6, facecolor="#f0f0f0",
                                   edgecolor="#737373", linewidth=0.5, zorder=1))  # fmt: skip
            for slot in car.slots:
                ax.plot([car.x + slot.offset] * 2, [track.y - 1.0, track.y + 1.0], color="#bdbdbd",
                        linewidth=0.5, zorder=1)  # fmt: skip
    for lane in t.lanes:
        ax.axhline(lane.y, color="#fd8d3c", linewidth=0.8, linestyle="--", zorder=0)
        ax.text(left, lane.y + 0.4, f"lane {lane.id}", fontsize=6, color="#e6550d")
    for block in t.blocks:
        ax.add_patch(Rectangle((block.x, block.y), block.bays * block.bay_pitch,
                               block.rows * block.row_pitch, facecolor="#fff7bc",
                               edgecolor="#cc4c02", linewidth=0.6, zorder=0))  # fmt: skip
        ax.text(block.x, block.y + block.rows * block.row_pitch + 0.4, f"block {block.id}",
                fontsize=6, color="#cc4c02")  # fmt: skip
    ax.axhline(ax.get_ylim()[0], color="white", linewidth=0)
    ax.set_xlim(0, t.rails_length)
    ax.set_xlabel("x along the rails (m)")
    ax.set_ylabel("y across (m)")


def _fit_y(instance: Instance, ax: Any) -> None:
    """Across the span: every track, lane, block and crane start in view."""
    t = instance.terminal
    ys = [tr.y for tr in t.tracks] + [ln.y for ln in t.lanes]
    ys += [b.y + b.rows * b.row_pitch for b in t.blocks] + [c.start[1] for c in instance.cranes]
    ax.set_ylim(min(ys) - 3, max(ys) + 3)


@plain_text
def plot_yard_map(instance: Instance, plan: Any = None, ax: Any = None, *, title: str = "") -> Any:
    """The terminal seen from above, with each crane's path through its moves in order.

    Loaded legs are solid arrows, empty legs dashed; the colour fades from light
    (first move) to dark (last) so the order can be read off.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.colors as mcolors

    ax = new_axes(ax, (11, 4))
    if plan is not None:
        timeline, _ = _frames(plan)
        cranes = list(dict.fromkeys(timeline["crane"].astype(str)))
        for k, crane in enumerate(cranes):
            rows = timeline[timeline["crane"].astype(str) == crane]
            base = np.array(mcolors.to_rgb(CRANE_COLOURS[k % len(CRANE_COLOURS)]))
            n = max(len(rows), 1)
            for i, r in enumerate(rows.itertuples(index=False)):
                shade = 0.3 + 0.7 * (i + 1) / n
                colour = tuple(1 - shade * (1 - base))
                ax.annotate("", (r.pick_x, r.pick_y), (r.from_x, r.from_y),
                            arrowprops={"arrowstyle": "-", "color": colour, "linestyle": "--",
                                        "linewidth": 0.7})  # fmt: skip
                ax.annotate(
                    "",
                    (r.drop_x, r.drop_y),
                    (r.pick_x, r.pick_y),
                    arrowprops={"arrowstyle": "->", "color": colour, "linewidth": 1.1},
                )
            first = rows.iloc[0]
            ax.plot(first["from_x"], first["from_y"], marker="s", color=tuple(base), markersize=6,
                    label=f"{crane} start", linestyle="none")  # fmt: skip
        ax.legend(loc="upper right", fontsize="small")
    _layout(instance, ax)
    _fit_y(instance, ax)
    ax.set_title(title or f"{instance.name}: the crane's path", fontsize="medium")
    return ax.figure


@plain_text
def plot_yard_compare(instance: Instance, plans: Mapping[str, Any], axes: Any = None) -> Any:
    """Yard maps side by side (stacked), one per plan, e.g. ``{"fcfs": a, "aco": b}``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if axes is None:
        _, axes = subplots(len(plans), 1, figsize=(11, 3.6 * len(plans)), sharex=True,
                           squeeze=False)  # fmt: skip
        axes = axes[:, 0]
    for ax, (name, plan) in zip(axes, plans.items(), strict=True):
        timeline, _ = _frames(plan)
        makespan = float(timeline["end"].max())
        plot_yard_map(instance, plan, ax, title=f"{name}: makespan {makespan:,.0f} s")
    return axes[0].figure


@plain_text
def plot_crane_maps(
    instance: Instance,
    plan: Any,
    *,
    moves: int = 20,
    start: int = 0,
    cranes: Sequence[str] | None = None,
) -> Any:
    """One yard map per crane (of ``cranes``; default all) with ``moves`` of its moves
    from its ``start``-th (0 is the first), each stop numbered in the order the crane
    does them: readable where a whole day's paths would be a tangle.

    Loaded legs are solid arrows from pick to drop, empty legs dashed; the number
    stands at the move's pick.

    Returns
    -------
    matplotlib.figure.Figure
    """
    timeline, _ = _frames(plan)
    every = list(dict.fromkeys(timeline["crane"].astype(str)))
    chosen = [c for c in every if cranes is None or c in cranes]
    if not chosen:
        raise ValueError(f"plot: no crane {list(cranes or [])} in the plan (it has {every})")
    _, axes = subplots(len(chosen), 1, figsize=(11, 3.4 * len(chosen)), squeeze=False)
    for ax, crane in zip(axes[:, 0], chosen, strict=True):
        k = every.index(crane)  # a crane keeps its colour whichever are drawn
        rows = timeline[timeline["crane"].astype(str) == crane].sort_values("seq")
        shown = rows.iloc[start : start + moves]
        colour = CRANE_COLOURS[k % len(CRANE_COLOURS)]
        for r in shown.itertuples(index=False):
            ax.annotate("", (r.pick_x, r.pick_y), (r.from_x, r.from_y),
                        arrowprops={"arrowstyle": "-", "color": colour, "linestyle": "--",
                                    "linewidth": 0.7, "alpha": 0.7})  # fmt: skip
            loaded = {"arrowstyle": "->", "color": colour, "linewidth": 1.1}
            ax.annotate("", (r.drop_x, r.drop_y), (r.pick_x, r.pick_y), arrowprops=loaded)
            ax.text(r.pick_x, r.pick_y, str(int(r.seq) + 1), fontsize=6, ha="center",
                    va="center", color=colour, zorder=5,
                    bbox={"boxstyle": "circle,pad=0.15", "facecolor": "white",
                          "edgecolor": colour, "linewidth": 0.6})  # fmt: skip
        _layout(instance, ax)
        _fit_y(instance, ax)
        if len(shown):  # the stretch of rails these moves use, with a margin
            xs = shown[["from_x", "pick_x", "drop_x"]].to_numpy(float)
            margin = max(10.0, 0.05 * (xs.max() - xs.min()))
            ax.set_xlim(max(0.0, xs.min() - margin),
                        min(instance.terminal.rails_length, xs.max() + margin))  # fmt: skip
        for text in ax.texts:  # the layout's labels sit at the rails' start: off-view here
            text.set_clip_on(True)
        last = min(start + moves, len(rows))
        ax.set_title(f"{crane}: moves {start + 1}-{last} of {len(rows)} (numbers: the order)",
                     fontsize="medium")  # fmt: skip
    return axes[0, 0].figure
