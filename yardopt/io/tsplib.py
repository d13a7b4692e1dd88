"""TSPLIB 95 files: TSP and ATSP instances, TOUR files (Reinelt, ORSA J. Comput. 3(4) 1991).

Supported: ``EXPLICIT`` weights as ``FULL_MATRIX``, ``UPPER_ROW``, ``LOWER_ROW``,
``UPPER_DIAG_ROW``, ``LOWER_DIAG_ROW``; coordinates as ``EUC_2D``, ``CEIL_2D``,
``GEO`` and ``ATT`` with TSPLIB's rounding. Diagonal placeholders (9999,
100000000, ...) are ignored. Malformed files raise :class:`ModelError` naming
the file, the section and the problem.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from yardopt.errors import ModelError
from yardopt.io.atomic import atomic_write, regular_file
from yardopt.objectives import Objective
from yardopt.objectives import objective as resolve_objective
from yardopt.timing.problem import Problem

EXPLICIT_FORMATS = ("FULL_MATRIX", "UPPER_ROW", "LOWER_ROW", "UPPER_DIAG_ROW", "LOWER_DIAG_ROW")
COORD_TYPES = ("EUC_2D", "CEIL_2D", "GEO", "ATT")
SECTIONS = (
    "NODE_COORD_SECTION",
    "EDGE_WEIGHT_SECTION",
    "DISPLAY_DATA_SECTION",
    "TOUR_SECTION",
    "FIXED_EDGES_SECTION",
)


@dataclass(frozen=True, eq=False)
class TsplibInstance:
    """A parsed TSPLIB instance: its header and the full integer matrix."""

    name: str
    kind: str
    dimension: int
    matrix: np.ndarray
    comment: str = ""
    optimum: float | None = None

    def problem(self, objective: str | Objective | None = None) -> Problem:
        """The closed-tour :class:`Problem` solvers take; a TSPLIB file has one
        objective, ``tour`` (the default)."""
        problem = Problem.from_matrix(self.matrix, self.name, closed=True, optimum=self.optimum)
        if objective is not None and resolve_objective(objective).uses != {"tour"}:
            raise ModelError("objective", f"a TSPLIB file has one objective, tour, not {objective}")
        return problem


#: The most cities read: the matrix is dense (10,000 cities: 0.8 GB as int64).
MAX_DIMENSION = 10_000


def _split(path: Path) -> tuple[dict[str, str], dict[str, list[str]]]:
    regular_file(path)
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except FileNotFoundError:
        raise ModelError("", "no such file", str(path)) from None
    header: dict[str, str] = {}
    sections: dict[str, list[str]] = {}
    current: list[str] | None = None
    for raw in text.splitlines():
        line = raw.strip()
        if not line:
            continue
        if line == "EOF":
            break
        head = line.split(":")[0].split()
        word = head[0] if head else ""
        if word in SECTIONS:
            current = sections.setdefault(word, [])
            rest = line[len(word) :].strip().lstrip(":").strip()
            if rest:
                current.extend(rest.split())
            continue
        if ":" in line:  # data lines never hold a colon
            key, _, value = line.partition(":")
            header[key.strip().upper()] = value.strip()
            current = None
            continue
        if current is None:
            raise ModelError("", f"unexpected line {line[:40]!r} outside any section", str(path))
        current.extend(line.split())
    return header, sections


def _numeric(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _numbers(tokens: list[str], where: str, source: str) -> np.ndarray:
    try:
        return np.array([float(t) for t in tokens])
    except ValueError:
        bad = next(t for t in tokens if not _numeric(t))
        raise ModelError(where, f"non-numeric entry {bad!r}", source) from None


def _explicit(values: np.ndarray, fmt: str, n: int, source: str) -> np.ndarray:
    sizes = {
        "FULL_MATRIX": n * n,
        "UPPER_ROW": n * (n - 1) // 2,
        "LOWER_ROW": n * (n - 1) // 2,
        "UPPER_DIAG_ROW": n * (n + 1) // 2,
        "LOWER_DIAG_ROW": n * (n + 1) // 2,
    }
    need = sizes[fmt]
    if len(values) != need:
        what = "short" if len(values) < need else "long"
        raise ModelError(
            "EDGE_WEIGHT_SECTION",
            f"matrix too {what}: {len(values)} entries, {fmt} of dimension {n} needs {need}",
            source,
        )
    if fmt == "FULL_MATRIX":
        return values.reshape(n, n)
    matrix = np.zeros((n, n))
    if fmt == "UPPER_ROW":
        rows, cols = np.triu_indices(n, 1)
    elif fmt == "LOWER_ROW":
        rows, cols = np.tril_indices(n, -1)
    elif fmt == "UPPER_DIAG_ROW":
        rows, cols = np.triu_indices(n)
    else:
        rows, cols = np.tril_indices(n)
    # TSPLIB lists row by row; numpy's tri indices come row-major too
    matrix[rows, cols] = values
    matrix[cols, rows] = values
    return matrix


def _coordinates(values: np.ndarray, kind: str, n: int, source: str) -> np.ndarray:
    if len(values) != 3 * n:
        raise ModelError(
            "NODE_COORD_SECTION",
            f"expected {n} lines of 'id x y', got {len(values)} numbers",
            source,
        )
    table = values.reshape(n, 3)
    x, y = table[:, 1], table[:, 2]
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    if kind == "EUC_2D":
        return np.floor(np.sqrt(dx**2 + dy**2) + 0.5)
    if kind == "CEIL_2D":
        return np.ceil(np.sqrt(dx**2 + dy**2))
    if kind == "ATT":
        r = np.sqrt((dx**2 + dy**2) / 10.0)
        t = np.floor(r + 0.5)
        return np.where(t < r, t + 1, t)
    # GEO: degrees.minutes, truncated to whole degrees as in TSPLIB's reference code
    pi = 3.141592

    def radians(v: np.ndarray) -> np.ndarray:
        deg = np.trunc(v)
        return pi * (deg + 5.0 * (v - deg) / 3.0) / 180.0

    lat, lon = radians(x), radians(y)
    q1 = np.cos(lon[:, None] - lon[None, :])
    q2 = np.cos(lat[:, None] - lat[None, :])
    q3 = np.cos(lat[:, None] + lat[None, :])
    inner = np.clip(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0)
    return np.trunc(6378.388 * np.arccos(inner) + 1.0)


def read_tsplib(path: str | Path, *, optimum: float | None = None) -> TsplibInstance:
    """Read a TSPLIB ``.tsp`` or ``.atsp`` file into a full integer matrix.

    The optimum comes from ``optimum`` or, failing that, from an ``optima.csv``
    (columns name, n, optimum) beside the file.
    """
    path = Path(path)
    source = str(path)
    header, sections = _split(path)
    kind = header.get("TYPE", "").split()[0].upper() if header.get("TYPE") else ""
    if kind not in ("TSP", "ATSP"):
        raise ModelError("TYPE", f"unknown type {header.get('TYPE')!r} (TSP or ATSP)", source)
    try:
        n = int(header["DIMENSION"])
    except KeyError:
        raise ModelError("DIMENSION", "is required", source) from None
    except ValueError:
        raise ModelError(
            "DIMENSION", f"must be a whole number, got {header['DIMENSION']!r}", source
        ) from None
    if n < 2:
        raise ModelError("DIMENSION", f"must be at least 2, got {n}", source)
    if n > MAX_DIMENSION:
        raise ModelError(
            "DIMENSION",
            f"{n} is more than the {MAX_DIMENSION:,} cities a dense matrix serves here "
            f"({n * n * 8 / 2**30:.1f} GiB a matrix)",
            source,
        )
    weight_type = header.get("EDGE_WEIGHT_TYPE", "").upper()
    if weight_type == "EXPLICIT":
        fmt = header.get("EDGE_WEIGHT_FORMAT", "").upper()
        if fmt not in EXPLICIT_FORMATS:
            raise ModelError(
                "EDGE_WEIGHT_FORMAT",
                f"unsupported format {fmt!r} (one of {', '.join(EXPLICIT_FORMATS)})",
                source,
            )
        if "EDGE_WEIGHT_SECTION" not in sections:
            raise ModelError("EDGE_WEIGHT_SECTION", "is missing", source)
        values = _numbers(sections["EDGE_WEIGHT_SECTION"], "EDGE_WEIGHT_SECTION", source)
        fractional = values[np.isfinite(values) & (values != np.round(values))]
        if len(fractional):
            raise ModelError(
                "EDGE_WEIGHT_SECTION",
                f"entry {fractional[0]:g} is not a whole number (TSPLIB weights are integers)",
                source,
            )
        matrix = _explicit(values, fmt, n, source)
    elif weight_type in COORD_TYPES:
        if "NODE_COORD_SECTION" not in sections:
            raise ModelError("NODE_COORD_SECTION", "is missing", source)
        values = _numbers(sections["NODE_COORD_SECTION"], "NODE_COORD_SECTION", source)
        matrix = _coordinates(values, weight_type, n, source)
    else:
        raise ModelError(
            "EDGE_WEIGHT_TYPE",
            f"unsupported type {weight_type!r} (EXPLICIT or one of {', '.join(COORD_TYPES)})",
            source,
        )
    if kind == "ATSP" and weight_type != "EXPLICIT":
        raise ModelError("EDGE_WEIGHT_TYPE", "an ATSP needs an EXPLICIT matrix", source)
    if not np.isfinite(matrix).all():
        raise ModelError("EDGE_WEIGHT_SECTION", "weights must be finite numbers", source)
    if (matrix < 0).any():
        raise ModelError("EDGE_WEIGHT_SECTION", "negative weights are not supported", source)
    if matrix.max() >= 2**62 / n:  # a tour's length must fit in 64-bit integers
        raise ModelError(
            "EDGE_WEIGHT_SECTION",
            f"weight {matrix.max():g} is too large: a tour of {n} of them overflows",
            source,
        )
    matrix = np.asarray(matrix, dtype=np.int64)
    np.fill_diagonal(matrix, 0)  # TSPLIB diagonals hold placeholders
    name = header.get("NAME", path.stem).strip() or path.stem
    if optimum is None:
        optimum = known_optimum(path, name)
    return TsplibInstance(name, kind, n, matrix, header.get("COMMENT", ""), optimum)


def known_optimum(path: Path, name: str) -> float | None:
    """The optimum listed for ``name`` in an ``optima.csv`` beside ``path``, if any."""
    table = path.parent / "optima.csv"
    if not table.exists():
        return None
    with table.open(encoding="utf-8") as handle:
        rows = csv.DictReader(line for line in handle if not line.startswith("#"))
        for row in rows:
            if row.get("name", "").strip() in (name, path.stem):
                return float(row["optimum"])
    return None


def read_tour(path: str | Path) -> list[int]:
    """A TOUR file's nodes, 0-based."""
    path = Path(path)
    header, sections = _split(path)
    if "TOUR_SECTION" not in sections:
        raise ModelError("TOUR_SECTION", "is missing", str(path))
    values = _numbers(sections["TOUR_SECTION"], "TOUR_SECTION", str(path)).astype(int)
    nodes = list(values[: list(values).index(-1)] if -1 in values else values)
    n = int(header.get("DIMENSION", len(nodes)))
    if sorted(nodes) != list(range(1, n + 1)):
        raise ModelError("TOUR_SECTION", f"is not a permutation of 1..{n}", str(path))
    return [v - 1 for v in nodes]


def write_tour(path: str | Path, tour: list[int], *, name: str, comment: str = "") -> None:
    """Write a TOUR file (1-based nodes, closed by -1 and EOF), atomically."""
    lines = [f"NAME : {name}", "TYPE : TOUR"]
    if comment:
        lines.append(f"COMMENT : {comment}")
    lines += [
        f"DIMENSION : {len(tour)}",
        "TOUR_SECTION",
        *[str(v + 1) for v in tour],
        "-1",
        "EOF",
        "",
    ]
    atomic_write(path, "\n".join(lines))


def tour_cost(matrix: np.ndarray, tour: list[int]) -> int:
    """Closed-tour cost, computed plainly (an independent re-costing)."""
    return int(sum(matrix[tour[i], tour[(i + 1) % len(tour)]] for i in range(len(tour))))


def is_tsplib(path: str | Path) -> bool:
    """Whether a file looks like a TSPLIB instance (by suffix)."""
    return Path(path).suffix.lower() in (".tsp", ".atsp")


__all__ = [
    "TsplibInstance",
    "is_tsplib",
    "known_optimum",
    "read_tour",
    "read_tsplib",
    "tour_cost",
    "write_tour",
]
