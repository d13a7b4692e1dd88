"""Re-planning: what started stays, the rest is planned again from where cranes stand.

Every whole day a re-plan returns is checked here by the validator directly (with the
outages), besides the check ``replan`` makes itself.
"""

from __future__ import annotations

import importlib
import time

import pandas as pd
import pytest

import yardopt
from tests.conftest import DATA
from yardopt.api import CheckPace
from yardopt.day.events import Event, apply_events
from yardopt.day.replanning import Plan, read_plan, replan, residual
from yardopt.errors import InvalidArgument, ModelError
from yardopt.timing.validate import schedule_problems

NOW = 3000.0


@pytest.fixture(scope="module")
def day():
    return yardopt.read_instance(DATA / "day_small.yaml")


@pytest.fixture(scope="module")
def morning(day):
    return yardopt.solve(day, "nearest")


@pytest.fixture(scope="module")
def one_crane(prncs_55):
    return prncs_55, yardopt.solve(prncs_55, "nearest")


def _valid(instance, events, now, result):
    state = apply_events(instance, events, now)
    problems = schedule_problems(
        state.instance, result.schedule, trajectories=result.trajectories, outages=state.outages
    )
    assert problems == []


def _started(plan, now):
    return plan.schedule[plan.schedule["pick"] < now]


def _key(frame):
    cols = ["move", "crane", "start", "pick", "drop", "end"]
    return frame[cols].sort_values("move").reset_index(drop=True)


@pytest.mark.parametrize("solver", ["fleet", "nearest", "fcfs", "static"])
def test_frozen_moves_never_move(day, morning, solver):
    result = replan(day, morning, [], NOW, solver=solver, time_limit=2.0)
    before = _started(morning, NOW)
    after = result.schedule[result.schedule["move"].isin(before["move"])]
    assert len(before) > 0
    pd.testing.assert_frame_equal(_key(before), _key(after))
    _valid(day, [], NOW, result)
    # everything else starts no earlier than now on a crane free by then
    rest = result.schedule[~result.schedule["move"].isin(before["move"])]
    assert (rest["pick"] >= NOW - 1e-6).all()


def test_a_cancelled_move_disappears(day, morning):
    open_ = morning.schedule[morning.schedule["pick"] > NOW + 600]
    gone = str(open_.sort_values("pick").iloc[0]["move"])
    events = [Event(NOW - 60, "cancel", move=gone)]
    result = replan(day, morning, events, NOW, time_limit=1.0)
    assert gone not in set(result.schedule["move"])
    assert len(result.schedule) == day.n_moves - 1
    _valid(day, events, NOW, result)


def test_a_crane_out_of_service_does_nothing_in_its_window(day, morning):
    crane = day.cranes[0].id
    events = [Event(NOW, "crane_down", crane=crane, until=NOW + 3600)]
    result = replan(day, morning, events, NOW, time_limit=1.0)
    mine = result.schedule[result.schedule["crane"] == crane]
    during = mine[(mine["pick"] >= NOW) & (mine["pick"] < NOW + 3600)]
    assert during.empty
    # its gantry stands still through the window
    path = result.trajectories[result.trajectories["crane"] == crane]
    inside = path[(path["t"] > NOW) & (path["t"] < NOW + 3600)]
    x_now = float(pd.Series(path["x"].values, index=path["t"].values).loc[:NOW].iloc[-1])
    assert (inside["x"] - x_now).abs().max() < 1e-6 if len(inside) else True
    _valid(day, events, NOW, result)


def test_an_outage_that_begins_later_asks_to_replan_then(day, morning):
    events = [Event(NOW, "crane_down", crane=day.cranes[0].id, at=NOW + 600, until=NOW + 900)]
    with pytest.raises(ModelError, match="re-plan when it begins"):
        replan(day, morning, events, NOW)


