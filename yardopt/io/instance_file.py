"""Reading and writing yardopt instance files (YAML or JSON, plus CSV task lists).

The format is documented field by field in ``docs/instance-format.md``.
Unknown fields are errors (a mistyped ``relase`` must not pass silently);
free-form notes belong under ``metadata``.
"""

from __future__ import annotations

import csv
import datetime as dt
import io
import json
import re
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from yardopt.errors import ModelError
from yardopt.io.atomic import atomic_write, regular_file
from yardopt.model import (
    AxisLimits,
    Block,
    Crane,
    Flatcar,
    HoistLimits,
    Instance,
    Lane,
    Move,
    Place,
    Reach,
    Slot,
    Terminal,
    Track,
    Train,
    clock,
    default_reach,
)

FORMAT = "yardopt/1"
#: The units every instance is in; a file may state them and must then agree.
UNITS = {
    "length": "m",
    "time": "s",
    "speed": "m/s",
    "acceleration": "m/s^2",
    "mass": "t",
    "angle": "deg",
}
MOVE_COLUMNS = (
    "id",
    "container",
    "from",
    "to",
    "size_ft",
    "weight",
    "release",
    "due",
    "truck",
    "cranes",
    "not_before",
)

#: Moves CSV columns ``meta.<name>`` hold the move's own fields (``Move.metadata``).
META = "meta."

Reader = Callable[[Any, str], Any]


# ------------------------------------------------------------------ field readers


def _mapping(
    value: Any, path: str, required: tuple[str, ...], optional: tuple[str, ...] = ()
) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise ModelError(path, f"must be a mapping, got {type(value).__name__}")
    allowed = set(required) | set(optional)
    for key in value:
        if key not in allowed:
            raise ModelError(
                f"{path}.{key}" if path else str(key),
                f"unknown field (allowed: {', '.join(sorted(allowed))})",
            )
    for key in required:
        if key not in value or value[key] is None:
            raise ModelError(f"{path}.{key}" if path else key, "is required")
    return dict(value)


