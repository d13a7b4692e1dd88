"""The instance: windows narrowed by trains, precedences between moves, which crane can
serve which move, and what an inconsistent instance is refused for."""

from __future__ import annotations

import dataclasses

import pytest

from yardopt import InstanceBuilder, ModelError, Reach
from yardopt.model import Hold, default_reach


def _builder(**crane_options) -> InstanceBuilder:
    b = InstanceBuilder("demo", rails_length=200, safety_distance=25.0)
    b.add_track("T1", y=4.0)
    b.add_train("TR1", "T1", 100.0, 1000.0)
    b.add_flatcar("T1", "W01", x=10, length=14.6, slots={"A": 7.3}, train="TR1")
    b.add_flatcar("T1", "W02", x=30, length=14.6, slots={"A": 7.3})
    b.add_lane("L1", y=20.0)
    b.add_crane("RMG1", start=(20, 10, 12), **crane_options)
    return b


def test_a_trains_box_waits_for_the_train_and_is_due_at_its_departure():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A", release=30.0, due=2000.0)
    b.add_move("M2", "C2", "flatcar W02 slot A", "lane L1 x 60", release=150.0)
    b.add_move("M3", "C3", "point x 50 y 12 z 3", "lane L1 x 70", not_before=400.0)
    inst = b.build()
    assert inst.window(0) == (100.0, 1000.0) and inst.train_of(0) == "TR1"
    assert inst.window(1) == (150.0, None) and inst.train_of(1) is None
    assert inst.window(2) == (400.0, None)
    # the truck's waiting starts at its own arrival; a box without a truck, when it may go
    assert inst.truck_arrival(0) == 30.0 and inst.truck_arrival(2) == 400.0
    assert inst.window_of_trains(0) == 100.0 and inst.window_of_trains(1) == 0.0
    assert inst.has_release_times


def test_a_box_dropped_where_another_is_picked_waits_for_it():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W02 slot A")
    b.add_move("M2", "C2", "flatcar W02 slot A", "lane L1 x 60")
    inst = b.build()
    assert inst.precedences == ((1, 0),)
    assert inst.move_index("M2") == 1
    with pytest.raises(KeyError, match="no move 'M9' in instance demo"):
        inst.move_index("M9")


def test_crane_can_serve_weighs_reach_height_and_the_moves_own_cranes():
    b = _builder()
    b.add_crane("RMG2", start=(180, 10, 12), reach=Reach(100, 200, 0, 30), capacity=10.0)
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W02 slot A", weight=20.0)
    b.add_move("M2", "C2", "lane L1 x 150", "lane L1 x 190", weight=5.0, cranes=("RMG2",))
    inst = b.build()
    rmg1, rmg2 = inst.cranes
    assert inst.crane_can_serve(rmg1, 0) and not inst.crane_can_serve(rmg2, 0)
    assert not inst.crane_can_serve(rmg1, 1) and inst.crane_can_serve(rmg2, 1)
    assert inst.crane_starts.shape == (2, 3) and not inst.crane_starts.flags.writeable


def test_default_reach_spans_the_rails_and_every_row_with_a_metre_to_spare():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W02 slot A")
    terminal = b.build().terminal
    assert default_reach(terminal, 10.0) == Reach(0.0, 200.0, 3.0, 21.0)
    assert default_reach(terminal, 30.0) == Reach(0.0, 200.0, 3.0, 31.0)


def _with(inst, **changes):
    return dataclasses.replace(inst, **changes)


