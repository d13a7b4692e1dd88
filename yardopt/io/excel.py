"""A plan as an Excel workbook: the schedule, each crane's work order, the KPIs.

Written with openpyxl (through pandas) into memory and then atomically to the file,
so a workbook is never left half-written. Clock times are written as Excel
date-times in the instance's own time zone (Excel has none). Every text is a text cell,
never a formula, whatever it begins with (a container ``=HYPERLINK(...)``); what no
workbook holds (a NUL in a move's field) is written as its escape
(:func:`yardopt.io.cells.workbook_text`), so writing never fails on a plan's texts.
Sheet names follow Excel's rules (:func:`sheet_names`).
"""

from __future__ import annotations

import io
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from yardopt.formatting import printed_orders, shown_late
from yardopt.io.atomic import atomic_write
from yardopt.io.cells import workbook_frame
from yardopt.tables import kpi_table, work_orders

if TYPE_CHECKING:
    from yardopt.model import Instance
    from yardopt.result import Result

#: Characters Excel does not allow in a sheet name (and what no workbook holds).
_BAD_SHEET = re.compile(r"[\[\]:*?/\\\x00-\x1f\x7f\ud800-\udfff\ufffe\uffff]")
#: The longest sheet name Excel takes.
SHEET_NAME_LIMIT = 31
#: A sheet name Excel keeps for itself (in any case).
RESERVED_SHEET = "history"


def sheet_name(name: str) -> str:
    """``name`` as Excel takes a sheet's: none of ``[]:*?/\\`` or control characters
    (each becomes ``_``), at most 31 characters, no apostrophe first or last (taken
    off), not ``History`` in any case (``History_``), not empty (``crane``)."""
    text = _BAD_SHEET.sub("_", name)[:SHEET_NAME_LIMIT].strip("'") or "crane"
    if text.lower() == RESERVED_SHEET:
        text += "_"
    return text


def sheet_names(names: list[str], taken: set[str]) -> list[str]:
    """Each name as a sheet's (:func:`sheet_name`), unique ignoring case among
    themselves and ``taken``: a repeat gets `` (2)``, `` (3)``... within 31 characters."""
    out = []
    used = {t.lower() for t in taken}
    for name in names:
        base = sheet_name(name)
        candidate, n = base, 1
        while candidate.lower() in used:
            n += 1
            suffix = f" ({n})"
            candidate = base[: SHEET_NAME_LIMIT - len(suffix)] + suffix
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
    names = sheet_names(list(orders), {"schedule", "KPIs"})
    sheets = {
        "schedule": _local(result.schedule),
        **{n: _order_sheet(o) for n, o in zip(names, orders.values(), strict=True)},
        "KPIs": kpi_frame(result),
    }
    buffer = io.BytesIO()
    with pd.ExcelWriter(buffer, engine="openpyxl") as writer:
        for name, frame in sheets.items():
            workbook_frame(frame).to_excel(writer, sheet_name=name, index=False)
        for sheet in writer.sheets.values():
            sheet.freeze_panes = "A2"  # the header row stays in view
            _texts_as_text(sheet)
    return buffer.getvalue()


def _texts_as_text(sheet: Any) -> None:
    """Every text cell of an openpyxl ``sheet`` typed as text: openpyxl makes a text
    beginning with ``=`` a formula, which a spreadsheet would run (``=HYPERLINK``,
    ``=cmd|...``); yardopt writes no formula of its own."""
    for row in sheet.iter_rows():
        for cell in row:
            if cell.data_type == "f":
                cell.data_type = "s"


def write_workbook(path: str | Path, result: Result, instance: Instance | None = None) -> None:
    """Write :func:`workbook_bytes` atomically to ``path``."""
    atomic_write(path, workbook_bytes(result, instance))