@pytest.mark.parametrize("late", [1.0, 60.0, 600.0], ids=["1s", "1min", "10min"])
def test_an_outage_learnt_late_stops_the_crane_where_it_was_when_it_began(day, morning, late):
    # a live service re-plans seconds or minutes after an outage began; the old plan had
    # the crane travel and pick meanwhile, which did not happen
    crane = day.cranes[0].id
    began = NOW - late
    events = [Event(began, "crane_down", crane=crane, at=began, until=NOW + 1800)]
    result = replan(day, morning, events, NOW, time_limit=1.0)
    _valid(day, events, NOW, result)
    old = morning.schedule
    picked_since = old[(old["crane"] == crane) & (old["pick"] >= began) & (old["pick"] < NOW)]
    rows = result.schedule.set_index("move")
    for move in picked_since["move"]:  # open again, and not picked while the crane was down
        pick = float(rows.at[move, "pick"])
        assert pick >= NOW - 1e-6 or rows.at[move, "crane"] != crane
    mine = result.schedule[result.schedule["crane"] == crane]
    assert not ((mine["pick"] >= began) & (mine["pick"] < NOW + 1800 - 1e-6)).any()


def test_an_outage_over_before_the_replan_still_undoes_what_the_plan_had_the_crane_do(day, morning):
    crane = day.cranes[0].id
    events = [
        Event(NOW - 600, "crane_down", crane=crane, at=NOW - 600, until=NOW + 3600),
        Event(NOW - 120, "crane_up", crane=crane),
    ]
    result = replan(day, morning, events, NOW, time_limit=1.0)
    _valid(day, events, NOW, result)
    mine = result.schedule[result.schedule["crane"] == crane]
    assert not ((mine["pick"] >= NOW - 600) & (mine["pick"] < NOW - 120)).any()


def test_an_outage_the_plan_already_keeps_to_is_not_undone_again(day, morning):
    # the second re-plan's plan was made knowing the outage: what it had the crane do
    # after the outage ended happened, and stays
    crane = day.cranes[0].id
    events = [Event(NOW - 60, "crane_down", crane=crane, at=NOW - 60, until=NOW + 300)]
    first = replan(day, morning, events, NOW, time_limit=1.0)
    later = NOW + 1800
    second = replan(day, first, events, later, time_limit=1.0)
    _valid(day, events, later, second)
    kept = _key(_started(Plan.of(first), later))
    again = second.schedule[second.schedule["move"].isin(kept["move"])]
    pd.testing.assert_frame_equal(_key(again), kept)


def test_a_late_truck_is_waited_for_and_the_day_stays_valid(day, morning):
    move = morning.schedule[(morning.schedule["pick"] > NOW + 300)]
    move = move[move["truck"].fillna("") != ""].sort_values("pick").iloc[0]
    events = [Event(NOW, "truck_arrival", move=str(move["move"]), at=float(move["pick"]) + 1800)]
    result = replan(day, morning, events, NOW, time_limit=1.0)
    row = result.schedule[result.schedule["move"] == move["move"]].iloc[0]
    assert row["pick"] >= float(move["pick"]) + 1800 - 1e-6
    _valid(day, events, NOW, result)


def test_a_new_move_is_planned(day, morning):
    from yardopt.io.instance_file import parse_move

    new = parse_move(
        {
            "id": "X1",
            "container": "ABCU1234560",
            "from": "block B1 bay 20 row 1 tier 3",
            "to": "lane L1 x 210",
            "release": NOW + 400,
        },
        "",
    )
    events = [Event(NOW - 100, "new_move", move="X1", new=new)]
    result = replan(day, morning, events, NOW, time_limit=1.0)
    assert "X1" in set(result.schedule["move"])
    assert "1 new" in result.message
    _valid(day, events, NOW, result)


