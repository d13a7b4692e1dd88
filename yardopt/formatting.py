"""Numbers as users read them: the tables of :mod:`yardopt.tables` as text.

The command line's KPI table and objective lines, :meth:`Result.summary
<yardopt.result.Result.summary>`, the late trains' lines, and the work orders' clock
times that the HTML report and the workbook share. Nothing here computes a figure; it
only decides how a figure is written (whole numbers for counts, one decimal for
seconds, thousands separated, ``HH:MM:SS`` or clock times).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import pandas as pd

from yardopt.model import clock
from yardopt.objectives import gap_text
from yardopt.tables import CHANGE, KPI_COLUMNS, kpi_table, level_table

if TYPE_CHECKING:
    from yardopt.result import Result

#: Lateness up to this many seconds is shown as on time: it would read ``0`` s.
LATE_SHOWN = 0.5


def number(value: float, count: bool) -> str:
    """A KPI's value: ``1,234`` for a count, ``1,234.5`` otherwise (``nan`` for none)."""
    if count and not math.isnan(value):
        return f"{round(value):,}"
    return f"{value:,.1f}"


def change_text(percent: float) -> str:
    """A change in per cent, signed: ``-12.4 %``; empty where there is none (NaN)."""
    return "" if math.isnan(percent) else f"{percent:+.1f} %"


def kpi_columns(table: pd.DataFrame) -> list[str]:
    """The result columns of a :func:`~yardopt.tables.kpi_table` (its plans' names)."""
    return [c for c in table.columns if c not in (*KPI_COLUMNS, CHANGE)]


def kpi_texts(table: pd.DataFrame) -> pd.DataFrame:
    """A :func:`~yardopt.tables.kpi_table` as text: ``kpi``, ``unit``, each plan's
    values (:func:`number`) and, comparing two, ``change`` (:func:`change_text`)."""
    counts = table["count"].to_numpy(bool)
    shown = pd.DataFrame({"kpi": table["kpi"], "unit": table["unit"]})
    for name in kpi_columns(table):
        shown[name] = [number(v, c) for v, c in zip(table[name], counts, strict=True)]
    if CHANGE in table:
        shown["change"] = [change_text(v) for v in table[CHANGE]]
    return shown


def kpi_text(table: pd.DataFrame) -> str:
    """The KPI table as the command line prints it: one row per KPI, aligned."""
    return kpi_texts(table).set_index("kpi").to_string()


def level_lines(
    table: pd.DataFrame, unit: str, *, indent: str = "  ", bound: str = "lower bound"
) -> list[str]:
    """A :func:`~yardopt.tables.level_table` as lines: each level's value and, where
    there is one, its ``bound`` and gap (``unit`` is ``" s"`` or empty)."""
    lines = []
    for row in table.itertuples(index=False):
        text = f"{indent}{row.level:<24} {row.value:>14,.1f}{unit}"
        if not math.isnan(row.bound):
            text += f"   {bound} {row.bound:,.1f}{unit}, gap {gap_text(row.gap)}"
        lines.append(text)
    return lines


def late_train_lines(trains: pd.DataFrame | None) -> list[str]:
    """One line per train of a :func:`~yardopt.tables.train_table` that leaves late:
    by how much, and why."""
    if trains is None or trains.empty:
        return []
    late = trains[trains["late"] > 1e-9]
    return [
        f"train {row.train} leaves {row.late:,.0f} s late ({row.late_moves} late moves; "
        f"due {row.departure:,.0f} s, finished {row.finish:,.0f} s, earliest possible "
        f"{row.earliest_finish:,.0f} s): {row.why}"
        for row in late.itertuples()
    ]


def summary(result: Result) -> str:
    """A readable block: solver, status, objective per level with bounds, late trains,
    KPIs (what :meth:`Result.summary <yardopt.result.Result.summary>` returns)."""
    lines = [
        f"{result.problem}: solver {result.solver}, status {result.status} "
        f"({result.stop_reason}), {result.runtime:.2f} s, {result.iterations} iterations"
        + (f", seed {result.seed}" if result.seed is not None else "")
    ]
    if result.message:
        lines.append(f"  {result.message}")
    seconds = result.in_seconds().time_unit == "s"  # GCSPET and TSPLIB count in their own
    lines.append(f"  objective: {result.objective_name}")
    lines += level_lines(level_table(result), " s" if seconds else "", indent="    ", bound="bound")
    lines += [f"  {line}" for line in late_train_lines(result.trains)]
    if result.kpis:
        kpis = kpi_table({"value": result}, units=seconds)
        for key, value, count, unit in zip(
            kpis["kpi"], kpis["value"], kpis["count"], kpis["unit"], strict=True
        ):
            lines.append(f"  {key:<24} {number(value, count):>12} {unit}".rstrip())
    return "\n".join(lines)


# ---------------------------------------------------------------- work orders


def clock_format(orders: Mapping[str, pd.DataFrame]) -> str | None:
    """How a driver reads the plan's clock times: ``HH:MM:SS``, with the date where
    the plan runs over more than one day; decided once, for every crane and column, of
    :func:`~yardopt.tables.work_orders`. ``None`` where the plan has no clock times."""
    clocks = [t[c] for t in orders.values() for c in ("start clock", "end clock") if c in t]
    if not clocks:
        return None
    times = pd.concat(clocks).dropna()
    return "%H:%M:%S" if times.dt.date.nunique() <= 1 else "%Y-%m-%d %H:%M:%S"


def time_texts(order: pd.DataFrame, column: str, fmt: str | None) -> list[str]:
    """A work order's ``start`` or ``end`` as read: the clock time in ``fmt`` (see
    :func:`clock_format`), or without clock times ``HH:MM:SS`` from the plan's start;
    blank where there is none."""
    if fmt is None:
        return [clock.text(v) for v in order[column]]
    return ["" if pd.isna(v) else v.strftime(fmt) for v in order[f"{column} clock"]]


def printed_orders(orders: Mapping[str, pd.DataFrame]) -> dict[str, pd.DataFrame]:
    """Each crane's :func:`~yardopt.tables.work_orders` with ``start`` and ``end`` as
    read (:func:`time_texts`, one format for the plan) and no clock columns; the
    seconds columns stay numbers."""
    fmt = clock_format(orders)
    out = {}
    for crane, order in orders.items():
        shown = order.drop(columns=["start clock", "end clock"], errors="ignore")
        shown["start"] = time_texts(order, "start", fmt)
        shown["end"] = time_texts(order, "end", fmt)
        out[crane] = shown
    return out


def shown_late(late: float) -> float:
    """A move's lateness as shown: NaN (blank) up to :data:`LATE_SHOWN`."""
    return late if late > LATE_SHOWN else math.nan


def seconds_text(value: float) -> str:
    """Whole seconds, thousands separated: ``1,234``; blank for NaN."""
    return "" if math.isnan(value) else f"{value:,.0f}"
