"""A plan as an Excel workbook: the schedule, each crane's work order, the KPIs.

Written with openpyxl (through pandas) into memory and then atomically to the file,
so a workbook is never left half-written. Clock times are written as Excel
date-times in the instance's own time zone (Excel has none).
"""

from __future__ import annotations

import io
import re
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from yardopt.formatting import printed_orders, shown_late
from yardopt.io.atomic import atomic_write
from yardopt.tables import kpi_table, work_orders

if TYPE_CHECKING:
    from yardopt.model import Instance
    from yardopt.result import Result

#: Characters Excel does not allow in a sheet name.
_BAD_SHEET = re.compile(r"[\[\]:*?/\\]")


def _sheet_names(names: list[str], taken: set[str]) -> list[str]:
    """Excel's rules: at most 31 characters, none of ``[]:*?/\\``, unique ignoring case."""
    out = []
    used = {t.lower() for t in taken}
    for name in names:
        base = _BAD_SHEET.sub("_", name)[:31] or "crane"
        candidate, n = base, 1
        while candidate.lower() in used:
            n += 1
            suffix = f" ({n})"
            candidate = base[: 31 - len(suffix)] + suffix
        used.add(candidate.lower())
        out.append(candidate)
    return out


def _local(frame: pd.DataFrame) -> pd.DataFrame:
    """Time-zone-aware columns as wall-clock times (Excel keeps no zone)."""
    out = frame.copy()
    for column in out.columns:
        if isinstance(out[column].dtype, pd.DatetimeTZDtype):
            out[column] = out[column].dt.tz_localize(None)
    return out


def _whole_seconds(values: pd.Series) -> pd.Series:
    """Seconds rounded to whole ones, as the printed work order shows them: whole
    numbers where every row has one, else floats with blanks (NaN)."""
    rounded = values.round()
    return rounded.astype("int64") if rounded.notna().all() else rounded


def _order_sheet(order: pd.DataFrame) -> pd.DataFrame:
    """A crane's printed work order (:func:`yardopt.formatting.printed_orders`) as its
    sheet: the columns the report shows, seconds as whole numbers a spreadsheet can
    add, blank where there is no truck or the move is on time."""
    late = order["late (s)"].map(shown_late)
    return order.assign(
        **{
            "truck wait (s)": _whole_seconds(order["truck wait (s)"]),
            "late (s)": _whole_seconds(late),
        }
    )


def kpi_frame(result: Result) -> pd.DataFrame:
    """The KPIs as rows of kpi, value, unit (whole numbers for counts)."""
    table = kpi_table({"value": result})
    counts = table["count"].to_numpy(bool)
    values = table["value"].where(~counts, table["value"].round())
    return pd.DataFrame({"kpi": table["kpi"], "value": values, "unit": table["unit"]})


def workbook_bytes(result: Result, instance: Instance | None = None) -> bytes:
    """The workbook's bytes: sheets ``schedule``, one per crane's work order, ``KPIs``."""
    if result.schedule is None:
        raise ValueError("a workbook needs a plan with a schedule")
    orders = printed_orders(work_orders(result, instance))
    names = _sheet_names(list(orders), {"schedule", "KPIs"})
    buffer = io.BytesIO()
    with pd.ExcelWriter(buffer, engine="openpyxl") as writer:
        _local(result.schedule).to_excel(writer, sheet_name="schedule", index=False)
        for name, order in zip(names, orders.values(), strict=True):
            _order_sheet(order).to_excel(writer, sheet_name=name, index=False)
        kpi_frame(result).to_excel(writer, sheet_name="KPIs", index=False)
        for sheet in writer.sheets.values():
            sheet.freeze_panes = "A2"  # the header row stays in view
    return buffer.getvalue()


def write_workbook(path: str | Path, result: Result, instance: Instance | None = None) -> None:
    """Write :func:`workbook_bytes` atomically to ``path``."""
    atomic_write(path, workbook_bytes(result, instance))
