"""The day's generator step by step: the trains' turns, each slot's boxes, yard cells
near the wagon, the gate trucks, the cranes along the tracks, and what it refuses."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from yardopt import InstanceBuilder, InvalidArgument
from yardopt.generate import DIRECT_SHARE, RMG_SAFETY_DISTANCE, WAGON_80FT, day
from yardopt.generate.terminal_day import _Draw, _draw_turns, _yard_block


@pytest.fixture(scope="module")
def small_day():
    return day(trains=2, wagons=3, truck_moves=4, cranes=2, hours=8.0, tracks=2, seed=4)


def test_a_seed_draws_the_same_day_as_it_always_has(small_day):
    # pinned draws: a change to the order of the random draws shows here
    first = small_day.moves[0]
    assert (first.id, first.container, str(first.destination), first.release) == (
        "TR01-U01", "IXBU4771535", "lane L1 x 439.9", 16274.8,
    )  # fmt: skip
    assert [(t.id, t.arrival, t.departure) for t in small_day.terminal.trains] == [
        ("TR01", 6790.0, 21271.6),
        ("TR02", 7029.0, 18411.0),
    ]
    assert [m.container for m in small_day.moves if m.id.startswith("G")] == [
        "XVIU0404802", "YGYU9631421", "ZTJU0319351", "ABIU9250763",
    ]  # fmt: skip


def test_turns_on_a_track_follow_each_other_within_the_day():
    rng = np.random.default_rng(1)
    turns = _draw_turns(rng, trains=9, tracks=3, hours=24.0)
    assert [t[2] for t in turns] == sorted(t[2] for t in turns)
    assert sorted(t[0] for t in turns) == [f"TR{i:02d}" for i in range(1, 10)]
    for _, group in itertools.groupby(sorted(turns, key=lambda t: (t[1], t[2])), lambda t: t[1]):
        group = list(group)
        assert all(a[3] + 1800.0 <= b[2] for a, b in itertools.pairwise(group))
    # at most 5 h, and at least 1.5 h, on the track
    assert all(5400.0 <= t[3] - t[2] <= 5 * 3600.0 + 0.1 for t in turns)


def test_each_slot_brings_before_it_takes_and_every_train_box_is_due_at_departure(small_day):
    departures = {t.id: t.departure for t in small_day.terminal.trains}
    for i in range(small_day.n_moves):
        train = small_day.train_of(i)
        if train is not None:
            assert small_day.window(i)[1] == departures[train]
    unloads = {m.origin: i for i, m in enumerate(small_day.moves) if "-U" in m.id}
    loads = {m.destination: i for i, m in enumerate(small_day.moves) if "-L" in m.id}
    assert unloads.keys() & loads.keys()
    for place in unloads.keys() & loads.keys():
        assert (unloads[place], loads[place]) in small_day.precedences


def test_direct_boxes_have_a_truck_and_the_trucks_are_numbered_in_order():
    inst = day(trains=6, wagons=10, truck_moves=50, cranes=2, hours=24.0, seed=2)
    trucks = [m.truck for m in inst.moves if m.truck is not None]
    assert trucks == [f"TRK{k:05d}" for k in range(1, len(trucks) + 1)]
    train_boxes = [m for m in inst.moves if not m.id.startswith("G")]
    direct = sum(m.truck is not None for m in train_boxes) / len(train_boxes)
    assert abs(direct - DIRECT_SHARE) < 0.1
    gate = [m for m in inst.moves if m.id.startswith("G")]
    assert len(gate) == 50 and all(m.kind in ("truck->yard", "yard->truck") for m in gate)
    assert all(m.release is not None and 0 <= m.release <= 24 * 3600 for m in gate)


def test_a_cell_near_a_wagon_is_the_nearest_free_bay_and_then_spent():
    block = _yard_block(1, 1, 0, 0.5, 65.0, 0.0, 10.0)
    assert (block.bays, block.rows, block.tiers) == (10, 2, 3)
    draw = _Draw(np.random.default_rng(0), InstanceBuilder("d", 100.0), 100.0, block,
                 np.ones((10, 2, 3), bool))  # fmt: skip
    cells = [draw.cell_near(20.0) for _ in range(6)]
    assert all(c.startswith("block B1 bay 4 ") for c in cells) and len(set(cells)) == 6
    assert draw.cell_near(20.0).startswith(("block B1 bay 3 ", "block B1 bay 5 "))
    draw.free[:] = False
    with pytest.raises(InvalidArgument, match="the yard block is full"):
        draw.cell_near(20.0)
    assert draw.truck() == "TRK00001" and draw.truck() == "TRK00002"


def test_the_cranes_are_spread_along_the_tracks_and_park_beyond_them():
    inst = day(trains=4, wagons=10, truck_moves=10, cranes=3, hours=24.0, seed=0)
    parking = 2 * RMG_SAFETY_DISTANCE
    assert inst.terminal.rails_length == 30 + 700 + 30 + 2 * parking
    x0 = 30 + parking
    assert [c.start[0] for c in inst.cranes] == [round(x0 + (k + 0.5) * 700 / 3, 1) for k in
                                                 range(3)]  # fmt: skip
    assert inst.terminal.safety_distance == RMG_SAFETY_DISTANCE
    lane_y = inst.terminal.lanes[0].y
    assert all(c.start[1] == lane_y and c.reach.x_max == inst.terminal.rails_length
               for c in inst.cranes)  # fmt: skip


def test_a_big_day_says_its_block_stands_in_for_other_stacks():
    inst = day(trains=8, wagons=25, truck_moves=3000, cranes=1, hours=24.0, seed=0)
    assert inst.terminal.blocks[0].rows > 12
    assert any("stand in for the terminal's other stacks" in a for a in inst.assumptions)
    length, slots = WAGON_80FT
    assert all(len(c.slots) == len(slots) and c.length == length
               for t in inst.terminal.tracks for c in t.flatcars)  # fmt: skip


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"trains": 0}, "trains must be a whole number >= 1, got 0"),
        ({"wagons": 2.0}, "wagons must be a whole number >= 1, got 2.0"),
        ({"cranes": True}, "cranes must be a whole number >= 1, got True"),
        ({"tracks": -1}, "tracks must be a whole number >= 1, got -1"),
        ({"truck_moves": -1}, "truck_moves must be a whole number >= 0, got -1"),
        ({"hours": float("inf")}, "hours must be > 0, got inf"),
        ({"fill": 0}, "fill must lie in (0, 1], got 0"),
        ({"wagons": 40}, "40 wagons of 26.4 m do not fit a 700 m track"),
        ({"trains": 40, "tracks": 1, "hours": 10.0},
         "40 trains on 1 tracks in 10 h leave a train less than 1.5 h on its track: more "
         "tracks or hours, or fewer trains"),
        ({"trains": 2, "truck_moves": 100_000, "cranes": 1, "tracks": 1, "hours": 10.0},
         "truck_moves: a day of 2 trains of 25 wagons lays out at most 20,391 gate trucks on "
         "one terminal (its yard block, 107 bays by at most 64 rows of 3 tiers, holds 20,544 "
         "boxes), got 100,000"),
    ],
)  # fmt: skip
def test_impossible_days_are_refused_in_one_line(kwargs, message):
    with pytest.raises(InvalidArgument) as caught:
        day(**kwargs)
    assert str(caught.value) == message
