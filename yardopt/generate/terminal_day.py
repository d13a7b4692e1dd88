"""``day``: a terminal's day, trains coming and going on the tracks under the cranes and
trucks all day (domain brief, section 7).

The day is drawn in steps, each from the one random stream in the same order (so a
seed gives the same day): the trains' turns on the tracks, then each train's wagons and
boxes, then the gate trucks. The layout (tracks, lane, yard block, cranes) is decided
by the arguments alone.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from yardopt.errors import InvalidArgument
from yardopt.generate.equipment import (
    CRANE_ASSUMPTIONS,
    LONGEST_RAILS,
    RMG_SAFETY_DISTANCE,
    TRACK_PITCH,
    WAGON_80FT,
    add_rmg,
    container_id,
)
from yardopt.model import MAX_TIME, Block, Instance, InstanceBuilder, Reach

#: Share of a day's train boxes that go straight between the train and a truck.
DIRECT_SHARE = 0.35
#: Free rails (m) beyond the tracks at either end, besides where idle cranes park.
_MARGIN = 30.0
#: A train's turn on its track as drawn: id, track index, arrival and departure (s).
_Turn = tuple[str, int, float, float]
#: The yard block's most rows, its tiers (the Liebherr RMG lifts 9.8 m: one over three)
#: and its bays' pitch (m).
_MOST_ROWS, _TIERS, _BAY_PITCH = 64, 3, 6.5
#: Standard deviations of the yard boxes' count kept spare when a day's boxes would fill
#: the largest block: more than that many are drawn about once in a billion days.
_SPARE_SDS = 6.0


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

    A day one terminal cannot hold is refused before anything is drawn, naming the
    largest that fits: rails over 10 km (``track_length`` and the cranes' parking), the
    cranes closer than 25 m along the tracks, the tracks beyond the cranes' reach, or
    more yard boxes than a block of 64 rows holds (``truck_moves``, else ``trains``;
    the expected count and six standard deviations to spare).
    """
    _check_arguments(trains, wagons, truck_moves, cranes, hours, tracks, track_length, fill)
    _longest_stay(trains, tracks, hours)
    _check_the_terminal(trains, wagons, truck_moves, cranes, tracks, track_length, fill)
    rng = np.random.default_rng(seed)
    rails, x0 = _rails(cranes, track_length)
    builder = InstanceBuilder(
        name or f"day_{trains}x{wagons}_{cranes}rmg", rails_length=rails,
        safety_distance=RMG_SAFETY_DISTANCE,
    )  # fmt: skip
    lane_y = _lay_tracks_and_lane(builder, tracks)
    per_track = math.ceil(trains / tracks)
    schedule = _draw_turns(rng, trains, tracks, hours)
    block = _yard_block(trains, wagons, truck_moves, fill, track_length, x0, lane_y)
    builder.add_block(block)
    draw = _Draw(rng, builder, rails, block, np.ones((block.bays, block.rows, block.tiers), bool))
    for turn in schedule:
        _train_and_its_boxes(draw, turn, wagons, x0, track_length, fill)
    _gate_trucks(draw, truck_moves, hours)
    _cranes_along_the_tracks(builder, cranes, x0, track_length, lane_y, rails, block)
    builder.description = (
        f"A terminal's day: {trains} trains of {wagons} wagons on {tracks} tracks over "
        f"{hours:g} h, {truck_moves} gate trucks, {cranes} RMGs (generated, seed {seed})."
    )
    builder.assumptions = _assumptions(tracks, track_length, block, wagons, per_track, fill)
    return builder.build()


def _check_arguments(
    trains: int,
    wagons: int,
    truck_moves: int,
    cranes: int,
    hours: float,
    tracks: int,
    track_length: float,
    fill: float,
) -> None:
    for label, value in (("trains", trains), ("wagons", wagons), ("cranes", cranes),
                         ("tracks", tracks)):  # fmt: skip
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise InvalidArgument(f"{label} must be a whole number >= 1, got {value!r}")
    if isinstance(truck_moves, bool) or not isinstance(truck_moves, int) or truck_moves < 0:
        raise InvalidArgument(f"truck_moves must be a whole number >= 0, got {truck_moves!r}")
    if not hours > 0 or not math.isfinite(hours):
        raise InvalidArgument(f"hours must be > 0, got {hours!r}")
    if hours * 3600.0 > MAX_TIME:
        raise InvalidArgument(
            f"hours: a day of at most {math.floor(MAX_TIME / 3600.0):,} h fits a plan's clock "
            f"({MAX_TIME:,.0f} s), got {hours:g}"
        )
    if not track_length > 0 or not math.isfinite(track_length):
        raise InvalidArgument(f"track_length must be > 0, got {track_length!r}")
    if not 0 < fill <= 1:
        raise InvalidArgument(f"fill must lie in (0, 1], got {fill!r}")
    length = WAGON_80FT[0]
    if wagons * length > track_length:
        raise InvalidArgument(
            f"{wagons} wagons of {length:g} m do not fit a {track_length:g} m track"
        )


