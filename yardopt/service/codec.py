"""Plans as stored: a schedule or trajectory table as compressed JSON, read back exactly.

Each column keeps its values and its kind (text, whole number, number), so a move id
``"00123"`` stays text and every float is the same float (JSON writes the shortest
text that reads back as the same double); missing values are ``null``. A day's plan
of 804 moves is about 80 kB stored.
"""

from __future__ import annotations

import json
import math
import zlib
from typing import Any

import numpy as np
import pandas as pd

#: How a column is kept: its values as text, whole numbers or floats.
KINDS = ("text", "int", "float")


def encode(frame: pd.DataFrame) -> bytes:
    """``frame`` as compressed JSON (:func:`decode` reads it back)."""
    columns = []
    for name in frame.columns:
        values = frame[name]
        cells: list[Any]
        if pd.api.types.is_bool_dtype(values) or pd.api.types.is_integer_dtype(values):
            kind, cells = "int", [int(v) for v in values]
        elif pd.api.types.is_float_dtype(values):
            kind = "float"
            cells = [None if math.isnan(v) else float(v) for v in values.to_numpy(float)]
        else:
            kind = "text"
            cells = [None if _missing(v) else str(v) for v in values]
        columns.append({"name": str(name), "kind": kind, "values": cells})
    text = json.dumps({"rows": len(frame), "columns": columns}, allow_nan=False)
    return zlib.compress(text.encode(), 6)


def _missing(value: Any) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value)) or value is pd.NA


def decode(blob: bytes) -> pd.DataFrame:
    """The table :func:`encode` stored."""
    data = json.loads(zlib.decompress(blob))
    out: dict[str, Any] = {}
    for column in data["columns"]:
        kind, values = column["kind"], column["values"]
        if kind == "int":
            out[column["name"]] = np.array(values, dtype=np.int64)
        elif kind == "float":
            out[column["name"]] = np.array([np.nan if v is None else v for v in values], float)
        else:
            out[column["name"]] = pd.Series(values, dtype=object if not values else None)
    return pd.DataFrame(out, index=pd.RangeIndex(int(data["rows"])))


__all__ = ["KINDS", "decode", "encode"]
