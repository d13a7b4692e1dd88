"""The planner's report: one self-contained HTML file with the plan, its figures and
a work order per crane that prints on A4.

Figures are embedded as PNG data URIs and the style sheet is inline, so the file
opens anywhere with no network access. Each crane's work order starts on a new
printed page and repeats its header row on every page.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Collection, Mapping
from typing import Any

import pandas as pd

from yardopt.io.atomic import atomic_write
from yardopt.model import Instance, clock
from yardopt.result import Result
from yardopt.timing.evaluate import KPI_UNITS, is_count

STYLE = """
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 24px; color: #222; }
h1 { font-size: 20px; margin-bottom: 4px; } h2 { font-size: 16px; margin-top: 28px; }
p.meta { color: #555; font-size: 12px; margin-top: 0; }
table { border-collapse: collapse; font-size: 12px; margin: 8px 0; }
th, td { border: 1px solid #bbb; padding: 3px 6px; text-align: left; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
th { background: #eef2f7; }
tr.better td.change { color: #1a7f37; } tr.worse td.change { color: #b42318; }
img { max-width: 100%; height: auto; display: block; margin: 6px 0 16px; }
section.crane { margin-top: 20px; }
tr.late td { color: #b42318; font-weight: bold; }
img.crane-map { max-width: 100%; }
@page { size: A4; margin: 12mm; }
@media print {
  body { margin: 0; font-size: 10px; }
  .noprint { display: none; }
  body.orders-only > h1, body.orders-only > p, body.orders-only > section:not(#work-orders)
    { display: none; }
  body.orders-only #work-orders > h2 { display: none; }
  body.orders-only table { font-size: 12px; }
  section.figures { break-before: page; }
  section.crane { break-before: page; }
  thead { display: table-header-group; }
  tr { break-inside: avoid; }
  img { max-height: 240mm; }
}
"""

#: Plans of at most this many moves get a yard map of the whole plan.
YARD_MAP_MOVES = 40
#: Moves on each crane's own map in its work order.
CRANE_MAP_MOVES = 20

#: KPIs shown first, in this order (the rest follow as the evaluator gives them).
MAIN_KPIS = ("makespan", "empty_travel", "interference_wait", "truck_wait_mean",
             "truck_wait_max", "due_violations", "lateness")  # fmt: skip


def _png(fig: Any) -> str:
    from yardopt.plot.common import png_bytes

    return base64.b64encode(png_bytes(fig, dpi=100)).decode("ascii")


def _table(frame: pd.DataFrame, *, table_id: str, numeric: Collection[str] = ()) -> str:
    head = "".join(
        f'<th class="num">{html.escape(c)}</th>' if c in numeric else f"<th>{html.escape(c)}</th>"
        for c in frame.columns
    )
    rows = []
    for row in frame.itertuples(index=False):
        cells = []
        for col, value in zip(frame.columns, row, strict=True):
            cls = ' class="num"' if col in numeric else ""
            if col == "change":
                cls = ' class="num change"'
            cells.append(f"<td{cls}>{html.escape(str(value))}</td>")
        tone = ""
        if "late (s)" in frame.columns:  # a work order's late move stands out
            tone = ' class="late"' if row[list(frame.columns).index("late (s)")] else ""
        if "change" in frame.columns:
            change = getattr(row, "change", "")
            tone = ' class="better"' if change.startswith("-") else (
                ' class="worse"' if change.startswith("+") and change != "+0.0 %" else ""
            )  # fmt: skip
        rows.append(f"<tr{tone}>{''.join(cells)}</tr>")
    return (
        f'<table id="{table_id}"><thead><tr>{head}</tr></thead>'
        f"<tbody>{''.join(rows)}</tbody></table>"
    )


def instance_summary(instance: Instance) -> pd.DataFrame:
    """The instance at a glance: what is to be moved, where, by whom."""
    t = instance.terminal
    cars = [c for tr in t.tracks for c in tr.flatcars]
    trucks = sum(1 for m in instance.moves if "lane" in (m.origin.kind, m.destination.kind))
    kinds = pd.Series([m.kind for m in instance.moves]).value_counts()
    rows = [
        ("moves", f"{instance.n_moves} ({', '.join(f'{k} {v}' for k, v in kinds.items())})"),
        ("truck moves", str(trucks)),
        ("cranes", ", ".join(f"{c.id} (motion {c.motion})" for c in instance.cranes)),
        ("rails", f"{t.rails_length:g} m"),
        ("tracks / flatcars / slots",
         f"{len(t.tracks)} / {len(cars)} / {sum(len(c.slots) for c in cars)}"),
        ("truck lanes", str(len(t.lanes))),
        ("yard blocks",
         ", ".join(f"{b.id} ({b.bays}x{b.rows}x{b.tiers})" for b in t.blocks) or "-"),
    ]  # fmt: skip
    if len(instance.cranes) > 1:
        rows.append(("safety distance", f"{t.safety_distance:g} m"))
    return pd.DataFrame(rows, columns=["item", "value"])


def kpi_table(result: Result, compare: Result | None = None) -> pd.DataFrame:
    """KPIs of the plan (and of the comparison, with the change)."""
    kpis = dict(result.kpis or {})
    order = [k for k in MAIN_KPIS if k in kpis] + [
        k for k in kpis if k not in MAIN_KPIS and k != "objective"
    ]
    rows = []

    def shown(key: str, value: float) -> str:
        return f"{round(value):,}" if is_count(key) else f"{value:,.1f}"

    for key in order:
        row = {"kpi": key, "unit": KPI_UNITS.get(key, ""), result.solver: shown(key, kpis[key])}
        if compare is not None and compare.kpis and key in compare.kpis:
            base = compare.kpis[key]
            row[compare.solver] = shown(key, base)
            # a change is a share of a positive baseline only
            row["change"] = f"{100 * (kpis[key] - base) / base:+.1f} %" if base > 0 else ""
        rows.append(row)
    return pd.DataFrame(rows)


def _clock_format(timeline: pd.DataFrame) -> str:
    """How a driver reads the plan's clock times: ``HH:MM:SS``, with the date when the
    plan runs over more than one day (decided once, for every crane and column)."""
    times = pd.concat([timeline["pick_clock"], timeline["end_clock"]]).dropna()
    return "%H:%M:%S" if times.dt.date.nunique() <= 1 else "%Y-%m-%d %H:%M:%S"


def _clock_texts(times: pd.Series, fmt: str) -> list[str]:
    return ["" if pd.isna(v) else v.strftime(fmt) for v in times]


def work_orders(result: Result, instance: Instance | None = None) -> dict[str, pd.DataFrame]:
    """Per crane, the moves in order: what the driver needs on paper.

    Times are clock times when the instance has a ``start`` (else ``HH:MM:SS`` from
    the plan's time 0); with ``instance``, each move's track (where it serves a train);
    a move that ends after its due time says by how much.
    """
    timeline = result.schedule
    if timeline is None:
        raise ValueError("report: the result has no schedule")
    out = {}
    fmt = _clock_format(timeline) if "pick_clock" in timeline else None
    for crane, rows in timeline.groupby(timeline["crane"].astype(str), sort=False):
        rows = rows.sort_values("seq")
        if fmt is not None:
            start = _clock_texts(rows["pick_clock"], fmt)
            end = _clock_texts(rows["end_clock"], fmt)
        else:
            start, end = [clock.text(v) for v in rows["pick"]], [clock.text(v) for v in rows["end"]]
        table = {
            "#": rows["seq"].to_numpy() + 1,
            "move": rows["move"].astype(str).to_numpy(),
            "container": rows["container"].astype(str).to_numpy(),
            "from": rows["origin"].astype(str).to_numpy(),
            "to": rows["destination"].astype(str).to_numpy(),
            "start": start,
            "end": end,
            "truck": rows["truck"].fillna("").astype(str).to_numpy(),
        }
        if instance is not None:
            index = {m.id: m for m in instance.moves}
            table["track"] = [_track(instance, index.get(str(m))) for m in rows["move"]]
        table["truck wait (s)"] = [
            f"{v:,.0f}" if v == v else "" for v in rows["truck_wait"].to_numpy(float)
        ]
        table["late (s)"] = [f"{v:,.0f}" if v > 0.5 else "" for v in rows["lateness"]]
        out[crane] = pd.DataFrame(table)
    return out


def _track(instance: Instance, move: Any) -> str:
    if move is None:
        return ""
    for place in (move.origin, move.destination):
        track = instance.terminal.track_at(place)
        if track is not None:
            return track
    return ""


def report_html(instance: Instance, result: Result, compare: Result | None = None) -> str:
    """The whole report as one HTML string (see the module docstring)."""
    from yardopt import __version__
    from yardopt.plot import (
        plot_crane_maps,
        plot_gantt,
        plot_time_space,
        plot_yard_compare,
        plot_yard_map,
    )

    title = f"Crane plan for {instance.name}"
    gap = f", gap to lower bound {100 * result.gap:.2f} %" if result.gap is not None else ""
    meta = (
        f"solver {result.solver} ({result.status}, {result.runtime:.1f} s{gap})"
        + (f"; compared with {compare.solver}" if compare is not None else "")
        + f"; yardopt {__version__}"
    )
    figures: list[tuple[str, str]] = [("Gantt chart", _png(plot_gantt(result)))]
    safety = instance.terminal.safety_distance if len(instance.cranes) > 1 else None
    figures.append(
        ("Cranes along the rails", _png(plot_time_space(result, safety_distance=safety)))
    )
    # a whole plan's paths read well up to about 40 moves; beyond, each crane's work
    # order carries a map of its first moves instead
    if instance.n_moves <= YARD_MAP_MOVES:
        if compare is not None:
            plans: Mapping[str, Result] = {compare.solver: compare, result.solver: result}
            figures.append(("Yard map: the crane's path", _png(plot_yard_compare(instance, plans))))
        else:
            figures.append(("Yard map: the crane's path", _png(plot_yard_map(instance, result))))
    start = (
        f"; the day starts {instance.start.strftime('%Y-%m-%d %H:%M %Z').strip()}, times "
        "are clock times"
        if instance.start is not None
        else "; times are from the plan's start (HH:MM:SS)"
    )
    meta += start
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>",
        f'<h1>{html.escape(title)}</h1><p class="meta">{html.escape(meta)}</p>',
        '<p class="noprint"><button type="button" id="print-orders" onclick="'
        "document.body.classList.add('orders-only');window.print();"
        "document.body.classList.remove('orders-only')\">Print the work orders only"
        "</button></p>",
        '<section id="summary"><h2>Instance</h2>',
        f"<p>{html.escape(instance.description)}</p>" if instance.description else "",
        _table(instance_summary(instance), table_id="instance-table"),
        "</section>",
        '<section id="kpis"><h2>Key figures</h2>',
    ]
    kpis = kpi_table(result, compare)
    parts.append(_table(kpis, table_id="kpi-table", numeric=set(kpis.columns) - {"kpi", "unit"}))
    parts.append('</section><section id="figures" class="figures"><h2>Figures</h2>')
    for caption, data in figures:
        parts.append(f"<h3>{html.escape(caption)}</h3>")
        parts.append(f'<img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">')
    parts.append('</section><section id="work-orders"><h2>Work orders</h2>')
    for k, (crane, table) in enumerate(work_orders(result, instance).items()):
        # the position keeps ids apart that differ only in punctuation (RMG-1, RMG_1)
        slug = f"{k + 1}-" + "".join(ch if ch.isalnum() else "-" for ch in crane)
        parts.append(f'<section class="crane" id="crane-{slug}">')
        late = sum(1 for v in table["late (s)"] if v)
        head = f"Crane {crane}: {len(table)} moves" + (f", {late} late" if late else "")
        parts.append(f"<h3>{html.escape(head)}</h3>")
        shown = min(len(table), CRANE_MAP_MOVES)
        caption = f"{crane}: its first {shown} moves, numbered in order"
        data = _png(plot_crane_maps(instance, result, moves=CRANE_MAP_MOVES, cranes=[crane]))
        parts.append(f'<img class="crane-map" alt="{html.escape(caption)}" '
                     f'src="data:image/png;base64,{data}">')  # fmt: skip
        table = table.assign(done="\u2610")  # a box the driver ticks
        numeric = {"#", "start", "end", "truck wait (s)", "late (s)"}
        parts.append(_table(table, table_id=f"work-order-{slug}", numeric=numeric))
        parts.append("</section>")
    parts.append("</section></body></html>")
    return "\n".join(p for p in parts if p)


def write_report(
    path: str, instance: Instance, result: Result, compare: Result | None = None
) -> None:
    """Write :func:`report_html` atomically to ``path``."""
    atomic_write(path, report_html(instance, result, compare))