def _check_the_terminal(
    trains: int,
    wagons: int,
    truck_moves: int,
    cranes: int,
    tracks: int,
    track_length: float,
    fill: float,
) -> None:
    """Refuse a day one terminal cannot hold, naming the most that fits: the rails, the
    cranes along the tracks, the tracks under the cranes' reach, the yard block."""
    if _rails(1, track_length)[0] > LONGEST_RAILS:
        raise InvalidArgument(
            f"track_length: at most {LONGEST_RAILS - 2 * _MARGIN:,.0f} m of tracks fit on "
            f"rails of {LONGEST_RAILS:,.0f} m ({_MARGIN:g} m free at either end), got "
            f"{track_length:g}"
        )
    if not _cranes_fit(cranes, track_length):
        # no more cranes than start a safety distance apart along the tracks
        most = min(cranes, math.floor(track_length / RMG_SAFETY_DISTANCE) + 1)
        while most > 1 and not _cranes_fit(most, track_length):
            most -= 1
        raise InvalidArgument(
            f"cranes: at most {most} cranes start {RMG_SAFETY_DISTANCE:g} m apart along "
            f"{track_length:g} m of tracks and park beyond them on rails of "
            f"{LONGEST_RAILS:,.0f} m at most, got {cranes}"
        )
    _check_the_yard(trains, wagons, truck_moves, track_length, fill)
    block = _yard_block(trains, wagons, truck_moves, fill, track_length, 0.0, _lane_y(tracks))
    if _reach_y(block) > LONGEST_RAILS:  # the block lies 4 m beyond the lane
        # a track more moves the lane and the block a pitch further across
        across = _reach_y(block) - _lane_y(tracks)
        most = min(tracks, math.floor((LONGEST_RAILS - across - _lane_y(1)) / TRACK_PITCH) + 2)
        while most > 1 and _reach_y(replace(block, y=_lane_y(most) + 4.0)) > LONGEST_RAILS:
            most -= 1
        raise InvalidArgument(
            f"tracks: at most {most} tracks and the yard block beside them lie within the "
            f"cranes' reach ({LONGEST_RAILS:,.0f} m across at most), got {tracks}"
        )


def _cranes_fit(cranes: int, track_length: float) -> bool:
    """Whether the cranes start far enough apart and park on rails not too long."""
    if (cranes - 1) * RMG_SAFETY_DISTANCE > track_length:
        return False
    rails, x0 = _rails(cranes, track_length)
    xs = _crane_x(cranes, x0, track_length)
    apart = all(b - a >= RMG_SAFETY_DISTANCE - 1e-9 for a, b in itertools.pairwise(xs))
    return apart and rails <= LONGEST_RAILS


def _yard_boxes(trains: int, wagons: int, truck_moves: int, fill: float) -> float:
    """The yard boxes a day may bring, as :func:`_check_the_yard` counts them: the gate
    trucks' and the expected train boxes through the yard, with :data:`_SPARE_SDS`
    standard deviations to spare (each slot's box comes and goes independently)."""
    boxes = trains * wagons * len(WAGON_80FT[1]) * 2
    p = fill * (1 - DIRECT_SHARE)
    return truck_moves + boxes * p + _SPARE_SDS * math.sqrt(boxes * p * (1 - p))


def _yard_fits(trains: int, wagons: int, truck_moves: int, fill: float, length: float) -> bool:
    block = _yard_block(trains, wagons, truck_moves, fill, length, 0.0, 0.0)
    return _yard_boxes(trains, wagons, truck_moves, fill) <= block.bays * block.rows * block.tiers


def _check_the_yard(
    trains: int, wagons: int, truck_moves: int, track_length: float, fill: float
) -> None:
    """Refuse more yard boxes than the block holds: naming the most gate trucks beside
    these trains, or the most trains when they alone are too many."""
    if _yard_fits(trains, wagons, truck_moves, fill, track_length):
        return
    bays = math.floor(track_length / _BAY_PITCH)
    cells = bays * _MOST_ROWS * _TIERS
    block = f"its yard block, {bays} bays by at most {_MOST_ROWS} rows of {_TIERS} tiers, " \
            f"holds {cells:,} boxes"  # fmt: skip
    if _yard_fits(trains, wagons, 0, fill, track_length):
        most = max(0, math.floor(cells - _yard_boxes(trains, wagons, 0, fill)))
        while most > 0 and not _yard_fits(trains, wagons, most, fill, track_length):
            most -= 1
        raise InvalidArgument(
            f"truck_moves: a day of {trains} trains of {wagons} wagons lays out at most "
            f"{most:,} gate trucks on one terminal ({block}), got {truck_moves:,}"
        )
    # no more trains than bring the block's cells through the yard on average
    through_the_yard = wagons * len(WAGON_80FT[1]) * 2 * fill * (1 - DIRECT_SHARE)
    most = max(1, min(trains, math.floor(cells / through_the_yard)))
    while most > 1 and not _yard_fits(most, wagons, 0, fill, track_length):
        most -= 1
    raise InvalidArgument(
        f"trains: one terminal lays out at most {most:,} trains of {wagons} wagons, without "
        f"gate trucks ({block}), got {trains:,}"
    )