def _number(value: Any, path: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(path, f"must be a number, got {value!r}")
    return float(value)


def _integer(value: Any, path: str) -> int:
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ModelError(path, f"must be a whole number, got {value!r}")
    return value


def _text(value: Any, path: str) -> str:
    if isinstance(value, bool) or not isinstance(value, str | int | float):
        raise ModelError(path, f"must be a text, got {value!r}")
    return str(value)


def _list(value: Any, path: str) -> list[Any]:
    if not isinstance(value, list):
        raise ModelError(path, f"must be a list, got {type(value).__name__}")
    return value


def _build(path: str, factory: Callable[..., Any], **kwargs: Any) -> Any:
    try:
        return factory(**kwargs)
    except ModelError as err:
        raise err.within(path) from None


def _range(value: Any, path: str) -> tuple[float, float]:
    pair = _list(value, path)
    if len(pair) != 2:
        raise ModelError(path, f"must be [min, max], got {value!r}")
    return _number(pair[0], f"{path}[0]"), _number(pair[1], f"{path}[1]")


# ------------------------------------------------------------------ sections


def _terminal(data: Any, start: dt.datetime | None = None) -> Terminal:
    t = _mapping(
        data,
        "terminal",
        ("rails_length",),
        ("tracks", "lanes", "blocks", "container_height", "safety_distance", "trains"),
    )
    tracks = []
    for ti, raw in enumerate(_list(t.get("tracks", []), "terminal.tracks")):
        p = f"terminal.tracks[{ti}]"
        tr = _mapping(raw, p, ("id", "y"), ("deck_height", "flatcars"))
        cars = []
        for fi, rc in enumerate(_list(tr.get("flatcars", []), f"{p}.flatcars")):
            cars.append(_flatcar(rc, f"{p}.flatcars[{fi}]"))
        optional = {"deck_height": _number(tr["deck_height"], f"{p}.deck_height")} if (
            "deck_height" in tr
        ) else {}  # fmt: skip
        tracks.append(
            _build(
                p,
                Track,
                id=_text(tr["id"], f"{p}.id"),
                y=_number(tr["y"], f"{p}.y"),
                flatcars=tuple(cars),
                **optional,
            )
        )
    lanes = []
    for li, raw in enumerate(_list(t.get("lanes", []), "terminal.lanes")):
        p = f"terminal.lanes[{li}]"
        ln = _mapping(raw, p, ("id", "y"), ("chassis_height",))
        optional = (
            {"chassis_height": _number(ln["chassis_height"], f"{p}.chassis_height")}
            if "chassis_height" in ln
            else {}
        )
        lanes.append(
            _build(p, Lane, id=_text(ln["id"], f"{p}.id"), y=_number(ln["y"], f"{p}.y"), **optional)
        )
    blocks = []
    for bi, raw in enumerate(_list(t.get("blocks", []), "terminal.blocks")):
        p = f"terminal.blocks[{bi}]"
        bl = _mapping(
            raw,
            p,
            ("id", "x", "y", "bays", "rows", "tiers"),
            ("bay_pitch", "row_pitch", "tier_height", "ground_height"),
        )
        kwargs: dict[str, Any] = {"id": _text(bl.pop("id"), f"{p}.id")}
        for key in ("bays", "rows", "tiers"):
            kwargs[key] = _integer(bl.pop(key), f"{p}.{key}")
        kwargs.update({k: _number(v, f"{p}.{k}") for k, v in bl.items()})
        blocks.append(_build(p, Block, **kwargs))
    trains = []
    for ti, raw in enumerate(_list(t.get("trains", []), "terminal.trains")):
        p = f"terminal.trains[{ti}]"
        tn = _mapping(raw, p, ("id", "track", "arrival", "departure"))
        trains.append(
            _build(
                p,
                Train,
                id=_text(tn["id"], f"{p}.id"),
                track=_text(tn["track"], f"{p}.track"),
                arrival=clock.seconds(tn["arrival"], f"{p}.arrival", start),
                departure=clock.seconds(tn["departure"], f"{p}.departure", start),
            )
        )
    extra: dict[str, Any] = {"trains": tuple(trains)}
    if "container_height" in t:
        extra["container_height"] = _number(t["container_height"], "terminal.container_height")
    if "safety_distance" in t:
        extra["safety_distance"] = _number(t["safety_distance"], "terminal.safety_distance")
    return _build(
        "terminal",
        Terminal,
        rails_length=_number(t["rails_length"], "terminal.rails_length"),
        tracks=tuple(tracks),
        lanes=tuple(lanes),
        blocks=tuple(blocks),
        **extra,
    )


def _flatcar(raw: Any, p: str) -> Flatcar:
    fc = _mapping(raw, p, ("id", "x", "length", "slots"), ("train",))
    length = _number(fc["length"], f"{p}.length")
    slots_raw = fc["slots"]
    if isinstance(slots_raw, Mapping):
        slots = tuple(
            _build(
                f"{p}.slots.{k}",
                Slot,
                id=_text(k, f"{p}.slots"),
                offset=_number(v, f"{p}.slots.{k}"),
            )
            for k, v in slots_raw.items()
        )
    else:
        names = [_text(s, f"{p}.slots[{i}]") for i, s in enumerate(_list(slots_raw, f"{p}.slots"))]
        # a list of names spreads the slots evenly, each centred in its share of the deck
        slots = tuple(
            _build(f"{p}.slots[{i}]", Slot, id=s, offset=(i + 0.5) * length / len(names))
            for i, s in enumerate(names)
        )
    return _build(
        p,
        Flatcar,
        id=_text(fc["id"], f"{p}.id"),
        x=_number(fc["x"], f"{p}.x"),
        length=length,
        slots=slots,
        train=_text(fc["train"], f"{p}.train") if fc.get("train") is not None else None,
    )


_CRANE_OPTIONAL = (
    "reach",
    "lock_time",
    "unlock_time",
    "swing_limit_deg",
    "residual_swing_deg",
    "motion",
    "capacity",
    "trolley_mass",
    "spreader_mass",
    "cable_length",
    "payload_offset",
    "empty_swing_limit_deg",
)


def _crane(raw: Any, p: str, terminal: Terminal) -> Crane:
    c = _mapping(
        raw, p, ("id", "start", "gantry", "trolley", "hoist", "travel_height"), _CRANE_OPTIONAL
    )
    st = _mapping(c["start"], f"{p}.start", ("x", "y"), ("z",))
    travel_height = _number(c["travel_height"], f"{p}.travel_height")
    start = (
        _number(st["x"], f"{p}.start.x"),
        _number(st["y"], f"{p}.start.y"),
        _number(st.get("z", travel_height), f"{p}.start.z"),
    )
    axes = {}
    for axis in ("gantry", "trolley"):
        a = _mapping(c[axis], f"{p}.{axis}", ("speed", "acceleration"))
        axes[axis] = _build(
            f"{p}.{axis}",
            AxisLimits,
            speed=_number(a["speed"], f"{p}.{axis}.speed"),
            acceleration=_number(a["acceleration"], f"{p}.{axis}.acceleration"),
        )
    h = _mapping(c["hoist"], f"{p}.hoist", ("speed_loaded", "speed_empty", "acceleration"))
    hoist = _build(
        f"{p}.hoist", HoistLimits, **{k: _number(v, f"{p}.hoist.{k}") for k, v in h.items()}
    )
    if "reach" in c:
        r = _mapping(c["reach"], f"{p}.reach", ("x", "y"))
        xr, yr = _range(r["x"], f"{p}.reach.x"), _range(r["y"], f"{p}.reach.y")
        reach = _build(f"{p}.reach", Reach, x_min=xr[0], x_max=xr[1], y_min=yr[0], y_max=yr[1])
    else:
        reach = _build(f"{p}.reach", default_reach, terminal=terminal, start_y=start[1])
    options: dict[str, Any] = {}
    for key in _CRANE_OPTIONAL[1:]:
        if key in c:
            options[key] = (
                _text(c[key], f"{p}.{key}") if key == "motion" else _number(c[key], f"{p}.{key}")
            )
    return _build(
        p,
        Crane,
        id=_text(c["id"], f"{p}.id"),
        start=start,
        gantry=axes["gantry"],
        trolley=axes["trolley"],
        hoist=hoist,
        reach=reach,
        travel_height=travel_height,
        **options,
    )


def _place(value: Any, path: str) -> Place:
    try:
        if isinstance(value, str):
            return Place.parse(value)
        if isinstance(value, Mapping):
            return Place.from_mapping(dict(value))
    except ModelError as err:
        raise err.within(path) from None
    raise ModelError(path, f"must be a place like 'flatcar W07 slot A', got {value!r}")


def parse_move(raw: Mapping[str, Any], path: str, start: dt.datetime | None = None) -> Move:
    """A move from its mapping (the fields of an instance file's ``moves`` entry);
    errors name ``path``; clock times are read against ``start``."""
    return _move(raw, path, start)


#: Move fields holding a time (seconds, or a clock time against the instance's start).
TIME_FIELDS = ("release", "due", "not_before")


def _move(raw: Mapping[str, Any], p: str, start: dt.datetime | None = None) -> Move:
    m = _mapping(
        raw,
        p,
        ("id", "container", "from", "to"),
        ("size_ft", "weight", "release", "due", "truck", "cranes", "not_before", "metadata"),
    )
    options: dict[str, Any] = {}
    if m.get("size_ft") is not None:
        options["size_ft"] = _integer(m["size_ft"], f"{p}.size_ft")
    if m.get("weight") is not None:
        options["weight"] = _number(m["weight"], f"{p}.weight")
    for key in TIME_FIELDS:
        if m.get(key) is not None:
            options[key] = clock.seconds(m[key], f"{p}.{key}", start)
    if m.get("truck") is not None:
        options["truck"] = _text(m["truck"], f"{p}.truck")
    if m.get("metadata") is not None:
        meta = m["metadata"]
        if not isinstance(meta, Mapping):
            raise ModelError(f"{p}.metadata", "must be a mapping of field: text")
        options["metadata"] = tuple(
            (str(k), "" if v is None else _text(v, f"{p}.metadata.{k}")) for k, v in meta.items()
        )
    if m.get("cranes") is not None:
        cranes = m["cranes"]
        if isinstance(cranes, str):  # "RMG1 RMG2", as a CSV cell holds it
            cranes = cranes.split()
        if not isinstance(cranes, list) or not cranes:
            raise ModelError(f"{p}.cranes", "must be a list of crane ids")
        options["cranes"] = tuple(_text(c, f"{p}.cranes") for c in cranes)
    return _build(
        p,
        Move,
        id=_text(m["id"], f"{p}.id"),
        container=_text(m["container"], f"{p}.container"),
        origin=_place(m["from"], f"{p}.from"),
        destination=_place(m["to"], f"{p}.to"),
        **options,
    )


def _inside(base: Path, relative: Path) -> Path:
    """The moves file, which must lie in the instance's folder or below it: an instance
    file from elsewhere must not make yardopt read (and quote in its errors) any file
    the user can read, such as ``/proc/self/environ`` or ``../../secrets``."""
    path = base / relative
    if not path.resolve().is_relative_to(base.resolve()):
        raise ModelError(
            "moves_csv",
            "must name a file in the instance's folder or below it (copy the CSV there)",
        )
    return path


def _whole_rows(path: Path) -> None:
    """Every row as long as the header: a file cut mid-row (a copy interrupted) would
    otherwise load with the last move's cells missing, defaulted without a word."""
    with path.open(newline="", encoding="utf-8") as handle:
        rows = csv.reader(handle)
        header = next(rows, None)
        for number, row in enumerate(rows, start=2):
            if row and header is not None and len(row) != len(header):
                raise ModelError(
                    f"row {number}",
                    f"has {len(row)} cells, the header {len(header)} (a line cut short?)",
                    str(path),
                )


def _csv_moves(path: Path, start: dt.datetime | None = None) -> list[Move]:
    if path.exists():
        regular_file(path, "moves_csv")
    try:
        _whole_rows(path)
        frame = pd.read_csv(path, dtype=str, keep_default_na=False, skipinitialspace=True)
    except FileNotFoundError:
        raise ModelError("moves_csv", f"file {path} does not exist") from None
    except pd.errors.EmptyDataError:
        raise ModelError("", "is empty (a header row and one move a row)", str(path)) from None
    except (pd.errors.ParserError, UnicodeDecodeError, csv.Error) as err:
        raise ModelError("", f"not a readable CSV file: {err}".splitlines()[0], str(path)) from None
    unknown = [c for c in frame.columns if c not in MOVE_COLUMNS and not c.startswith(META)]
    if unknown:
        raise ModelError(
            unknown[0],
            f"unknown column (allowed: {', '.join(MOVE_COLUMNS)}, and {META}<name> for your "
            "own fields)",
            str(path),
        )
    moves = []
    for row_no, row in enumerate(frame.to_dict("records")):
        raw: dict[str, Any] = {}
        meta = {k[len(META) :]: v.strip() for k, v in row.items() if k.startswith(META)}
        if meta:
            raw["metadata"] = meta
        for key, cell in row.items():
            cell = cell.strip()
            if not cell or key.startswith(META):
                continue
            if key in ("size_ft", "weight"):
                try:
                    raw[key] = float(cell)
                except ValueError:
                    raise ModelError(
                        f"row {row_no + 2}.{key}", f"must be a number, got {cell!r}", str(path)
                    ) from None
            else:
                raw[key] = cell
        try:
            moves.append(_move(raw, f"row {row_no + 2}", start))
        except ModelError as err:
            raise err.in_file(str(path)) from None
    return moves


# ------------------------------------------------------------------ public API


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
    top = _mapping(
        data,
        "",
        ("terminal", "cranes"),
        (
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
        ),
    )
    if "format" in top and top["format"] != FORMAT:
        raise ModelError("format", f"unknown format {top['format']!r} (this is {FORMAT})")
    for key, unit in _mapping(top.get("units", {}), "units", (), tuple(UNITS)).items():
        if unit != UNITS[key]:
            raise ModelError(f"units.{key}", f"yardopt works in {UNITS[key]}, got {unit!r}")
    start = clock.start_of(top)
    terminal = _terminal(top["terminal"], start)
    cranes = tuple(
        _crane(c, f"cranes[{i}]", terminal) for i, c in enumerate(_list(top["cranes"], "cranes"))
    )
    moves = [
        _move(m, f"moves[{i}]", start) for i, m in enumerate(_list(top.get("moves", []), "moves"))
    ]
    if top.get("moves_csv") is not None:
        csv_path = Path(_text(top["moves_csv"], "moves_csv"))
        moves += _csv_moves(_inside((base or Path(".")), csv_path), start)
    if "moves" not in top and "moves_csv" not in top:
        raise ModelError("moves", "is required (or moves_csv)")
    assumptions = tuple(
        _text(a, f"assumptions[{i}]")
        for i, a in enumerate(_list(top.get("assumptions", []), "assumptions"))
    )
    metadata = top.get("metadata") or {}
    if not isinstance(metadata, Mapping):
        raise ModelError("metadata", "must be a mapping")
    best = top.get("best_known")
    return Instance(
        name=_text(top.get("name", name), "name"),
        terminal=terminal,
        cranes=cranes,
        moves=tuple(moves),
        description=_text(top.get("description", ""), "description"),
        assumptions=assumptions,
        best_known=None if best is None else _number(best, "best_known"),
        metadata=dict(metadata),
        start=start,
    )


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # type: ignore[misc]
    """The safe loader, in C where libyaml is there (five times faster on a big day's
    file than the pure-Python one), refusing a key given twice in one mapping (YAML
    would keep the last silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if isinstance(key, str | int | float | bool):
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"key {key!r} given twice", key_node.start_mark
                    )
                seen.add(key)
        return super().construct_mapping(node, deep)


def _load_yaml(text: str) -> Any:
    loader = _Loader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"key {key!r} given twice")
        out[key] = value
    return out


def read_instance(path: str | Path) -> Instance:
    """Read and validate an instance file (``.yaml``, ``.yml`` or ``.json``).

    Raises
    ------
    ModelError
        With a one-line message naming the file, the field and the problem.
    """
    path = regular_file(path)
    data = load_document(path)
    try:
        return parse_instance(data, base=path.parent, name=path.stem)
    except ModelError as err:
        raise (err if err.source else err.in_file(str(path))) from None


def load_document(path: str | Path) -> Any:
    """A YAML or JSON file's contents (by suffix), with the checks instance files get:
    no key given twice, no nesting too deep; errors are one line naming the file."""
    path = regular_file(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelError("", "no such file", str(path)) from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as err:
        raise ModelError("", f"cannot read: {err.__class__.__name__}", str(path)) from None
    try:
        if path.suffix.lower() == ".json":
            data = json.loads(text, object_pairs_hook=_unique_keys)
        else:
            data = _load_yaml(text)
    except json.JSONDecodeError as err:
        raise ModelError("", f"not valid JSON: line {err.lineno}: {err.msg}", str(path)) from None
    except ValueError as err:  # a duplicate key (JSON)
        raise ModelError("", f"not valid JSON: {err}", str(path)) from None
    except RecursionError:
        raise ModelError("", "nested too deeply to be an instance", str(path)) from None
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f"line {mark.line + 1}: " if mark is not None else ""
        what = getattr(err, "problem", None) or "syntax error"
        raise ModelError("", f"not valid YAML: {where}{what}", str(path)) from None
    return data


# ------------------------------------------------------------------ writing


def _place_out(place: Place) -> str:
    return place.label


def _num(value: float) -> float | int:
    return int(value) if float(value).is_integer() and abs(value) < 1e15 else round(value, 6)


def instance_to_dict(instance: Instance, *, moves_csv: str | None = None) -> dict[str, Any]:
    """The canonical mapping for an instance (what :func:`write_instance` writes)."""
    if instance.work_orders or any(c.hold is not None for c in instance.cranes):
        raise ModelError(
            "cranes.hold",
            "a re-planning state (cranes still busy, work orders) is not written to "
            "instance files: write the day, and re-plan it with yardopt replan",
        )
    t = instance.terminal
    terminal: dict[str, Any] = {
        "rails_length": _num(t.rails_length),
        "container_height": _num(t.container_height),
    }
    if t.safety_distance is not None:
        terminal["safety_distance"] = _num(t.safety_distance)
    terminal["tracks"] = [
        {
            "id": tr.id,
            "y": _num(tr.y),
            "deck_height": _num(tr.deck_height),
            "flatcars": [
                {
                    "id": f.id,
                    "x": _num(f.x),
                    "length": _num(f.length),
                    "slots": {s.id: _num(s.offset) for s in f.slots},
                    **({"train": f.train} if f.train is not None else {}),
                }
                for f in tr.flatcars
            ],
        }
        for tr in t.tracks
    ]
    if t.trains:
        terminal["trains"] = [
            {
                "id": tn.id,
                "track": tn.track,
                "arrival": _num(tn.arrival),
                "departure": _num(tn.departure),
            }
            for tn in t.trains
        ]
    terminal["lanes"] = [
        {"id": ln.id, "y": _num(ln.y), "chassis_height": _num(ln.chassis_height)} for ln in t.lanes
    ]
    terminal["blocks"] = [
        {
            "id": b.id,
            "x": _num(b.x),
            "y": _num(b.y),
            "bays": b.bays,
            "rows": b.rows,
            "tiers": b.tiers,
            "bay_pitch": _num(b.bay_pitch),
            "row_pitch": _num(b.row_pitch),
            "tier_height": _num(b.tier_height),
            "ground_height": _num(b.ground_height),
        }
        for b in t.blocks
    ]
    cranes = []
    for c in instance.cranes:
        cranes.append(
            {
                "id": c.id,
                "start": dict(zip("xyz", map(_num, c.start), strict=True)),
                "gantry": {
                    "speed": _num(c.gantry.speed),
                    "acceleration": _num(c.gantry.acceleration),
                },
                "trolley": {
                    "speed": _num(c.trolley.speed),
                    "acceleration": _num(c.trolley.acceleration),
                },
                "hoist": {
                    "speed_loaded": _num(c.hoist.speed_loaded),
                    "speed_empty": _num(c.hoist.speed_empty),
                    "acceleration": _num(c.hoist.acceleration),
                },
                "reach": {
                    "x": [_num(c.reach.x_min), _num(c.reach.x_max)],
                    "y": [_num(c.reach.y_min), _num(c.reach.y_max)],
                },
                "travel_height": _num(c.travel_height),
                "lock_time": _num(c.lock_time),
                "unlock_time": _num(c.unlock_time),
                "swing_limit_deg": _num(c.swing_limit_deg),
                "residual_swing_deg": _num(c.residual_swing_deg),
                "motion": c.motion,
                "capacity": _num(c.capacity),
                "trolley_mass": _num(c.trolley_mass),
                "spreader_mass": _num(c.spreader_mass),
                "cable_length": _num(c.cable_length),
                "payload_offset": _num(c.payload_offset),
            }
        )
        if c.empty_swing_limit_deg is not None:
            cranes[-1]["empty_swing_limit_deg"] = _num(c.empty_swing_limit_deg)
    out: dict[str, Any] = {
        "format": FORMAT,
        "name": instance.name,
        "description": instance.description,
        "units": dict(UNITS),
        "assumptions": list(instance.assumptions),
    }
    if instance.best_known is not None:
        out["best_known"] = _num(instance.best_known)
    if instance.start is not None:
        # times stay seconds from the start (exact); the start says when that is
        name = getattr(instance.start.tzinfo, "key", None)
        if name:
            out["start"] = clock.iso(instance.start.replace(tzinfo=None))
            out["timezone"] = name
        else:
            out["start"] = clock.iso(instance.start)
    out.update({"terminal": terminal, "cranes": cranes})
    if moves_csv is not None:
        out["moves_csv"] = moves_csv
    else:
        out["moves"] = [_move_out(m) for m in instance.moves]
    if instance.metadata:
        out["metadata"] = dict(instance.metadata)
    return out


def move_to_dict(move: Move) -> dict[str, Any]:
    """A move's fields as an instance file writes them (places as text)."""
    return _move_out(move)


def _move_out(m: Move) -> dict[str, Any]:
    row: dict[str, Any] = {
        "id": m.id,
        "container": m.container,
        "from": _place_out(m.origin),
        "to": _place_out(m.destination),
        "size_ft": m.size_ft,
        "weight": _num(m.weight),
    }
    for key in ("release", "due", "not_before"):
        if getattr(m, key) is not None:
            row[key] = _num(getattr(m, key))
    if m.truck is not None:
        row["truck"] = m.truck
    if m.cranes:
        row["cranes"] = " ".join(m.cranes)
    if m.metadata:
        row["metadata"] = dict(m.metadata)
    return row


class _FlowListDumper(yaml.SafeDumper):
    """Writes each move and flatcar on one line, the rest in block style."""


def _represent_dict(dumper: yaml.SafeDumper, data: dict[str, Any]) -> yaml.Node:
    def flat(value: Any) -> bool:
        return not isinstance(value, dict | list)

    small = all(
        flat(v) or (isinstance(v, dict) and all(map(flat, v.values()))) for v in data.values()
    )
    flow = small and len(data) <= 10 and len(str(data)) <= 240
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flow = all(not isinstance(v, dict | list | str) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_FlowListDumper.add_representer(dict, _represent_dict)
_FlowListDumper.add_representer(list, _represent_list)


def write_instance(instance: Instance, path: str | Path, *, moves_csv: bool = False) -> None:
    """Write an instance atomically; with ``moves_csv`` the moves go to a CSV beside it."""
    path = Path(path)
    csv_name = f"{path.stem}.moves.csv" if moves_csv else None
    data = instance_to_dict(instance, moves_csv=csv_name)
    if csv_name is not None:
        rows = []
        for move in instance.moves:
            row = _move_out(move)
            row.update({f"{META}{k}": v for k, v in row.pop("metadata", {}).items()})
            rows.append(row)
        extra = list(dict.fromkeys(k for row in rows for k in row if k.startswith(META)))
        frame = pd.DataFrame(rows, columns=[*MOVE_COLUMNS, *extra])
        buffer = io.StringIO()
        frame.to_csv(buffer, index=False)
        atomic_write(path.parent / csv_name, buffer.getvalue())
    if path.suffix.lower() == ".json":
        text = json.dumps(data, indent=1)
    else:
        text = yaml.dump(
            data, Dumper=_FlowListDumper, sort_keys=False, width=250, allow_unicode=True
        )
    atomic_write(path, text)