def test_a_delayed_move_ends_later_and_the_crane_waits_for_it(day, morning):
    under_way = morning.schedule[(morning.schedule["pick"] < NOW) & (morning.schedule["end"] > NOW)]
    if under_way.empty:  # pick a time inside a move instead
        row = morning.schedule[morning.schedule["pick"] > NOW].iloc[0]
    else:
        row = under_way.iloc[0]
    now = float(row["pick"]) + 1.0
    events = [Event(now, "move_delay", move=str(row["move"]), extra=120.0)]
    result = replan(day, morning, events, now, time_limit=1.0)
    done = result.schedule[result.schedule["move"] == row["move"]].iloc[0]
    assert done["end"] == pytest.approx(float(row["end"]) + 120.0)
    assert done["delay"] == pytest.approx(120.0)
    _valid(day, events, now, result)
    # a second re-plan does not add the delay again
    again = replan(day, result, events, now + 10, time_limit=1.0)
    second = again.schedule[again.schedule["move"] == row["move"]].iloc[0]
    assert second["end"] == pytest.approx(done["end"])


def test_stability_keeps_work_orders_on_their_cranes(day, morning):
    # a crane's outage pushes its hour's work elsewhere unless keeping it is worth more
    crane = day.cranes[1].id
    events = [Event(NOW, "crane_down", crane=crane, until=NOW + 1200)]
    runs = {
        price: replan(
            day, morning, events, NOW, time_limit=None, max_iterations=400, stability=price, seed=1
        )
        for price in (0.0, 5000.0)
    }
    assert runs[5000.0].kpis["reassigned_moves"] <= runs[0.0].kpis["reassigned_moves"]
    assert "reassigned" in "".join(runs[5000.0].cost.names)
    assert "work orders" in runs[5000.0].message
    for result in runs.values():
        _valid(day, events, NOW, result)


def test_same_seed_same_plan(day, morning):
    events = [Event(NOW, "crane_down", crane=day.cranes[0].id, until=NOW + 900)]
    a, b = (
        replan(day, morning, events, NOW, time_limit=None, max_iterations=300, seed=3)
        for _ in range(2)
    )
    assert a.routes == b.routes
    pd.testing.assert_frame_equal(a.schedule, b.schedule)


def test_one_crane_on_its_way_reaches_its_pick_first(one_crane):
    instance, plan = one_crane
    rows = plan.schedule
    row = rows[rows["arrive"] - rows["start"] > 20].iloc[3]
    now = float(row["start"]) + 5.0  # on its way to row's pick
    result = replan(instance, plan, [], now, solver="nearest")
    _valid(instance, [], now, result)
    done = result.schedule
    first = done[done["pick"] >= now].sort_values("pick").iloc[0]
    # it gets to that pick first (one rest-to-rest motion), and the travel there is
    # booked on its next move
    assert first["start"] >= float(row["arrive"]) - 1e-6
    assert first["empty_travel"] >= float(row["arrive"] - row["start"]) - 1e-6


def test_the_solver_runs_on_the_calls_one_clock(day, morning):
    began = time.perf_counter() - 0.5  # the caller's limit began half a second ago
    result = replan(day, morning, [], NOW, time_limit=1.5, started=began)
    # the search's times count from the call's start, not from a clock of its own
    assert result.history and result.history[0][0] >= 0.5
    assert result.history[-1][0] <= 1.5 * 1.1 + 1 and result.runtime >= 0.5


def test_the_merge_s_share_is_forecast_from_the_time_the_day_took_to_get_ready(
    day, morning, monkeypatch
):
    """The reserve kept back for merging and validating the whole day is the seconds
    spent getting the day ready for the solver (events, plan, residual) times
    MERGE_PER_READY (and the spare), so a loaded machine keeps back more; the merge's
    own time is measured against that forecast for the next re-plans."""
    module = importlib.import_module("yardopt.day.replanning.replan")
    pace = CheckPace()  # this test's own: what the process's other merges took is not
    monkeypatch.setattr(module, "MERGE_PACE", pace)
    kept: list[float] = []
    solve = module.solve
    monkeypatch.setattr(
        module, "solve", lambda *a, **k: kept.append(k["reserve"]) or solve(*a, **k)
    )
    began = time.perf_counter()
    replan(day, morning, [], NOW, time_limit=1.0)
    wall = time.perf_counter() - began
    assert len(kept) == 1 and 0 < kept[0] < module.MERGE_PER_READY * CheckPace.SPARE * wall
    assert len(pace.ratios) == (1 if kept[0] >= CheckPace.SPARE * CheckPace.SHORTEST else 0)
    replan(day, morning, [], NOW, time_limit=1.0, checked=False)  # no validation: not measured
    assert len(pace.ratios) <= 1