def _rails(cranes: int, track_length: float) -> tuple[int, float]:
    """The rails' length, and where the tracks begin: free rails at either end, and
    room for the cranes to park beyond the tracks."""
    parking = (cranes - 1) * RMG_SAFETY_DISTANCE
    return math.ceil(_MARGIN + track_length + _MARGIN + 2 * parking), _MARGIN + parking


def _track_y(track: int) -> float:
    """The ``track``-th loading track's y (from 0): from y = 3 m, a pitch apart."""
    return 3.0 + TRACK_PITCH * track


def _lane_y(tracks: int) -> float:
    """The truck lane's y, beyond the last track."""
    return _track_y(tracks - 1) + 6.0


def _lay_tracks_and_lane(builder: InstanceBuilder, tracks: int) -> float:
    """The loading tracks from y = 3 m, and the truck lane beyond them; its y."""
    for t in range(tracks):
        builder.add_track(f"T{t + 1}", y=_track_y(t), deck_height=1.2)
    lane_y = _lane_y(tracks)
    builder.add_lane("L1", y=lane_y)
    return lane_y


def _longest_stay(trains: int, tracks: int, hours: float) -> float:
    """The longest a train may stay on its track (s): refused under 1.5 h."""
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
    return longest


def _draw_turns(rng: np.random.Generator, trains: int, tracks: int, hours: float) -> list[_Turn]:
    """The trains' turns: per track one after the other, evenly spread over the day;
    in order of arrival."""
    longest = _longest_stay(trains, tracks, hours)
    spacing = hours * 3600.0 / math.ceil(trains / tracks)
    schedule = []
    for i in range(trains):
        track, turn = i % tracks, i // tracks
        arrival = turn * spacing + float(rng.uniform(0.0, 0.25)) * spacing
        dwell = min(float(rng.uniform(3.0, 5.0)) * 3600.0, longest)
        schedule.append((f"TR{i + 1:02d}", track, round(arrival, 1), round(arrival + dwell, 1)))
    schedule.sort(key=lambda t: t[2])
    return schedule


def _yard_block(
    trains: int,
    wagons: int,
    truck_moves: int,
    fill: float,
    track_length: float,
    x0: float,
    lane_y: float,
) -> Block:
    """The yard block beside the lane, along the tracks: train boxes and gate boxes
    decide how big it must be (a quarter spare)."""
    slots = WAGON_80FT[1]
    expected_yard = trains * wagons * len(slots) * 2 * fill * (1 - DIRECT_SHARE) + truck_moves
    bays, tiers = math.floor(track_length / _BAY_PITCH), _TIERS
    # each box moves once, so a week's boxes need their own cells: beyond 12 rows the
    # block stands in for the terminal's other stacks (stated in the assumptions)
    rows = min(_MOST_ROWS, max(2, math.ceil(1.25 * expected_yard / (bays * tiers))))
    return Block("B1", x=x0, y=lane_y + 4.0, bays=bays, rows=rows, tiers=tiers,
                 bay_pitch=_BAY_PITCH)  # fmt: skip


