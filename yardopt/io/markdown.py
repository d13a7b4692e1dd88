"""Markdown tables from DataFrames (for benchmark reports), without extra dependencies."""

from __future__ import annotations

import pandas as pd


def markdown_table(frame: pd.DataFrame, *, index: bool = False, digits: int = 3) -> str:
    """A GitHub-flavoured Markdown table; numbers right-aligned, floats to ``digits``."""
    if index:
        frame = frame.reset_index()

    def cell(value: object) -> str:
        if isinstance(value, float):
            return f"{value:,.{digits}f}".rstrip("0").rstrip(".") if value == value else ""
        return str(value).replace("|", "\\|")

    numeric = [
        pd.api.types.is_numeric_dtype(frame[c]) and not pd.api.types.is_bool_dtype(frame[c])
        for c in frame.columns
    ]
    lines = [
        "| " + " | ".join(map(str, frame.columns)) + " |",
        "|" + "|".join("---:" if n else "---" for n in numeric) + "|",
    ]
    lines += [
        "| " + " | ".join(cell(v) for v in row) + " |" for row in frame.itertuples(index=False)
    ]
    return "\n".join(lines)
