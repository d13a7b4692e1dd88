"""``mixed``: a train unloaded and loaded at once, with a yard block and trucks on both
sides of it."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from yardopt.errors import InvalidArgument
from yardopt.generate.equipment import (
    CRANE_ASSUMPTIONS,
    DOUBLE_WAGON,
    LARGER_DAYS,
    LONGEST_RAILS,
    SINGLE_WAGON,
    TRACK_PITCH,
    WAGON_GAP,
    add_rmg,
    container_id,
)
from yardopt.model import (
    Block,
    Flatcar,
    Instance,
    InstanceBuilder,
    Place,
    Reach,
    Terminal,
    Track,
)

WAGONS_PER_TRACK = 50
MAX_TRACKS = 8
#: The most moves :func:`mixed` draws. Eight tracks under rails of 10 km (the longest an
#: instance has) hold the train up to 6,150 to 6,350 moves, by the seed; up to here its
#: last wagons go onto a ninth track. A bigger day is :func:`~yardopt.generate.day`'s.
MIXED_MAX_MOVES = 6500
#: Free rails (m) before the train and beyond the train or the block, whichever is longer.
_END = 20.0

#: Share of each move kind in :func:`mixed` (unloading, loading, truck <-> yard, reshuffles).
MIXED_SHARES = {
    ("flatcar", "block"): 0.35,
    ("flatcar", "lane"): 0.10,
    ("block", "flatcar"): 0.30,
    ("lane", "flatcar"): 0.10,
    ("lane", "block"): 0.08,
    ("block", "lane"): 0.04,
    ("block", "block"): 0.03,
}


def _lay_train(
    builder: InstanceBuilder,
    n_slots: int,
    x0: float,
    rng: np.random.Generator,
    first_track_y: float,
) -> tuple[list[str], float, list[Track]]:
    """Place wagons with at least ``n_slots`` slots; return slot places, train end, tracks.

    The wagons fill up to :data:`MAX_TRACKS` tracks evenly, one after the other; a
    wagon that would run past the longest rails goes onto the next track, beyond the
    last one if need be (only a train of more than about 6,200 moves reaches them)."""
    # a quarter of the wagons carry two boxes, as on a mixed intermodal train
    doubles = n_slots // 4
    n_wagons = n_slots - doubles
    tracks = min(MAX_TRACKS, math.ceil(n_wagons / WAGONS_PER_TRACK))
    per_track = math.ceil(n_wagons / tracks)
    is_double = np.zeros(n_wagons, bool)
    is_double[rng.choice(n_wagons, size=doubles, replace=False)] = True
    places: list[str] = []
    end, laid = x0, list[Track]()
    wagon = 0
    while len(laid) < tracks or wagon < n_wagons:
        track_id = f"T{len(laid) + 1}"
        y = first_track_y + len(laid) * TRACK_PITCH
        builder.add_track(track_id, y=y, deck_height=1.2)
        x, cars = x0, list[Flatcar]()
        while len(cars) < per_track and wagon < n_wagons:
            length, slots = DOUBLE_WAGON if is_double[wagon] else SINGLE_WAGON
            if cars and math.ceil(x + (length + WAGON_GAP) + _END) > LONGEST_RAILS:
                break  # as x is summed below, so a train that fits is laid as it always was
            car_id = f"W{wagon + 1:03d}"
            cars.append(
                builder.add_flatcar(track_id, car_id, x=round(x, 3), length=length, slots=slots)
            )
            places += [f"flatcar {car_id} slot {s}" for s in slots]
            x += length + WAGON_GAP
            wagon += 1
        end = max(end, x)
        laid.append(Track(track_id, y, 1.2, tuple(cars)))
    return places, end, laid


def mixed(
    n_moves: int = 150, *, seed: int = 0, horizon: float | None = None, name: str | None = None
) -> Instance:
    """A train unloaded and loaded at once, a yard block beside it, trucks in between.

    Kinds drawn in :data:`MIXED_SHARES`. Truck moves get an arrival time
    uniform over ``horizon`` (default 150 s a move); loading moves are due at
    the train's cut-off, ``horizon`` plus a quarter. At most :data:`MIXED_MAX_MOVES`
    moves: a bigger train would not fit one terminal's rails.
    """
    if n_moves < 1:
        raise InvalidArgument("n_moves must be >= 1")
    if n_moves > MIXED_MAX_MOVES:
        raise InvalidArgument(
            f"n_moves: mixed lays out at most {MIXED_MAX_MOVES:,} moves on one terminal (the "
            f"train of {n_moves:,} would fill more than nine tracks under "
            f"{LONGEST_RAILS:,.0f} m of rails); {LARGER_DAYS}"
        )
    rng = np.random.default_rng(seed)
    kinds = list(MIXED_SHARES)
    shares = np.array(list(MIXED_SHARES.values()))
    drawn = [kinds[i] for i in rng.choice(len(kinds), size=n_moves, p=shares / shares.sum())]
    n_slots = sum((o == "flatcar") + (d == "flatcar") for o, d in drawn)
    n_cells = sum((o == "block") + (d == "block") for o, d in drawn)
    builder = InstanceBuilder(name or f"mixed_{n_moves}", rails_length=1.0)
    slots, train_end, tracks = _lay_train(builder, max(n_slots, 1), _END, rng, 3.0)
    lane_y = tracks[-1].y + 6.0
    lane = builder.add_lane("L1", y=lane_y)
    block = _yard_block(train_end, lane_y, n_cells)
    builder.add_block(block)
    bays, rows, tiers = block.bays, block.rows, block.tiers
    rails = math.ceil(max(train_end, block.x + bays * block.bay_pitch) + _END)
    builder.rails_length = rails
    # the layout is complete: where each place is, for the trucks parking beside them
    layout = Terminal(rails, tracks=tuple(tracks), lanes=(lane,), blocks=(block,))
    y_hi = block.y + rows * block.row_pitch + 1.0
    add_rmg(builder, "RMG1", (10.0, lane_y, 9.8), Reach(0.0, rails, 0.0, y_hi))
    slot_order = rng.permutation(len(slots))
    cells = [
        f"block B1 bay {b} row {r} tier {t}"
        for b in range(1, bays + 1)
        for r in range(1, rows + 1)
        for t in range(1, tiers + 1)
    ]
    cell_order = rng.permutation(len(cells))
    # each slot and cell serves one move, in the drawn order
    places: dict[str, Iterator[str]] = {
        "flatcar": (slots[k] for k in slot_order),
        "block": (cells[k] for k in cell_order),
    }
    horizon = horizon or 150.0 * n_moves
    cut_off = round(1.25 * horizon, 1)
    used: set[str] = set()
    for i, (origin, dest) in enumerate(drawn):
        pick, drop = _ends(layout, rng, (origin, dest), places)
        options: dict[str, object] = {
            "size_ft": 40,
            "weight": round(float(rng.uniform(6.0, 32.0)), 1),
        }
        if "lane" in (origin, dest):
            options["release"] = round(float(rng.uniform(0.0, horizon)), 1)
            options["truck"] = f"TRK{i + 1:04d}"
        if dest == "flatcar":
            options["due"] = cut_off
        builder.add_move(f"M{i + 1:04d}", container_id(rng, used), pick, drop, **options)
    builder.description = (
        f"Mixed loading and unloading of a train with a yard block and "
        f"trucks: {n_moves} moves (generated, seed {seed})."
    )
    builder.assumptions = [
        *CRANE_ASSUMPTIONS,
        f"{len(tracks)} loading track(s) {TRACK_PITCH} m apart from y = 3 m, truck lane at "
        f"y = {lane_y:g} m, yard block of {bays} bays x {rows} rows x {tiers} tiers beyond it",
        "move kinds drawn with shares "
        + ", ".join(f"{o}->{d} {s:.0%}" for (o, d), s in MIXED_SHARES.items()),
        "the yard block's stacking order is not modelled: any cell can be picked or filled",
        "each truck parks in the lane beside the flatcar or bay its box comes from or goes to",
        f"truck arrivals uniform over {horizon:g} s; loading moves due at the cut-off "
        f"{cut_off:g} s",
    ]
    return builder.build()


def _yard_block(train_end: float, lane_y: float, n_cells: int) -> Block:
    """The block runs alongside the train, as deep as its boxes need (a quarter spare)."""
    tiers, pitch = 3, 6.5
    bays = max(1, math.floor((train_end - _END) / pitch))
    rows = min(10, max(2, math.ceil(1.25 * n_cells / (bays * tiers))))
    bays = max(bays, math.ceil(1.25 * n_cells / (rows * tiers)))
    return Block("B1", x=_END, y=lane_y + 4.0, bays=bays, rows=rows, tiers=tiers, bay_pitch=pitch)


def _ends(
    layout: Terminal,
    rng: np.random.Generator,
    kinds: tuple[str, str],
    places: dict[str, Iterator[str]],
) -> tuple[str, str]:
    """A move's pick and drop: the next slot or cell of its kinds, and for a truck the
    lane spot beside the box's other end (where the gate sends it)."""
    ends: list[str | None] = [next(places[kind]) if kind in places else None for kind in kinds]
    for e, kind in enumerate(kinds):
        if kind == "lane":
            other = layout.locate(Place.parse(str(ends[1 - e])))[0]
            rails = layout.rails_length
            truck_x = float(np.clip(other + rng.normal(0.0, 5.0), 5.0, rails - 5.0))
            ends[e] = f"lane L1 x {truck_x:.1f}"
    return str(ends[0]), str(ends[1])
