"""The planner's report: one self-contained HTML file with the plan, its figures and
a work order per crane that prints on A4.

Figures are embedded as PNG data URIs and the style sheet is inline, so the file
opens anywhere with no network access. Each crane's work order starts on a new
printed page and repeats its header row on every page. The figures in the tables
come from :mod:`yardopt.tables` and are written by :mod:`yardopt.formatting`.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Collection, Mapping
from importlib.metadata import version
from typing import Any

import pandas as pd

import yardopt.formatting as formatting
import yardopt.tables as tables
from yardopt.io.atomic import atomic_write
from yardopt.model import Instance
from yardopt.plot import (
    plot_crane_maps,
    plot_gantt,
    plot_time_space,
    plot_yard_compare,
    plot_yard_map,
)
from yardopt.plot.common import png_bytes
from yardopt.result import Result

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


#: Work-order columns set right-aligned (figures).
ORDER_NUMBERS = frozenset({"#", "start", "end", "truck wait (s)", "late (s)"})


def _png(fig: Any) -> str:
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
        rows.append(f"<tr{_tone(frame, row)}>{''.join(cells)}</tr>")
    return (
        f'<table id="{table_id}"><thead><tr>{head}</tr></thead>'
        f"<tbody>{''.join(rows)}</tbody></table>"
    )


def _tone(frame: pd.DataFrame, row: Any) -> str:
    """A row's class: a work order's late move stands out; a KPI's change reads as
    better (down) or worse (up)."""
    tone = ""
    if "late (s)" in frame.columns:
        tone = ' class="late"' if row[list(frame.columns).index("late (s)")] else ""
    if "change" in frame.columns:
        change = getattr(row, "change", "")
        tone = ' class="better"' if change.startswith("-") else (
            ' class="worse"' if change.startswith("+") and change != "+0.0 %" else ""
        )  # fmt: skip
    return tone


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
    """KPIs of the plan (and of the comparison, with the change) as the report shows
    them: :data:`MAIN_KPIS` first, the rest as the evaluator gives them."""
    plans = {result.solver: result}
    if compare is not None and compare.kpis:
        plans[compare.solver] = compare
    table = tables.kpi_table(plans)
    keys = list(table["kpi"])
    order = [k for k in MAIN_KPIS if k in keys] + [
        k for k in keys if k not in MAIN_KPIS and k != "objective"
    ]
    return formatting.kpi_texts(table.set_index("kpi").loc[order].reset_index())


def work_orders(result: Result, instance: Instance | None = None) -> dict[str, pd.DataFrame]:
    """Per crane, the moves in order as the report prints them: what the driver needs
    on paper (:func:`yardopt.tables.work_orders` has the numbers).

    Times are clock times when the instance has a ``start`` (else ``HH:MM:SS`` from
    the plan's time 0); with ``instance``, each move's track (where it serves a train);
    a move that ends after its due time says by how much.
    """
    out = {}
    for crane, order in formatting.printed_orders(tables.work_orders(result, instance)).items():
        waits, late = order["truck wait (s)"], order["late (s)"]
        out[crane] = order.assign(
            **{
                "truck wait (s)": [formatting.seconds_text(v) for v in waits],
                "late (s)": [formatting.seconds_text(formatting.shown_late(v)) for v in late],
            }
        )
    return out


def _meta(instance: Instance, result: Result, compare: Result | None) -> str:
    """The line under the title: who made the plan, how well, and how to read times."""
    gap = f", gap to lower bound {100 * result.gap:.2f} %" if result.gap is not None else ""
    meta = (
        f"solver {result.solver} ({result.status}, {result.runtime:.1f} s{gap})"
        + (f"; compared with {compare.solver}" if compare is not None else "")
        + f"; yardopt {version('yardopt')}"
    )
    if instance.start is not None:
        when = instance.start.strftime("%Y-%m-%d %H:%M %Z").strip()
        return meta + f"; the day starts {when}, times are clock times"
    return meta + "; times are from the plan's start (HH:MM:SS)"


def _figures(instance: Instance, result: Result, compare: Result | None) -> list[tuple[str, str]]:
    """The plan's figures, each a caption and its PNG (base64)."""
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
    return figures


def _work_order_sections(instance: Instance, result: Result) -> list[str]:
    """Each crane's work order: a heading, a map of its first moves, the table."""
    parts = []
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
        parts.append(_table(table, table_id=f"work-order-{slug}", numeric=ORDER_NUMBERS))
        parts.append("</section>")
    return parts


def report_html(instance: Instance, result: Result, compare: Result | None = None) -> str:
    """The whole report as one HTML string (see the module docstring)."""
    title = f"Crane plan for {instance.name}"
    figures = _figures(instance, result, compare)
    kpis = kpi_table(result, compare)
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body>",
        f'<h1>{html.escape(title)}</h1><p class="meta">'
        f"{html.escape(_meta(instance, result, compare))}</p>",
        '<p class="noprint"><button type="button" id="print-orders" onclick="'
        "document.body.classList.add('orders-only');window.print();"
        "document.body.classList.remove('orders-only')\">Print the work orders only"
        "</button></p>",
        '<section id="summary"><h2>Instance</h2>',
        f"<p>{html.escape(instance.description)}</p>" if instance.description else "",
        _table(instance_summary(instance), table_id="instance-table"),
        "</section>",
        '<section id="kpis"><h2>Key figures</h2>',
        _table(kpis, table_id="kpi-table", numeric=set(kpis.columns) - {"kpi", "unit"}),
        '</section><section id="figures" class="figures"><h2>Figures</h2>',
    ]
    for caption, data in figures:
        parts.append(f"<h3>{html.escape(caption)}</h3>")
        parts.append(f'<img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">')
    parts.append('</section><section id="work-orders"><h2>Work orders</h2>')
    parts += _work_order_sections(instance, result)
    parts.append("</section></body></html>")
    return "\n".join(p for p in parts if p)


def write_report(
    path: str, instance: Instance, result: Result, compare: Result | None = None
) -> None:
    """Write :func:`report_html` atomically to ``path``."""
    atomic_write(path, report_html(instance, result, compare))
