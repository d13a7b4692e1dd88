"""An instance file read into an :class:`~yardopt.model.Instance`: its top-level fields,
its sections and its moves (listed, or in a moves CSV beside it)."""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from yardopt.errors import ModelError
from yardopt.io.atomic import regular_file
from yardopt.io.instance_file.document import collector_paused, load_document
from yardopt.io.instance_file.fields import FORMAT, UNITS, listed, mapping, number, text
from yardopt.io.instance_file.moves import inside, parse_move, read_moves_csv
from yardopt.io.instance_file.sections import read_crane, read_terminal
from yardopt.model import Instance, clock

_TOP_OPTIONAL = (
    "format",
    "name",
    "description",
    "units",
    "assumptions",
    "best_known",
    "moves",
    "moves_csv",
    "metadata",
    "start",
    "timezone",
)


def read_instance(path: str | Path) -> Instance:
    """Read and validate an instance file (``.yaml``, ``.yml`` or ``.json``).

    Raises
    ------
    ModelError
        With a one-line message naming the file, the field and the problem.
    """
    path = regular_file(path)
    with collector_paused():  # linear in the file's size (see collector_paused)
        data = load_document(path)
        try:
            return parse_instance(data, base=path.parent, name=path.stem)
        except ModelError as err:
            raise (err if err.source else err.in_file(str(path))) from None


def parse_instance(data: Any, *, base: Path | None = None, name: str = "instance") -> Instance:
    """Build an :class:`Instance` from the parsed YAML/JSON mapping.

    ``base`` is the folder ``moves_csv`` is relative to.
    """
    try:
        return _parse_instance(data, base, name)
    except ModelError as err:
        # the model says origin/destination; the file says from/to
        field = re.sub(r"\.origin\b", ".from", err.field)
        field = re.sub(r"\.destination\b", ".to", field)
        raise ModelError(field, err.problem, err.source) from None


def _parse_instance(data: Any, base: Path | None, name: str) -> Instance:
    top = mapping(data, "", ("terminal", "cranes"), _TOP_OPTIONAL)
    _check_format_and_units(top)
    start = clock.start_of(top)
    terminal = read_terminal(top["terminal"], start)
    cranes = tuple(
        read_crane(c, f"cranes[{i}]", terminal)
        for i, c in enumerate(listed(top["cranes"], "cranes"))
    )
    moves = [
        parse_move(m, f"moves[{i}]", start)
        for i, m in enumerate(listed(top.get("moves", []), "moves"))
    ]
    if top.get("moves_csv") is not None:
        csv_path = Path(text(top["moves_csv"], "moves_csv"))
        moves += read_moves_csv(inside((base or Path(".")), csv_path), start)
    if "moves" not in top and "moves_csv" not in top:
        raise ModelError("moves", "is required (or moves_csv)")
    assumptions = tuple(
        text(a, f"assumptions[{i}]")
        for i, a in enumerate(listed(top.get("assumptions", []), "assumptions"))
    )
    metadata = top.get("metadata") or {}
    if not isinstance(metadata, Mapping):
        raise ModelError("metadata", "must be a mapping")
    best = top.get("best_known")
    return Instance(
        name=text(top.get("name", name), "name"),
        terminal=terminal,
        cranes=cranes,
        moves=tuple(moves),
        description=text(top.get("description", ""), "description"),
        assumptions=assumptions,
        best_known=None if best is None else number(best, "best_known"),
        metadata=dict(metadata),
        start=start,
    )


def _check_format_and_units(top: dict[str, Any]) -> None:
    if "format" in top and top["format"] != FORMAT:
        raise ModelError("format", f"unknown format {top['format']!r} (this is {FORMAT})")
    for key, unit in mapping(top.get("units", {}), "units", (), tuple(UNITS)).items():
        if unit != UNITS[key]:
            raise ModelError(f"units.{key}", f"yardopt works in {UNITS[key]}, got {unit!r}")