def test_the_plan_file_round_trips(tmp_path, day, morning):
    path = tmp_path / "plan.csv"
    morning.schedule.to_csv(path, index=False)
    morning.trajectories.to_csv(tmp_path / "plan.trajectories.csv", index=False)
    plan = read_plan(path)
    assert plan.trajectories is not None
    result = replan(day, plan, [], NOW, solver="static")
    _valid(day, [], NOW, result)


@pytest.mark.parametrize(
    ("content", "problem"),
    [("crane,seq\nRMG1,0\n", "column missing"), ("", "not a readable CSV")],
)
def test_bad_plan_files(tmp_path, content, problem):
    path = tmp_path / "plan.csv"
    path.write_text(content)
    with pytest.raises(ModelError, match=problem):
        read_plan(path)


@pytest.mark.parametrize(
    ("kwargs", "problem"),
    [({"now": -1.0}, "now"), ({"now": float("nan")}, "now"), ({"stability": -5.0}, "stability")],
)
def test_bad_arguments(day, morning, kwargs, problem):
    with pytest.raises(InvalidArgument, match=problem):
        replan(day, morning, [], **({"now": NOW} | kwargs))


def test_an_event_contradicting_what_was_done_is_refused(day, morning):
    done = _started(morning, NOW)
    train_move = done[done["train"].fillna("") != ""].iloc[0]
    events = [Event(NOW, "train_arrival", train=str(train_move["train"]), at=NOW + 100)]
    with pytest.raises(ModelError, match="before the events let it start"):
        replan(day, morning, events, NOW)


def test_the_residual_holds_cranes_where_they_are(day, morning):
    state = apply_events(day, [], NOW)
    rest = residual(state, Plan.of(morning))
    assert rest.instance is not None
    for crane in rest.instance.cranes:
        assert crane.hold is not None and crane.hold.since == NOW
        assert crane.ready >= NOW
    assert set(rest.frozen["move"]) == set(_started(morning, NOW)["move"])
    assert rest.instance.n_moves + len(rest.frozen) == day.n_moves


@pytest.mark.parametrize("solver", ["nearest", "static"])
@pytest.mark.parametrize("at", ["pick", "end"])
def test_a_move_picked_or_ending_exactly_at_now_is_in_the_path_once(day, morning, solver, at):
    # picked at ``now``: its old pick point must not stay beside the new plan's;
    # ending at ``now``: its end point must stay
    row = morning.schedule[morning.schedule[at] > NOW].sort_values(at).iloc[0]
    now = float(row[at])
    result = replan(day, morning, [], now, solver=solver, time_limit=None)
    _valid(day, [], now, result)
    assert (result.trajectories["move"] == row["move"]).sum() == 2


def test_slack_plans_due_moves_early_and_judges_on_the_real_times(day, morning):
    state = apply_events(day, [], NOW)
    rest = residual(state, Plan.of(morning), slack=900.0)
    assert rest.instance is not None
    for i, move in enumerate(rest.instance.moves):
        release, due = state.instance.window(state.instance.move_index(move.id))
        if due is not None:
            planned = rest.instance.window(i)[1]
            assert planned == pytest.approx(max(due - 900.0, max(release, move.not_before or 0)))
    result = replan(day, morning, [], NOW, time_limit=None, max_iterations=200, slack=900.0)
    _valid(day, [], NOW, result)
    timeline = result.schedule.set_index("move")
    for move in day.moves:
        due = day.window(day.move_index(move.id))[1]
        if due is not None:  # the whole day's rows carry the real due time
            assert timeline.loc[move.id, "due"] == pytest.approx(due)
    with pytest.raises(InvalidArgument, match="slack"):
        replan(day, morning, [], NOW, slack=-1.0)


