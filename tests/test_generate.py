"""Generators: seeded, valid, and scaling to thousands of moves; what they share (the
RMG, container ids) and ``with_cranes``. The day's generator is in test_generate_day."""

from __future__ import annotations

import numpy as np
import pytest

import yardopt
from yardopt import InvalidArgument
from yardopt.generate import (
    GENERATORS,
    LIEBHERR,
    RMG_SAFETY_DISTANCE,
    day,
    gcspet,
    mixed,
    prncs,
    with_cranes,
)
from yardopt.generate.equipment import container_id


def test_prncs_matches_the_request():
    inst = prncs(55, 50, seed=4)
    cars = inst.terminal.tracks[0].flatcars
    assert len(cars) == 50 and sum(len(c.slots) for c in cars) == 55
    assert all(m.kind == "truck->flatcar" and m.size_ft == 40 for m in inst.moves)
    assert all(m.release is not None for m in inst.moves)


def test_same_seed_same_instance_other_seed_other():
    assert mixed(60, seed=1).moves == mixed(60, seed=1).moves
    assert mixed(60, seed=1).moves != mixed(60, seed=2).moves


@pytest.mark.parametrize("n", [1, 7, 150, 600])
def test_mixed_is_valid_at_every_size(n):
    inst = mixed(n, seed=n)
    assert inst.n_moves == n
    kinds = {m.kind for m in inst.moves}
    assert kinds <= {
        "flatcar->yard",
        "flatcar->truck",
        "yard->flatcar",
        "truck->flatcar",
        "truck->yard",
        "yard->truck",
        "yard->yard",
    }
    yardopt.solve(inst, "nearest")  # buildable and solvable end to end


def test_bad_sizes():
    with pytest.raises(ValueError):
        prncs(10, 3)
    with pytest.raises(ValueError):
        mixed(0)


def test_a_seed_draws_the_same_boxes_as_it_always_has():
    # pinned draws: a change to the order of the random draws shows here
    first = prncs(5, seed=3).moves[:2]
    assert [(m.container, m.release, str(m.origin)) for m in first] == [
        ("DACU4521266", 0.0, "lane L1 x 27.8"),
        ("JROU1728325", 70.1, "lane L1 x 42.1"),
    ]
    first = mixed(5, seed=3).moves[:2]
    assert [(m.container, str(m.origin), str(m.destination)) for m in first] == [
        ("JYEU7973581", "flatcar W001 slot A", "block B1 bay 11 row 1 tier 1"),
        ("EETU3308524", "flatcar W002 slot A", "block B1 bay 11 row 1 tier 3"),
    ]


def test_container_ids_are_new_and_look_like_iso_6346():
    rng, used = np.random.default_rng(0), set()
    ids = [container_id(rng, used) for _ in range(500)]
    assert len(set(ids)) == 500 and used == set(ids)
    assert all(len(i) == 11 and i[3] == "U" and i[4:].isdigit() and i[:3].isalpha() for i in ids)


def test_prncs_and_mixed_are_worked_by_one_liebherr_rmg():
    for inst in (prncs(20, seed=1), mixed(20, seed=1)):
        (crane,) = inst.cranes
        assert crane.id == "RMG1" and crane.travel_height == 9.8
        assert (crane.gantry, crane.trolley, crane.hoist) == tuple(LIEBHERR.values())
        assert crane.reach.x_max == inst.terminal.rails_length
        assert any("Liebherr" in a for a in inst.assumptions)


def test_mixed_gives_each_slot_and_cell_to_one_move_and_trucks_the_spot_beside():
    inst = mixed(300, seed=5)
    places = [p for m in inst.moves for p in (m.origin, m.destination) if p.kind != "lane"]
    assert len(places) == len(set(places))
    for i, move in enumerate(inst.moves):
        if move.truck is not None:
            lane, other = (0, 1) if move.origin.kind == "lane" else (1, 0)
            spot = (inst.picks, inst.drops)[lane][i][0]
            box = (inst.picks, inst.drops)[other][i][0]
            assert abs(spot - box) < 30.0 or spot in (5.0, inst.terminal.rails_length - 5.0)


def test_with_cranes_spreads_copies_of_the_first_crane_over_longer_rails():
    inst = prncs(30, seed=2)
    three = with_cranes(inst, 3)
    length = inst.terminal.rails_length
    assert three.name == f"{inst.name}_3rmg" and three.best_known is None
    assert [c.id for c in three.cranes] == ["RMG1", "RMG2", "RMG3"]
    assert [c.start[0] for c in three.cranes] == pytest.approx(
        [(k + 0.5) * length / 3 for k in range(3)]
    )
    assert three.terminal.rails_length == length + 2 * RMG_SAFETY_DISTANCE
    assert three.terminal.safety_distance == RMG_SAFETY_DISTANCE
    assert all(c.reach.x_max == three.terminal.rails_length for c in three.cranes)
    assert three.moves == inst.moves and len(three.assumptions) == len(inst.assumptions) + 1
    assert with_cranes(inst, 1) is inst


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: prncs(0), "n_containers must be >= 1"),
        (lambda: prncs(10, 3), "n_flatcars must lie between n_containers / 2 and n_containers"),
        (lambda: mixed(0), "n_moves must be >= 1"),
        (lambda: with_cranes(prncs(5), 0), "n_cranes must be >= 1"),
        (lambda: with_cranes(prncs(5), 9), "9 cranes do not fit 25 m apart on the rails"),
        (lambda: gcspet(0), "n_jobs and n_cranes must be >= 1"),
        (lambda: gcspet(10, 2, truck_share=1.5), "truck_share must lie in [0, 1]"),
        (lambda: gcspet(4, 3), "3 cranes do not fit two bays apart over 4 positions"),
    ],
)
def test_impossible_requests_are_refused_in_one_line(call, message):
    with pytest.raises(InvalidArgument) as caught:
        call()
    assert str(caught.value) == message


def test_the_generators_by_name():
    assert GENERATORS == {"prncs": prncs, "mixed": mixed, "day": day}