@dataclass
class _Draw:
    """What the day's draws share: the random stream, the builder, the yard block's free
    cells, the container ids given out and the trucks counted so far."""

    rng: np.random.Generator
    builder: InstanceBuilder
    rails: float
    block: Block
    free: np.ndarray
    used: set[str] = field(default_factory=set)
    trucks: int = 0

    def cell_near(self, x: float) -> str:
        """A free cell within a few bays of ``x`` (the TOS plans yard cells near the
        wagon), the nearest bay first."""
        block, bays, free = self.block, self.block.bays, self.free
        home = int(np.clip((x - block.x) // block.bay_pitch, 0, bays - 1))
        for reach in range(bays):
            for bay in sorted({home - reach, home + reach}):
                if 0 <= bay < bays and free[bay].any():
                    cells = np.argwhere(free[bay])
                    r, t = cells[int(self.rng.integers(len(cells)))]
                    free[bay, r, t] = False
                    return f"block B1 bay {bay + 1} row {r + 1} tier {t + 1}"
        raise InvalidArgument("the yard block is full: fewer truck_moves or trains")

    def lane_near(self, x: float) -> str:
        """A lane spot a few metres from ``x``, off neither end of the rails."""
        spot = float(np.clip(x + self.rng.normal(0.0, 5.0), 5.0, self.rails - 5.0))
        return f"lane L1 x {spot:.1f}"

    def truck(self) -> str:
        """The next truck's id."""
        self.trucks += 1
        return f"TRK{self.trucks:05d}"

    def container(self) -> str:
        return container_id(self.rng, self.used)


def _train_and_its_boxes(
    draw: _Draw, turn: _Turn, wagons: int, x0: float, track_length: float, fill: float
) -> None:
    """A train on its track, its wagons somewhere along it, and the boxes each slot
    brings and takes away (the one it brings first)."""
    train_id, track, arrival, departure = turn
    builder = draw.builder
    length, slots = WAGON_80FT
    builder.add_train(train_id, f"T{track + 1}", arrival, departure)
    start = x0 + float(draw.rng.uniform(0.0, track_length - wagons * length))
    unloads, loads = 0, 0
    for w in range(wagons):
        car = f"{train_id}W{w + 1:02d}"
        x = round(start + w * length, 2)
        builder.add_flatcar(f"T{track + 1}", car, x=x, length=length, slots=slots,
                            train=train_id)  # fmt: skip
        for slot, offset in slots.items():
            place = f"flatcar {car} slot {slot}"
            for inbound in (True, False):
                if draw.rng.random() >= fill:
                    continue
                options, other = _train_box(draw, x + offset, arrival, departure)
                if inbound:
                    unloads += 1
                    move_id, origin, destination = f"{train_id}-U{unloads:02d}", place, other
                else:
                    loads += 1
                    move_id, origin, destination = f"{train_id}-L{loads:02d}", other, place
                builder.add_move(move_id, draw.container(), origin, destination, **options)


def _train_box(
    draw: _Draw, at: float, arrival: float, departure: float
) -> tuple[dict[str, object], str]:
    """A train box's weight and, for the :data:`DIRECT_SHARE` of them, its truck (by
    appointment while the train stands there); and its other end: that truck's lane
    spot, or a yard cell near the wagon's slot at ``at``."""
    rng = draw.rng
    options: dict[str, object] = {"weight": round(float(rng.uniform(6, 30)), 1)}
    if rng.random() < DIRECT_SHARE:
        options["truck"] = draw.truck()
        latest = max(arrival + 900.0, departure - 3600.0)
        options["release"] = round(float(rng.uniform(arrival, latest)), 1)
        return options, draw.lane_near(at)
    return options, draw.cell_near(at)


def _gate_trucks(draw: _Draw, truck_moves: int, hours: float) -> None:
    """Trucks by gate appointment through the day, each delivering a box to a yard cell
    or collecting one from it (half and half)."""
    rng, block = draw.rng, draw.block
    for g in range(truck_moves):
        x = float(rng.uniform(block.x, block.x + block.bays * block.bay_pitch))
        cell, lane = draw.cell_near(x), draw.lane_near(x)
        delivers = rng.random() < 0.5
        truck = draw.truck()
        draw.builder.add_move(
            f"G{g + 1:04d}",
            draw.container(),
            lane if delivers else cell,
            cell if delivers else lane,
            weight=round(float(rng.uniform(6, 30)), 1),
            release=round(float(rng.uniform(0.0, hours * 3600.0)), 1),
            truck=truck,
        )


def _cranes_along_the_tracks(
    builder: InstanceBuilder,
    cranes: int,
    x0: float,
    track_length: float,
    lane_y: float,
    rails: int,
    block: Block,
) -> None:
    """The RMGs, each starting over the lane in the middle of its equal stretch of the
    tracks, reaching from the first track to beyond the yard block."""
    y_hi = _reach_y(block)
    for k, x in enumerate(_crane_x(cranes, x0, track_length)):
        add_rmg(builder, f"RMG{k + 1}", (x, lane_y, 9.8), Reach(0.0, float(rails), 0.0, y_hi))


def _crane_x(cranes: int, x0: float, track_length: float) -> list[float]:
    """Where each crane starts: in the middle of its equal stretch of the tracks."""
    return [round(x0 + (k + 0.5) * track_length / cranes, 1) for k in range(cranes)]


def _reach_y(block: Block) -> float:
    """How far across the cranes reach: beyond the yard block."""
    return block.y + block.rows * block.row_pitch + 1.0


def _assumptions(
    tracks: int, track_length: float, block: Block, wagons: int, per_track: int, fill: float
) -> list[str]:
    bays, rows, tiers = block.bays, block.rows, block.tiers
    return [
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