@pytest.fixture
def inst():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A")
    b.add_move("M2", "C2", "flatcar W02 slot A", "lane L1 x 60")
    return b.build()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda i: {"cranes": ()}, "cranes: an instance needs at least one crane"),
        (lambda i: {"moves": ()}, "moves: an instance needs at least one move"),
        (lambda i: {"best_known": 0.0}, "best_known: must be > 0"),
        (lambda i: {"cranes": i.cranes * 2}, "cranes[1].id: id 'RMG1' is used twice"),
        (lambda i: {"moves": i.moves[:1] * 2}, "moves[1].id: id 'M1' is used twice"),
        (
            lambda i: {"moves": (i.moves[0], dataclasses.replace(i.moves[1], container="C1"))},
            "moves[1].container: container C1 is already moved by M1",
        ),
        (
            lambda i: {"cranes": (dataclasses.replace(i.cranes[0], reach=Reach(0, 300, 0, 30)),)},
            "cranes[0].reach.x: extends beyond the rails (0 to 200 m)",
        ),
        (
            lambda i: {"cranes": (i.cranes[0], dataclasses.replace(i.cranes[0], id="R2"))},
            "cranes[1].start: x 20 m is not 25 m (the safety distance) right of crane RMG1",
        ),
        (lambda i: {"reassign_cost": -1.0}, "reassign_cost: must be >= 0"),
        (
            lambda i: {
                "moves": (
                    i.moves[0],
                    dataclasses.replace(i.moves[1], destination=i.moves[0].destination),
                )
            },
            "moves[1].destination: flatcar W01 slot A is already the drop of move M1",
        ),
        (
            lambda i: {
                "moves": (i.moves[1], dataclasses.replace(i.moves[0], origin=i.moves[1].origin))
            },
            "moves[1].origin: flatcar W02 slot A is already the pick of move M2",
        ),
        (
            lambda i: {"moves": (dataclasses.replace(i.moves[0], due=50.0), i.moves[1])},
            "moves[0]: move M1 can start at 100 s at the earliest (its train or truck) but is "
            "due at 50 s",
        ),
        (
            lambda i: {"moves": (dataclasses.replace(i.moves[0], cranes=("R9",)), i.moves[1])},
            "moves[0].cranes: no crane 'R9' in the instance",
        ),
        (
            lambda i: {"moves": (dataclasses.replace(i.moves[0], weight=50.0), i.moves[1])},
            "moves[0].weight: 50 t exceeds every crane's capacity",
        ),
        (  # all moves are checked at once: the first that fails is named, by its rule
            lambda i: {"moves": (i.moves[0], dataclasses.replace(i.moves[1], weight=50.0))},
            "moves[1].weight: 50 t exceeds every crane's capacity",
        ),
        (
            lambda i: {
                "moves": (
                    i.moves[0],
                    dataclasses.replace(i.moves[1], cranes=("RMG1", "R9"), weight=50.0),
                )
            },
            "moves[1].cranes: no crane 'R9' in the instance",
        ),
        (
            lambda i: {"cranes": (dataclasses.replace(i.cranes[0], reach=Reach(0, 200, 0, 15)),)},
            "moves[0].origin: lane L1 x 40 at (40, 20) is outside every crane's reach",
        ),
        (
            lambda i: {"work_orders": (("M9", "RMG1"),)},
            "work_orders[0]: no move 'M9' in the instance",
        ),
        (
            lambda i: {"work_orders": (("M1", "R9"),)},
            "work_orders[0]: no crane 'R9' in the instance",
        ),
    ],
)
def test_an_inconsistent_instance_is_refused(inst, change, message):
    with pytest.raises(ModelError) as caught:
        _with(inst, **change(inst))
    assert str(caught.value).startswith(message)


def test_a_box_waiting_for_a_spreader_may_be_late_but_not_before_its_train():
    b = _builder()
    b.add_move("M1", "C1", "lane L1 x 40", "flatcar W01 slot A", not_before=1500.0)
    assert b.build().window(0) == (1500.0, 1000.0)


def test_work_orders_and_holds_are_kept(inst):
    held = dataclasses.replace(inst.cranes[0], hold=Hold(0.0, 60.0, 20.0, 40.0, 50.0, 20.0, 40.0))
    state = _with(inst, cranes=(held,), work_orders=[("M1", "RMG1")], reassign_cost=30.0)
    assert state.work_orders == (("M1", "RMG1"),) and state.cranes[0].ready == 60.0