def _move_with_room_after(plan, room):
    """A move of a crane whose next pick comes at least ``room`` s after it ends."""
    rows = plan.schedule.sort_values(["crane", "seq"])
    for _, mine in rows.groupby("crane"):
        picks, ends = mine["pick"].to_numpy(), mine["end"].to_numpy()
        for i in range(len(mine) - 1):
            if picks[i + 1] - ends[i] > room and picks[i] > 600:
                return mine.iloc[i]
    pytest.skip("no move with that much room after it")


@pytest.mark.parametrize("after", [-20.0, 10.0], ids=["still-running", "ended-by-now"])
def test_a_delay_reported_late_keeps_the_crane_at_the_drop_until_the_delayed_end(
    day, morning, after
):
    # a stuck twistlock reported when the move began, re-planned when the service gets to
    # it: the move may have ended (late) by then, the crane standing at the drop since
    extra = 60.0
    move = _move_with_room_after(morning, extra + 60)
    now = float(move["end"]) + extra + after
    events = [Event(float(move["pick"]) + 1, "move_delay", move=str(move["move"]), extra=extra)]
    result = replan(day, morning, events, now, time_limit=1.0)
    _valid(day, events, now, result)
    row = result.schedule.set_index("move").loc[str(move["move"])]
    assert row["end"] == pytest.approx(float(move["end"]) + extra)


def test_a_delay_for_a_move_not_under_way_names_its_event(day, morning):
    later = morning.schedule.sort_values("pick").iloc[-1]
    events = [Event(NOW, "move_delay", move=str(later["move"]), extra=30.0, source="event 7")]
    with pytest.raises(ModelError, match=r"^event 7: .*has not started"):
        replan(day, morning, events, NOW)


def _standing_before_a_pick(instance, plan, before):
    """A crane, and a stretch before ``before`` inside one of its moves' way to the pick
    (``start`` to ``pick``) in which it stands still (by the plan's path, if it has one)."""
    schedule = plan.schedule
    for crane in (c.id for c in instance.cranes):
        rows = schedule[(schedule["crane"] == crane) & (schedule["pick"] < before)]
        for row in rows.itertuples(index=False):
            if plan.trajectories is None:
                if row.pick - row.start > 40:
                    return crane, row.start + 5, row.start + 15
                continue
            path = plan.trajectories[plan.trajectories["crane"] == crane].sort_values("t")
            t, x = path["t"].to_numpy(float), path["x"].to_numpy(float)
            for i in range(len(t) - 1):
                still = abs(x[i + 1] - x[i]) < 1e-9 and t[i + 1] - t[i] > 20
                if still and row.start < t[i] and t[i + 1] < row.pick - 1:
                    return crane, t[i] + 5, t[i + 1] - 5
    raise AssertionError("no such stretch in the plan")


@pytest.mark.parametrize("cranes", ["two", "one"])
def test_a_short_outage_on_the_way_to_a_pick_over_before_the_replan(day, morning, one_crane,
                                                                   cranes):  # fmt: skip
    # the service met this: crane_down then crane_up seconds later, both re-planned
    # after a restart; the crane stood (waiting at its next pick) all through the outage
    instance, plan = (day, morning) if cranes == "two" else one_crane
    crane, began, back = _standing_before_a_pick(instance, plan, NOW - 10)
    events = [
        Event(began, "crane_down", crane=crane, at=began, until=NOW + 3600),
        Event(back, "crane_up", crane=crane),
    ]
    result = replan(instance, plan, events, NOW, time_limit=1.0)
    _valid(instance, events, NOW, result)
