"""Text cells a spreadsheet would run, made inert: in CSV files by an apostrophe that
reading takes off again, in workbooks by typing every cell.

A spreadsheet opening a CSV file evaluates a cell beginning with ``=``, ``+``, ``-`` or
``@`` as a formula (``=HYPERLINK("http://x","y")``, ``=cmd|' /C calc'!A0``), and some do
so for one beginning with a tab or a carriage return. As OWASP advises (CSV
injection), such a text cell is written with an apostrophe in front, which the
spreadsheet shows as text. So that yardopt reads its own files back exactly, a text
cell that itself begins with an apostrophe gets one more, and reading takes one
leading apostrophe off each text cell (:func:`restore`): writing then reading gives
back every text. Numbers stay numbers, and a text that is a plain number (a container
``-12``) is left as it is: a spreadsheet reads it as a number, never as a formula. A
file holding a carriage return inside a cell ends its lines in ``\\r\\n`` (RFC 4180),
so that the cell is quoted and read back whole; others end them in ``\\n``.

A workbook has typed cells: every text is a text cell (never a formula, whatever it
begins with), so it needs no apostrophe. What a workbook cannot hold at all is
replaced (:func:`workbook_text`): a control character other than tab, line feed and
carriage return is written as its escape (``\\x00``), a carriage return as a line feed,
and a text longer than Excel's 32,767 characters is cut there.
"""

from __future__ import annotations

import io
import re
from collections.abc import Callable

import pandas as pd

#: What a formula begins with (OWASP's list): such a text is written after ``'``.
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")
#: The escape put before it, doubled where a text begins with it.
QUOTE = "'"
#: A text that is a plain decimal number: a spreadsheet reads it as the number.
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
#: Characters no workbook holds (XML 1.0 and openpyxl refuse them).
_NOT_IN_WORKBOOK = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")
#: Half a surrogate pair cannot be UTF-8 (a JSON file's ``"\ud800"``).
_SURROGATE = re.compile(r"[\ud800-\udfff]")
#: The most characters an Excel cell holds.
EXCEL_CELL_LIMIT = 32_767


def neutralise(text: str) -> str:
    """``text`` as a CSV cell no spreadsheet evaluates: ``'`` in front of a text that
    begins like a formula, or with ``'`` itself (:func:`restore` undoes it)."""
    if text.startswith(QUOTE):
        return QUOTE + text
    if text.startswith(FORMULA_STARTS) and not _NUMBER.fullmatch(text):
        return QUOTE + text
    return text


def restore(text: str) -> str:
    """A cell's text as it was before :func:`neutralise`: one leading ``'`` taken off."""
    return text[1:] if text.startswith(QUOTE) else text


def _is_text_column(column: pd.Series) -> bool:
    """Whether ``column`` may hold text: object, string or categorical."""
    dtype = column.dtype
    if isinstance(dtype, pd.CategoricalDtype):
        return True
    return bool(pd.api.types.is_object_dtype(dtype) or pd.api.types.is_string_dtype(dtype))


def _mapped(column: pd.Series, cell: Callable[[str], str]) -> pd.Series:
    """``column`` as plain objects with each text through ``cell`` (blanks kept)."""
    return column.astype(object).map(lambda v: cell(v) if isinstance(v, str) else v)


def neutral_frame(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with every text cell and column name passed through :func:`neutralise`
    (numbers, times and blanks as they are; an empty column name as ``'``)."""
    out = frame.copy()
    for index in range(frame.shape[1]):
        column = frame.iloc[:, index]
        if _is_text_column(column):
            out.isetitem(index, _mapped(column, neutralise))
    out.columns = [_neutral_name(c) for c in frame.columns]
    return out


def _neutral_name(name: object) -> object:
    """A column name as written: neutralised, and an empty one as ``'`` (a reader
    would call a blank header cell ``Unnamed: 3``)."""
    if not isinstance(name, str):
        return name
    return neutralise(name) or QUOTE


def restored_names(columns: pd.Index) -> list[str]:
    """Column names read from a file, each through :func:`restore`."""
    return [restore(c) if isinstance(c, str) else c for c in columns]


def restored_frame(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` read back: column names and the text cells of text columns through
    :func:`restore` (numbers untouched)."""
    out = frame.copy()
    for index in range(frame.shape[1]):
        column = frame.iloc[:, index]
        if _is_text_column(column):
            out.isetitem(index, _mapped(column, restore))
    out.columns = restored_names(frame.columns)
    return out


def csv_text(frame: pd.DataFrame) -> str:
    """``frame`` as CSV text without its index, text cells neutralised
    (:func:`neutral_frame`); lines end in ``\\r\\n`` where a cell holds a carriage
    return (it is then quoted), else in ``\\n``. Half surrogate pairs, which no UTF-8
    file holds, become U+FFFD."""
    neutral = neutral_frame(frame)
    texts = [str(c) for c in neutral.columns]
    for index in range(neutral.shape[1]):
        column = neutral.iloc[:, index]
        if _is_text_column(column):
            texts.extend(v for v in column if isinstance(v, str))
    ending = "\r\n" if any("\r" in t for t in texts) else "\n"
    buffer = io.StringIO()
    neutral.to_csv(buffer, index=False, lineterminator=ending)
    return _SURROGATE.sub("\ufffd", buffer.getvalue())


def workbook_text(text: str) -> str:
    """``text`` as a workbook can hold it: control characters (but tab, line feed and
    carriage return), half surrogate pairs and the non-characters U+FFFE and U+FFFF as
    escapes (``\\x00``), a carriage return as a line feed (the workbook's XML would read
    it so), at most :data:`EXCEL_CELL_LIMIT` characters."""
    clean = _NOT_IN_WORKBOOK.sub(_escape, text).replace("\r\n", "\n").replace("\r", "\n")
    return clean[:EXCEL_CELL_LIMIT]


def _escape(match: re.Match[str]) -> str:
    code = ord(match.group())
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def workbook_frame(frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` with every text cell and column name through :func:`workbook_text`."""
    out = frame.copy()
    for index in range(frame.shape[1]):
        column = frame.iloc[:, index]
        if _is_text_column(column):
            out.isetitem(index, _mapped(column, workbook_text))
    out.columns = [workbook_text(c) if isinstance(c, str) else c for c in frame.columns]
    return out


__all__ = [
    "EXCEL_CELL_LIMIT",
    "FORMULA_STARTS",
    "csv_text",
    "neutral_frame",
    "neutralise",
    "restore",
    "restored_frame",
    "restored_names",
    "workbook_frame",
    "workbook_text",
]
