"""Seeded instance generators, so benchmarks can scale to thousands of moves.

``prncs`` draws the direct truck -> flatcar transshipment of Zhang et al.
(J. Adv. Transp. 2020): a pre-manifest matches every container to one
flatcar slot and trucks bring them. ``mixed`` draws a train being unloaded
and loaded at once, with a yard block and trucks on both sides of it.
Crane data are the Liebherr RMG's (domain brief, section 3); every other
value is an assumption written into the instance.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from yardopt.errors import InvalidArgument
from yardopt.io.gcspet import GcspetInstance
from yardopt.model import (
    AxisLimits,
    Block,
    HoistLimits,
    Instance,
    InstanceBuilder,
    Place,
    Reach,
)

#: Wagon lengths (m) and slot offsets: single 40 ft platforms and two-platform
#: articulated wagons for two 40 ft boxes.
SINGLE_WAGON = (14.6, {"A": 7.3})
DOUBLE_WAGON = (26.5, {"A": 6.7, "B": 19.8})
WAGON_GAP = 1.0
TRACK_PITCH = 4.5
WAGONS_PER_TRACK = 50
MAX_TRACKS = 8

LIEBHERR: dict[str, Any] = {
    "gantry": AxisLimits(1.92, 0.1),
    "trolley": AxisLimits(1.67, 0.3),
    "hoist": HoistLimits(0.5, 1.0, 0.2),
}
CRANE_ASSUMPTIONS = (
    "crane: Liebherr RMG (Felixstowe North Rail Terminal datasheet): gantry 1.92 m/s, "
    "trolley 1.67 m/s, hoist 0.5 m/s loaded and 1.0 m/s empty, lift 9.8 m",
    "accelerations are assumed (no datasheet gives them): gantry 0.1, trolley 0.3, hoist 0.2 m/s^2",
    "spreader lock and unlock take 10 s each (assumed)",
)


def _container_id(rng: np.random.Generator, used: set[str]) -> str:
    while True:
        owner = "".join(rng.choice(list("ABCDEFGHIJKLMNOPRSTUVWXYZ"), size=3))
        ident = f"{owner}U{int(rng.integers(0, 10**7)):07d}"
        if ident not in used:
            used.add(ident)
            return ident


def _lay_train(
    builder: InstanceBuilder,
    n_slots: int,
    x0: float,
    rng: np.random.Generator,
    first_track_y: float,
) -> tuple[list[str], float, list[float]]:
    """Place wagons with at least ``n_slots`` slots; return slot places, train end, track ys."""
    # a quarter of the wagons carry two boxes, as on a mixed intermodal train
    doubles = n_slots // 4
    n_wagons = n_slots - doubles
    tracks = min(MAX_TRACKS, math.ceil(n_wagons / WAGONS_PER_TRACK))
    per_track = math.ceil(n_wagons / tracks)
    is_double = np.zeros(n_wagons, bool)
    is_double[rng.choice(n_wagons, size=doubles, replace=False)] = True
    places, end, ys = [], x0, []
    wagon = 0
    for t in range(tracks):
        track_id = f"T{t + 1}"
        y = first_track_y + t * TRACK_PITCH
        ys.append(y)
        builder.add_track(track_id, y=y, deck_height=1.2)
        x = x0
        for _ in range(per_track):
            if wagon == n_wagons:
                break
            length, slots = DOUBLE_WAGON if is_double[wagon] else SINGLE_WAGON
            car_id = f"W{wagon + 1:03d}"
            builder.add_flatcar(track_id, car_id, x=round(x, 3), length=length, slots=slots)
            places += [f"flatcar {car_id} slot {s}" for s in slots]
            x += length + WAGON_GAP
            wagon += 1
        end = max(end, x)
    return places, end, ys


def _crane(
    builder: InstanceBuilder, rails: float, y_lo: float, y_hi: float, start_y: float
) -> None:
    builder.add_crane(
        "RMG1",
        start=(10.0, start_y, 9.8),
        reach=Reach(0.0, rails, y_lo, y_hi),
        travel_height=9.8,
        lock_time=10.0,
        unlock_time=10.0,
        **LIEBHERR,
    )


def prncs(
    n_containers: int = 55,
    n_flatcars: int | None = None,
    *,
    seed: int = 0,
    mean_interarrival: float = 180.0,
    name: str | None = None,
) -> Instance:
    """Trucks bring ``n_containers`` 40 ft boxes straight onto their flatcars.

    Parameters
    ----------
    n_containers
        Boxes (moves), one per truck.
    n_flatcars
        Wagons in the train (default: one per box); when fewer than the boxes,
        the difference are two-platform wagons carrying two boxes.
    mean_interarrival
        Mean seconds between truck arrivals (Poisson arrivals), so a queue builds
        up when the crane is slower than the trucks.
    """
    if n_containers < 1:
        raise InvalidArgument("n_containers must be >= 1")
    n_flatcars = n_flatcars or n_containers
    if not n_containers / 2 <= n_flatcars <= n_containers:
        raise InvalidArgument("n_flatcars must lie between n_containers / 2 and n_containers")
    rng = np.random.default_rng(seed)
    builder = InstanceBuilder(name or f"prncs_{n_containers}", rails_length=1.0)
    doubles = n_containers - n_flatcars
    places: list[str] = []
    x = 20.0
    is_double = np.zeros(n_flatcars, bool)
    is_double[rng.choice(n_flatcars, size=doubles, replace=False)] = True
    builder.add_track("T1", y=4.5, deck_height=1.2)
    for w in range(n_flatcars):
        length, slots = DOUBLE_WAGON if is_double[w] else SINGLE_WAGON
        builder.add_flatcar("T1", f"W{w + 1:03d}", x=round(x, 3), length=length, slots=slots)
        places += [f"flatcar W{w + 1:03d} slot {s}" for s in slots]
        x += length + WAGON_GAP
    rails = math.ceil(x + 20.0)
    builder.rails_length = rails
    builder.add_lane("L1", y=26.0)
    _crane(builder, rails, 0.0, 31.0, 15.0)
    arrivals = np.cumsum(rng.exponential(mean_interarrival, n_containers))
    arrivals -= arrivals[0]
    manifest = rng.permutation(len(places))
    used: set[str] = set()
    for i in range(n_containers):
        truck_x = float(np.clip(rng.normal(x / 2, x / 4), 5.0, rails - 5.0))
        builder.add_move(
            f"M{i + 1:03d}",
            _container_id(rng, used),
            f"lane L1 x {truck_x:.1f}",
            places[manifest[i]],
            size_ft=40,
            weight=round(float(rng.uniform(8.0, 30.0)), 1),
            release=round(float(arrivals[i]), 1),
            truck=f"TRK{i + 1:03d}",
        )
    builder.description = (
        f"PRNCS direct transshipment: {n_containers} forty-foot containers "
        f"arrive by truck and go straight onto a train of {n_flatcars} "
        f"flatcars (generated, seed {seed})."
    )
    builder.assumptions = [
        *CRANE_ASSUMPTIONS,
        "span 31 m (Felixstowe): loading track at y = 4.5 m, truck lane at y = 26 m",
        f"{n_flatcars - doubles} single wagons of 14.6 m and {doubles} two-platform wagons "
        "of 26.5 m (two 40 ft boxes), 1 m between wagons",
        f"trucks arrive as a Poisson stream, mean {mean_interarrival:g} s apart; each "
        "parks along the lane near the middle of the train",
        "deck height 1.2 m, truck chassis 1.5 m, container height 2.591 m",
    ]
    return builder.build()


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


def mixed(
    n_moves: int = 150, *, seed: int = 0, horizon: float | None = None, name: str | None = None
) -> Instance:
    """A train unloaded and loaded at once, a yard block beside it, trucks in between.

    Kinds drawn in :data:`MIXED_SHARES`. Truck moves get an arrival time
    uniform over ``horizon`` (default 150 s a move); loading moves are due at
    the train's cut-off, ``horizon`` plus a quarter.
    """
    if n_moves < 1:
        raise InvalidArgument("n_moves must be >= 1")
    rng = np.random.default_rng(seed)
    kinds = list(MIXED_SHARES)
    shares = np.array(list(MIXED_SHARES.values()))
    drawn = [kinds[i] for i in rng.choice(len(kinds), size=n_moves, p=shares / shares.sum())]
    n_slots = sum((o == "flatcar") + (d == "flatcar") for o, d in drawn)
    n_cells = sum((o == "block") + (d == "block") for o, d in drawn)
    builder = InstanceBuilder(name or f"mixed_{n_moves}", rails_length=1.0)
    slots, train_end, ys = _lay_train(builder, max(n_slots, 1), 20.0, rng, 3.0)
    lane_y = ys[-1] + 6.0
    builder.add_lane("L1", y=lane_y)
    # the block runs alongside the train, as deep as its boxes need (a quarter spare)
    tiers, pitch = 3, 6.5
    bays = max(1, math.floor((train_end - 20.0) / pitch))
    rows = min(10, max(2, math.ceil(1.25 * n_cells / (bays * tiers))))
    bays = max(bays, math.ceil(1.25 * n_cells / (rows * tiers)))
    block = Block("B1", x=20.0, y=lane_y + 4.0, bays=bays, rows=rows, tiers=tiers, bay_pitch=pitch)
    builder.add_block(block)
    rails = math.ceil(max(train_end, block.x + bays * block.bay_pitch) + 20.0)
    builder.rails_length = rails
    y_hi = block.y + rows * block.row_pitch + 1.0
    _crane(builder, rails, 0.0, y_hi, lane_y)
    slot_order = rng.permutation(len(slots))
    cells = [
        (b, r, t)
        for b in range(1, bays + 1)
        for r in range(1, rows + 1)
        for t in range(1, tiers + 1)
    ]
    cell_order = rng.permutation(len(cells))
    horizon = horizon or 150.0 * n_moves
    cut_off = round(1.25 * horizon, 1)
    next_slot = next_cell = 0
    used: set[str] = set()
    for i, (origin, dest) in enumerate(drawn):
        ends: list[str | None] = []
        for kind in (origin, dest):
            if kind == "flatcar":
                ends.append(slots[slot_order[next_slot]])
                next_slot += 1
            elif kind == "block":
                b, r, t = cells[cell_order[next_cell]]
                next_cell += 1
                ends.append(f"block B1 bay {b} row {r} tier {t}")
            else:
                ends.append(None)
        for e, kind in enumerate((origin, dest)):
            if kind == "lane":
                # the gate sends each truck to the lane spot beside its box's other end
                other = builder.locate(Place.parse(str(ends[1 - e])))[0]
                truck_x = float(np.clip(other + rng.normal(0.0, 5.0), 5.0, rails - 5.0))
                ends[e] = f"lane L1 x {truck_x:.1f}"
        options: dict[str, object] = {
            "size_ft": 40,
            "weight": round(float(rng.uniform(6.0, 32.0)), 1),
        }
        if "lane" in (origin, dest):
            options["release"] = round(float(rng.uniform(0.0, horizon)), 1)
            options["truck"] = f"TRK{i + 1:04d}"
        if dest == "flatcar":
            options["due"] = cut_off
        builder.add_move(
            f"M{i + 1:04d}", _container_id(rng, used), str(ends[0]), str(ends[1]), **options
        )
    builder.description = (
        f"Mixed loading and unloading of a train with a yard block and "
        f"trucks: {n_moves} moves (generated, seed {seed})."
    )
    builder.assumptions = [
        *CRANE_ASSUMPTIONS,
        f"{len(ys)} loading track(s) {TRACK_PITCH} m apart from y = 3 m, truck lane at "
        f"y = {lane_y:g} m, yard block of {bays} bays x {rows} rows x {tiers} tiers beyond it",
        "move kinds drawn with shares "
        + ", ".join(f"{o}->{d} {s:.0%}" for (o, d), s in MIXED_SHARES.items()),
        "the yard block's stacking order is not modelled: any cell can be picked or filled",
        "each truck parks in the lane beside the flatcar or bay its box comes from or goes to",
        f"truck arrivals uniform over {horizon:g} s; loading moves due at the cut-off "
        f"{cut_off:g} s",
    ]
    return builder.build()


#: Gantry-to-gantry distance (m) two RMGs keep: a portal about 20 m long along the
#: rails plus 5 m of safety gap (an assumption, stated in files that use it).
RMG_SAFETY_DISTANCE = 25.0


def with_cranes(
    instance: Instance, n_cranes: int, *, safety_distance: float = RMG_SAFETY_DISTANCE
) -> Instance:
    """The instance worked by ``n_cranes`` copies of its first crane on the same rails.

    The rails run on ``(n_cranes - 1) * safety_distance`` past the far end, where
    the other cranes park while the first works there, so any crane can take any
    move. The cranes start evenly spread over the original rails (crane ``k`` at
    the middle of the ``k``-th equal stretch), in rail order, named ``RMG1``, ...
    """
    if n_cranes < 1:
        raise InvalidArgument("n_cranes must be >= 1")
    if n_cranes == 1:
        return instance
    first = instance.cranes[0]
    length = instance.terminal.rails_length
    if (n_cranes - 1) * safety_distance > length:
        raise InvalidArgument(
            f"{n_cranes} cranes do not fit {safety_distance:g} m apart on the rails"
        )
    rails = length + (n_cranes - 1) * safety_distance
    cranes = []
    for k in range(n_cranes):
        x = (k + 0.5) * length / n_cranes
        reach = dataclasses.replace(first.reach, x_max=max(first.reach.x_max, rails)) if (
            first.reach.x_max >= length
        ) else first.reach  # fmt: skip
        cranes.append(
            dataclasses.replace(
                first, id=f"RMG{k + 1}", start=(x, first.start[1], first.start[2]), reach=reach
            )
        )
    terminal = dataclasses.replace(
        instance.terminal, safety_distance=safety_distance, rails_length=rails
    )
    note = (
        f"{n_cranes} identical cranes share the rails, starting evenly spread; adjacent "
        f"gantries keep {safety_distance:g} m apart (portal plus safety gap); the rails run "
        f"on {rails - length:g} m past the far end for parking"
    )
    return dataclasses.replace(
        instance,
        name=f"{instance.name}_{n_cranes}rmg",
        terminal=terminal,
        cranes=tuple(cranes),
        assumptions=(*instance.assumptions, note),
        best_known=None,
    )


#: An 80 ft wagon (Sggrss type: 26.4 m over buffers) with two 40 ft slots.
WAGON_80FT = (26.4, {"A": 6.6, "B": 19.8})
#: Share of a day's train boxes that go straight between the train and a truck.
DIRECT_SHARE = 0.35


def day(
    trains: int = 16,
    wagons: int = 25,
    truck_moves: int = 500,
    cranes: int = 4,
    hours: float = 24.0,
    *,
    tracks: int = 4,
    track_length: float = 700.0,
    fill: float = 0.85,
    seed: int = 0,
    name: str | None = None,
) -> Instance:
    """A terminal's day: trains come and go on the tracks under the cranes, trucks all
    day (domain brief, section 7).

    Trains are spread over the tracks, several per track one after the other, each
    staying 3 to 5 hours (less when its track is busy). Each wagon slot brings a box
    (probability ``fill``) and takes one away (the same): the one it brings is unloaded
    first, a precedence. A train's boxes go to or come from the yard block beside the
    tracks, in cells the terminal operating system picks near the wagon, or straight
    to or from a truck (:data:`DIRECT_SHARE`), which comes by appointment while the
    train is there. ``truck_moves`` more trucks deliver or collect yard boxes by gate
    appointment through the day. Unloading moves are released at the train's arrival,
    and everything the train carries away or brings is due at its departure.

    Parameters
    ----------
    trains, wagons
        Trains in the day and wagons per train (80 ft, two 40 ft slots each).
    truck_moves
        Truck <-> yard moves by gate appointment, beside the trains' boxes.
    cranes
        RMGs on the rails, spread evenly, 25 m apart at least.
    hours
        Length of the day; trains arrive through it.
    """
    for label, value in (("trains", trains), ("wagons", wagons), ("cranes", cranes),
                         ("tracks", tracks)):  # fmt: skip
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise InvalidArgument(f"{label} must be a whole number >= 1, got {value!r}")
    if isinstance(truck_moves, bool) or not isinstance(truck_moves, int) or truck_moves < 0:
        raise InvalidArgument(f"truck_moves must be a whole number >= 0, got {truck_moves!r}")
    if not hours > 0 or not math.isfinite(hours):
        raise InvalidArgument(f"hours must be > 0, got {hours!r}")
    if not 0 < fill <= 1:
        raise InvalidArgument(f"fill must lie in (0, 1], got {fill!r}")
    length, slots = WAGON_80FT
    if wagons * length > track_length:
        raise InvalidArgument(
            f"{wagons} wagons of {length:g} m do not fit a {track_length:g} m track"
        )
    rng = np.random.default_rng(seed)
    margin = 30.0
    parking = (cranes - 1) * RMG_SAFETY_DISTANCE
    rails = math.ceil(margin + track_length + margin + 2 * parking)
    x0 = margin + parking
    builder = InstanceBuilder(
        name or f"day_{trains}x{wagons}_{cranes}rmg", rails_length=rails,
        safety_distance=RMG_SAFETY_DISTANCE,
    )  # fmt: skip
    track_y = [3.0 + TRACK_PITCH * t for t in range(tracks)]
    for t, y in enumerate(track_y):
        builder.add_track(f"T{t + 1}", y=y, deck_height=1.2)
    lane_y = track_y[-1] + 6.0
    builder.add_lane("L1", y=lane_y)
    # the trains: per track one after the other, evenly spread over the day
    per_track = math.ceil(trains / tracks)
    spacing = hours * 3600.0 / per_track
    # a train arrives in the first quarter of its turn and is gone 30 min before the next
    # turn begins: the longest stay its track allows
    longest = 0.75 * spacing - 1800.0
    if longest < 5400.0:
        raise InvalidArgument(
            f"{trains} trains on {tracks} tracks in {hours:g} h leave a train less than 1.5 h "
            "on its track: more tracks or hours, or fewer trains"
        )
    schedule = []
    for i in range(trains):
        track, turn = i % tracks, i // tracks
        arrival = turn * spacing + float(rng.uniform(0.0, 0.25)) * spacing
        dwell = min(float(rng.uniform(3.0, 5.0)) * 3600.0, longest)
        schedule.append((f"TR{i + 1:02d}", track, round(arrival, 1), round(arrival + dwell, 1)))
    schedule.sort(key=lambda t: t[2])
    # train boxes and gate boxes decide how big the block must be (a quarter spare)
    expected_yard = trains * wagons * len(slots) * 2 * fill * (1 - DIRECT_SHARE) + truck_moves
    bays = math.floor(track_length / 6.5)
    tiers = 3  # the Liebherr RMG lifts 9.8 m: one over three
    # each box moves once, so a week's boxes need their own cells: beyond 12 rows the
    # block stands in for the terminal's other stacks (stated in the assumptions)
    rows = min(64, max(2, math.ceil(1.25 * expected_yard / (bays * tiers))))
    block = Block("B1", x=x0, y=lane_y + 4.0, bays=bays, rows=rows, tiers=tiers, bay_pitch=6.5)
    builder.add_block(block)
    free = np.ones((bays, rows, tiers), bool)

    def cell_near(x: float) -> str:
        """A free cell within a few bays of ``x`` (the TOS plans yard cells near the
        wagon), the nearest bay first."""
        home = int(np.clip((x - block.x) // block.bay_pitch, 0, bays - 1))
        for reach in range(bays):
            for bay in sorted({home - reach, home + reach}):
                if 0 <= bay < bays and free[bay].any():
                    cells = np.argwhere(free[bay])
                    r, t = cells[int(rng.integers(len(cells)))]
                    free[bay, r, t] = False
                    return f"block B1 bay {bay + 1} row {r + 1} tier {t + 1}"
        raise InvalidArgument("the yard block is full: fewer truck_moves or trains")

    def lane_near(x: float) -> str:
        return f"lane L1 x {float(np.clip(x + rng.normal(0.0, 5.0), 5.0, rails - 5.0)):.1f}"

    used: set[str] = set()
    truck_no = 0
    for train_id, track, arrival, departure in schedule:
        builder.add_train(train_id, f"T{track + 1}", arrival, departure)
        start = x0 + float(rng.uniform(0.0, track_length - wagons * length))
        unloads, loads = 0, 0
        for w in range(wagons):
            car = f"{train_id}W{w + 1:02d}"
            x = round(start + w * length, 2)
            builder.add_flatcar(f"T{track + 1}", car, x=x, length=length, slots=slots,
                                train=train_id)  # fmt: skip
            for slot, offset in slots.items():
                place = f"flatcar {car} slot {slot}"
                at = x + offset
                for inbound in (True, False):
                    if rng.random() >= fill:
                        continue
                    options: dict[str, object] = {"weight": round(float(rng.uniform(6, 30)), 1)}
                    if rng.random() < DIRECT_SHARE:
                        truck_no += 1
                        options["truck"] = f"TRK{truck_no:05d}"
                        # by appointment while the train stands there
                        latest = max(arrival + 900.0, departure - 3600.0)
                        options["release"] = round(float(rng.uniform(arrival, latest)), 1)
                        other = lane_near(at)
                    else:
                        other = cell_near(at)
                    if inbound:
                        unloads += 1
                        move_id, origin, destination = f"{train_id}-U{unloads:02d}", place, other
                    else:
                        loads += 1
                        move_id, origin, destination = f"{train_id}-L{loads:02d}", other, place
                    builder.add_move(move_id, _container_id(rng, used), origin, destination,
                                     **options)  # fmt: skip
    for g in range(truck_moves):  # gate appointments through the day
        x = float(rng.uniform(block.x, block.x + bays * block.bay_pitch))
        cell, lane = cell_near(x), lane_near(x)
        delivers = rng.random() < 0.5
        truck_no += 1
        builder.add_move(
            f"G{g + 1:04d}",
            _container_id(rng, used),
            lane if delivers else cell,
            cell if delivers else lane,
            weight=round(float(rng.uniform(6, 30)), 1),
            release=round(float(rng.uniform(0.0, hours * 3600.0)), 1),
            truck=f"TRK{truck_no:05d}",
        )
    y_hi = block.y + rows * block.row_pitch + 1.0
    for k in range(cranes):
        x = x0 + (k + 0.5) * track_length / cranes
        builder.add_crane(
            f"RMG{k + 1}",
            start=(round(x, 1), lane_y, 9.8),
            reach=Reach(0.0, float(rails), 0.0, y_hi),
            travel_height=9.8,
            lock_time=10.0,
            unlock_time=10.0,
            **LIEBHERR,
        )
    builder.description = (
        f"A terminal's day: {trains} trains of {wagons} wagons on {tracks} tracks over "
        f"{hours:g} h, {truck_moves} gate trucks, {cranes} RMGs (generated, seed {seed})."
    )
    builder.assumptions = [
        *CRANE_ASSUMPTIONS,
        f"{tracks} tracks of {track_length:g} m (European rail-road terminals: 600-750 m, "
        f"domain brief section 7), {TRACK_PITCH} m apart; truck lane and a yard block of "
        f"{bays} bays x {rows} rows x {tiers} tiers beside them (a wide-span RMG: "
        "Chinese practice 15-60 m between rails, domain brief section 2"
        + (
            "; more than 12 rows stand in for the terminal's other stacks, since each box "
            "moves once in an instance)"
            if rows > 12
            else ")"
        ),
        f"{wagons} wagons a train, 80 ft (26.4 m) with two 40 ft slots (section 7)",
        f"trains arrive through the day, {per_track} per track one after the other, and "
        "stay 3 to 5 h ('a few hours', section 7), at least 30 min apart on a track",
        f"each slot brings a box with probability {fill:g} and takes one away with the "
        "same (assumed); the box it brings comes off first",
        f"{DIRECT_SHARE:.0%} of train boxes go straight to or from a truck, the rest via "
        "the yard block, in a cell near the wagon (the TOS pre-plans it: section 7)",
        "train trucks come by appointment while their train stands there; gate trucks "
        "uniformly over the day (assumed)",
        f"unloading released at the train's arrival; every train box due at its "
        f"departure; RMGs {RMG_SAFETY_DISTANCE:g} m apart at least (portal plus gap, "
        "assumed)",
    ]
    return builder.build()


GENERATORS = {"prncs": prncs, "mixed": mixed, "day": day}


#: Guo et al.'s instance sizes (jobs x cranes), small and large sets.
GCSPET_SMALL = tuple((j, q) for j in (10, 15, 20, 25) for q in (2, 3, 4))
GCSPET_LARGE = tuple((j, q) for j in (40, 60, 80, 100) for q in (4, 5, 6))


def gcspet(
    n_jobs: int = 10,
    n_cranes: int = 2,
    truck_share: float = 0.3,
    *,
    seed: int = 0,
    name: str | None = None,
) -> GcspetInstance:
    """A GCSPET instance drawn from Guo et al.'s published distributions.

    Processing times ~ U{3..10}; truck jobs (``round(truck_share * n)`` of them)
    arrive ~ U{1, sum(p) / cranes}, train jobs at 0; positions ~ U{1..n}, at most
    two train jobs and two truck jobs a position (of each kind, the first unloads,
    the second loads: up to four jobs at one position, as GCSPET.jl's generator
    places them); cranes start evenly spaced (``step = round(n / cranes)``, the
    first at U{1..step-1}); one bay of safety, one time unit a bay (domain brief,
    section 5; Guo, Cheng, Wang & Boysen 2018).
    """
    if n_jobs < 1 or n_cranes < 1:
        raise InvalidArgument("n_jobs and n_cranes must be >= 1")
    if not 0 <= truck_share <= 1:
        raise InvalidArgument("truck_share must lie in [0, 1]")
    step = round(n_jobs / n_cranes)
    if n_cranes > 1 and step < 2:
        raise InvalidArgument(
            f"{n_cranes} cranes do not fit two bays apart over {n_jobs} positions"
        )
    rng = np.random.default_rng(seed)
    n_truck = round(truck_share * n_jobs)
    processing = rng.integers(3, 11, size=n_jobs)
    latest = max(1, int(processing.sum()) // n_cranes)
    truck = np.arange(n_jobs) >= n_jobs - n_truck
    arrival = np.where(truck, rng.integers(1, latest + 1, size=n_jobs), 0)
    positions = np.zeros(n_jobs, np.int64)
    loading = np.zeros(n_jobs, bool)
    # train and truck jobs are placed apart, each kind at most twice a position
    count: dict[tuple[bool, int], int] = {}
    for j in range(n_jobs):
        kind = bool(truck[j])
        while True:
            bay = int(rng.integers(1, n_jobs + 1))
            if count.get((kind, bay), 0) < 2:
                break
        loading[j] = count.get((kind, bay), 0) == 1
        count[(kind, bay)] = count.get((kind, bay), 0) + 1
        positions[j] = bay
    first = int(rng.integers(1, max(step - 1, 1) + 1))
    starts = np.array([first + c * step for c in range(n_cranes)], np.int64)
    label = name or f"{n_jobs}_{n_cranes}_{truck_share:g}_{seed}"
    return GcspetInstance(
        name=label,
        crane_starts=starts,
        ids=np.arange(n_jobs, dtype=np.int64),
        positions=positions,
        truck=truck,
        processing=processing.astype(np.int64),
        loading=loading,
        arrival=arrival.astype(np.int64),
    )
