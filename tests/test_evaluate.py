"""The evaluator: hand-worked times on the 10-move case, and properties on random plans."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from yardopt import InstanceBuilder, UnsupportedProblem, evaluate, schedule_problems
from yardopt.errors import ModelError

# ten_moves crane: gantry 2 m/s, 0.5 m/s^2 (full speed after 8 m); trolley 1 m/s, 0.5
# (after 2 m); hoist 1 m/s empty (after 2 m), 0.5 m/s loaded (after 0.5 m), 0.5 m/s^2;
# travel height 8 m; lock 5 s, unlock 5 s. Spreader heights: flatcar 1 + 2.5 = 3.5 m,
# truck 1.5 + 2.5 = 4 m, block tier t: 2.5 t m.


def test_first_two_moves_by_hand(ten_moves):
    order = ["M01", "M03", "M02", "M04", "M05", "M06", "M07", "M08", "M09", "M10"]
    rows = evaluate(ten_moves, [order]).timeline.set_index("move")
    # M01: start (0, 12, 8) -> truck (20, 20, 4): XY max(20/2 + 4, 8 + 2) = 14, lower 4 + 2
    m01 = rows.loc["M01"]
    assert m01.start == 0 and m01.empty_travel == pytest.approx(20.0)
    assert m01.pick == pytest.approx(20.0) and m01.crane_wait == 0
    # loaded to W01 A (15, 4, 3.5): lift 4 m at 0.5 m/s = 2*4 + 1 = 9; XY max(2 sqrt(10),
    # 16 + 2) = 18; lower 4.5 m = 10; after lock 5 s the box lands at 20 + 5 + 37 = 62
    assert m01.loaded_travel == pytest.approx(37.0)
    assert m01["drop"] == pytest.approx(62.0) and m01.end == pytest.approx(67.0)
    assert m01.truck_wait == pytest.approx(20.0)  # truck there at 0, picked at 20
    # M03: (15, 4, 3.5) -> block B1 bay 1 row 1 tier 1 (103, 9.5, 2.5): lift 4.5 + 2 = 6.5,
    # XY max(88/2 + 4, 5.5 + 2) = 48, lower 5.5 + 2 = 7.5 -> 62 s, arrive at 129
    m03 = rows.loc["M03"]
    assert m03.empty_travel == pytest.approx(62.0) and m03.arrive == pytest.approx(129.0)
    # loaded to W01 B (25, 4, 3.5): lift 5.5 = 12, XY max(78/2 + 4, 7.5) = 43, lower 10
    assert m03.loaded_travel == pytest.approx(65.0) and m03.end == pytest.approx(204.0)
    assert math.isnan(m03.truck_wait)


def test_crane_waits_for_a_late_truck(ten_moves):
    order = ["M02", "M01", "M03", "M04", "M05", "M06", "M07", "M08", "M09", "M10"]
    m02 = evaluate(ten_moves, [order]).timeline.iloc[0]
    # start -> truck (40, 20, 4): XY max(40/2 + 4, 10) = 24, lower 6 -> arrive 30; truck at 100
    assert m02.arrive == pytest.approx(30.0)
    assert m02.crane_wait == pytest.approx(70.0) and m02.pick == pytest.approx(100.0)
    assert m02.truck_wait == pytest.approx(0.0)


def test_kpis_add_up(ten_moves):
    schedule = evaluate(ten_moves, [list(range(10))])
    k, t = schedule.kpis, schedule.timeline
    assert k["makespan"] == pytest.approx(t["end"].iloc[-1])
    assert k["makespan"] == pytest.approx(
        k["empty_travel"] + k["crane_wait"] + k["loaded_travel"] + k["handling"]
    )
    assert k["handling"] == pytest.approx(10 * (5 + 5))
    assert k["moves"] == 10
    assert k["truck_wait_max"] >= k["truck_wait_mean"] >= 0


def test_lateness_is_counted(ten_moves):
    # M06 is due at 1500 s: put it last after a long detour order
    order = [m.id for m in ten_moves.moves if m.id != "M06"] + ["M06"]
    k = evaluate(ten_moves, [order]).kpis
    t = evaluate(ten_moves, [order]).timeline.set_index("move")
    assert (k["due_violations"] == 1) == (t.loc["M06", "end"] > 1500)


def test_routes_must_cover_every_move(ten_moves):
    with pytest.raises(ValueError, match="exactly once"):
        evaluate(ten_moves, [["M01", "M02"]])


# --------------------------------------------------------------- properties


@st.composite
def random_yard(draw):
    """A random one-crane instance over one track, a lane and a block."""
    n = draw(st.integers(1, 8))
    b = InstanceBuilder("random", rails_length=400)
    b.add_track("T1", y=3.0, deck_height=draw(st.floats(0.8, 1.5)))
    for w in range(n):
        b.add_flatcar("T1", f"W{w}", x=10 + 30 * w, length=14.6, slots={"A": 7.3})
    b.add_lane("L1", y=draw(st.floats(15, 30)))
    from yardopt import AxisLimits, HoistLimits

    b.add_crane(
        "C",
        start=(draw(st.floats(0, 400)), 10.0, 12.0),
        gantry=AxisLimits(draw(st.floats(0.5, 3)), draw(st.floats(0.05, 1))),
        trolley=AxisLimits(draw(st.floats(0.5, 2)), draw(st.floats(0.05, 1))),
        hoist=HoistLimits(
            draw(st.floats(0.2, 1)), draw(st.floats(0.5, 2)), draw(st.floats(0.1, 1))
        ),
        lock_time=draw(st.floats(0, 20)),
        unlock_time=draw(st.floats(0, 20)),
    )
    for i in range(n):
        release = draw(st.one_of(st.none(), st.floats(0, 2000)))
        b.add_move(
            f"M{i}",
            f"C{i}",
            f"lane L1 x {draw(st.floats(0, 400)):.2f}",
            f"flatcar W{i} slot A",
            release=release,
        )
    inst = b.build()
    order = draw(st.permutations(list(range(n))))
    return inst, order


@given(random_yard())
def test_evaluated_schedules_pass_the_validator(case):
    inst, order = case
    schedule = evaluate(inst, [order])
    assert schedule_problems(inst, schedule.timeline) == []


@given(random_yard())
def test_timeline_invariants(case):
    inst, order = case
    t = evaluate(inst, [order]).timeline
    assert (t["start"].diff().dropna() > 0).all() or len(t) == 1
    assert (t["pick"] >= t["arrive"] - 1e-9).all()
    release = t["release"].fillna(0)
    assert (t["pick"] >= release - 1e-9).all()
    # the crane never waits more than it must: it picks as soon as it may
    assert np.allclose(t["pick"], np.maximum(t["arrive"], release))
    assert np.allclose(t["start"].iloc[1:].to_numpy(), t["end"].iloc[:-1].to_numpy())


@given(random_yard())
def test_loaded_travel_does_not_depend_on_order(case):
    inst, order = case
    a = evaluate(inst, [order]).kpis
    b = evaluate(inst, [sorted(order)]).kpis
    assert a["loaded_travel"] == pytest.approx(b["loaded_travel"])
    assert a["handling"] == pytest.approx(b["handling"])


def _two_cranes():
    b = InstanceBuilder("two", rails_length=200, safety_distance=30)
    b.add_track("T1", y=3.0)
    b.add_flatcar("T1", "W1", x=10, length=14.6, slots={"A": 7.3})
    b.add_flatcar("T1", "W2", x=60, length=14.6, slots={"A": 7.3})
    b.add_flatcar("T1", "W3", x=150, length=14.6, slots={"A": 7.3})
    b.add_flatcar("T1", "W4", x=85, length=14.6, slots={"A": 7.3})
    b.add_lane("L1", y=20)
    b.add_crane("C1", start=(0, 10, 12))
    b.add_crane("C2", start=(150, 10, 12))
    b.add_move("M1", "B1", "lane L1 x 17", "flatcar W1 slot A")
    b.add_move("M2", "B2", "lane L1 x 67", "flatcar W2 slot A")
    b.add_move("M3", "B3", "lane L1 x 157", "flatcar W3 slot A")
    b.add_move("M4", "B4", "lane L1 x 92", "flatcar W4 slot A")
    return b.build()


def test_two_cranes_are_timed_without_crossing():
    inst = _two_cranes()
    # M2 (x = 67) and M4 (x = 92) are 25 m apart, closer than the 30 m the cranes
    # keep: whoever comes second waits for the first to finish and make room
    s = evaluate(inst, [["M2", "M1"], ["M4", "M3"]])
    assert schedule_problems(inst, s.timeline, trajectories=s.trajectories) == []
    t = s.timeline.set_index("move")
    first, second = sorted(["M2", "M4"], key=lambda m: t.loc[m, "pick"])
    assert t.loc[second, "interference_wait"] > 0
    assert t.loc[second, "pick"] >= t.loc[first, "end"]
    assert set(s.trajectories["crane"]) == {"C1", "C2"}
    apart = evaluate(inst, [["M1", "M2"], ["M4", "M3"]])
    assert schedule_problems(inst, apart.timeline, trajectories=apart.trajectories) == []
    assert apart.kpis["interference_wait"] <= s.kpis["interference_wait"]
    # the trajectories are required, and a shifted one is caught
    with pytest.raises(UnsupportedProblem, match="trajectories"):
        schedule_problems(inst, s.timeline)
    bent = s.trajectories.copy()
    bent.loc[bent["crane"] == "C2", "x"] = 40.0
    assert schedule_problems(inst, s.timeline, trajectories=bent)


def test_two_crane_instances_need_a_safety_distance_and_rail_order():
    with pytest.raises(ModelError, match="safety_distance"):
        b = InstanceBuilder("two", rails_length=200)
        b.add_track("T1", y=3.0)
        b.add_flatcar("T1", "W1", x=10, length=14.6, slots={"A": 7.3})
        b.add_crane("C1", start=(0, 10, 12))
        b.add_crane("C2", start=(150, 10, 12))
        b.add_move("M1", "B1", "lane L1 x 17", "flatcar W1 slot A")
        b.add_lane("L1", y=20)
        b.build()
    inst = _two_cranes()
    import dataclasses

    with pytest.raises(ModelError, match="rail order"):
        dataclasses.replace(inst, cranes=inst.cranes[::-1])


def test_double_cycles_are_counted_and_priced(ten_moves):
    from yardopt.timing.evaluate import double_cycles, single_cycle_routes, train_side

    sides = [train_side(ten_moves, i) for i in range(ten_moves.n_moves)]
    unloads = [i for i, s in enumerate(sides) if s == -1]
    loads = [i for i, s in enumerate(sides) if s == 1]
    others = [i for i, s in enumerate(sides) if s == 0]
    assert unloads and loads
    paired = []
    for u, v in zip(unloads, loads, strict=False):
        paired += [u, v]
    rest = [i for i in range(ten_moves.n_moves) if i not in paired]
    plan = [paired + rest]
    assert double_cycles(ten_moves, plan) == min(len(unloads), len(loads))
    single = single_cycle_routes(ten_moves, plan)
    assert sorted(single[0]) == list(range(ten_moves.n_moves))
    assert double_cycles(ten_moves, single) <= 1  # one turn from unloading to loading
    assert [sides[i] for i in single[0]] == sorted(sides)
    assert others == [i for i in single[0] if sides[i] == 0]
    import yardopt

    result = yardopt.solve(ten_moves, "nearest")
    order = [[n - 1 for n in result.routes[0]]]
    saving = evaluate(ten_moves, single_cycle_routes(ten_moves, order))
    assert result.kpis["double_cycle_saving"] == pytest.approx(
        saving.kpis["makespan"] - result.kpis["makespan"]
    )
