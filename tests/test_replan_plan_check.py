"""A plan given to ``replan`` is checked against the day before the rest is planned again.

An edited or foreign plan is a user error naming the row and the field (exit 2 on the
command line), never a re-planned day the final check finds invalid (a bug); and a box
whose train is reported gone is dropped with a note, never planned onto the wagon.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import yardopt
from cli import main
from tests.conftest import DATA
from yardopt.day.events import Event, apply_events
from yardopt.day.replanning import Plan, read_plan, replan
from yardopt.day.replanning.plan_check import check_plan
from yardopt.errors import ModelError, YardoptError
from yardopt.io.schedule import write_schedule
from yardopt.timing.validate import schedule_problems

NOW = 3000.0
Frames = tuple[pd.DataFrame, pd.DataFrame]


@pytest.fixture(scope="module")
def day():
    return yardopt.read_instance(DATA / "day_small.yaml")


@pytest.fixture(scope="module")
def plan_file(day, tmp_path_factory):
    path = tmp_path_factory.mktemp("plan") / "plan.csv"
    write_schedule(path, yardopt.solve(day, "nearest"))
    return path


@pytest.fixture(scope="module")
def plan(plan_file):
    return read_plan(plan_file)


def _started(s: pd.DataFrame, k: int = 3) -> int:
    """The index of the k-th move picked before NOW (by pick)."""
    return int(s[s["pick"] < NOW].sort_values("pick").index[k])


def _open(s: pd.DataFrame, k: int = 2) -> int:
    return int(s[s["pick"] > NOW + 60].sort_values("pick").index[k])


def _other(s: pd.DataFrame, i: int) -> str:
    return "RMG2" if s.at[i, "crane"] == "RMG1" else "RMG1"


def _set(column: str, value: object, which: Callable[[pd.DataFrame], int] = _started):
    def edit(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
        s = s.astype({column: object})
        s.at[which(s), column] = value
        return s, t

    return edit


def _shift(seconds: float, crane_wide: bool = False):
    """A started row's times (or its crane's from it on) moved by ``seconds``."""

    def edit(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
        i = _started(s)
        rows = [i]
        if crane_wide:
            mine = s[(s["crane"] == s.at[i, "crane"]) & (s["seq"] >= s.at[i, "seq"])]
            rows = list(mine.index)
        s = s.copy()
        for column in ("start", "arrive", "pick", "drop", "end"):
            s.loc[rows, column] += seconds
        return s, t

    return edit


def _crane_changed(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    s = s.copy()
    i = _started(s)
    s.at[i, "crane"] = _other(s, i)
    # each crane's seq again in time order: only the trajectories and travel can tell
    s["seq"] = s.groupby("crane")["pick"].rank(method="first").astype(int) - 1
    return s, t


def _removed(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    return s.drop(index=_started(s)), t


def _duplicated(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    return pd.concat([s, s.loc[[_started(s)]]], ignore_index=True), t


def _seq_twice(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    s = s.copy()
    i = _started(s)
    j = s[(s["crane"] == s.at[i, "crane"]) & (s["seq"] == s.at[i, "seq"] + 1)].index[0]
    s.at[j, "seq"] = s.at[i, "seq"]
    return s, t


def _header_only(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    return s.iloc[:0], t


def _no_trajectories(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    return s, None  # type: ignore[return-value]


def _trajectory_text(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    t = t.astype({"t": object})
    t.at[t.index[5], "t"] = "soon"
    return s, t


def _trajectory_crane(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    t = t.copy()
    t.at[t.index[5], "crane"] = "RMG9"
    return s, t


def _trajectory_moved(s: pd.DataFrame, t: pd.DataFrame) -> Frames:
    t = t.copy()
    early = t[(t["t"] > 100) & (t["t"] < NOW) & (t["move"] == "")].index[0]
    t.at[early, "x"] = float(t.at[early, "x"]) + 40.0  # faster than the gantry goes
    return s, t


EDITS = [
    ("a started row removed", _removed, r"trajectories row \d+\.move: move \S+ is under way"),
    ("a started row twice", _duplicated, r"row \d+ \(move \S+\)\.move: is also in row \d+"),
    ("a crane changed", _crane_changed, r"before crane|moves picked before 3000 s: crane"),
    ("times overlapping", _shift(-200.0), r"\.start: .* before crane \S+'s move before it"),
    ("times off the trajectories", _shift(5.0, crane_wide=True), "the trajectory"),
    ("a pick before its arrival", _set("pick", 1.0), r"\.pick: 1 s is before its arrive"),
    ("a NaN pick", _set("pick", np.nan), r"\.pick: nan is not a finite number"),
    ("a text pick", _set("pick", "soon"), r"\.pick: 'soon' is not a finite number"),
    ("a header-only plan", _header_only, "has no moves"),
    ("a seq twice", _seq_twice, r"\.seq: crane \S+ has seq \d+ in row \d+ too"),
    ("a seq not whole", _set("seq", 2.5), r"\.seq: 2\.5 is not a whole number"),
    ("an edited pick_x", _set("pick_x", 1.5), r"\.pick_x: 1\.5 is not where move \S+ is picked"),
    ("an open row's pick_x", _set("pick_x", 1.5, _open), r"\.pick_x: 1\.5 is not where"),
    ("an edited drop_z", _set("drop_z", 30.0, _open), r"\.drop_z: 30 is not where"),
    ("an edited container", _set("container", "ABCU0000000"), r"\.container: 'ABCU0000000'"),
    ("a move of another day", _set("move", "NOPE"), r"\.move: no move 'NOPE' in the day"),
    ("a crane of another day", _set("crane", "RMG7", _open), r"\.crane: no crane 'RMG7'"),
    ("an empty move", _set("move", np.nan, _open), r"\.move: is empty"),
    ("a text travel", _set("empty_travel", "x"), r"\.empty_travel: 'x' is not a finite"),
    ("no trajectories", _no_trajectories, "trajectories are needed"),
    ("a text trajectory time", _trajectory_text, r"trajectories row \d+\.t: 'soon'"),
    ("a trajectory of another crane", _trajectory_crane, "trajectories.crane: no crane 'RMG9'"),
    ("a trajectory too fast", _trajectory_moved, "faster than"),
]


@pytest.mark.parametrize(("what", "edit", "problem"), EDITS, ids=[e[0] for e in EDITS])
def test_an_edited_plan_is_refused_naming_the_row_and_the_field(day, plan, what, edit, problem):
    schedule, trajectories = edit(plan.schedule.copy(), plan.trajectories.copy())
    with pytest.raises(ModelError, match=problem) as caught:
        replan(day, Plan(schedule, trajectories), [], NOW, solver="nearest")
    assert "\n" not in str(caught.value)


def test_a_row_on_a_crane_that_cannot_lift_its_move_is_refused(day, plan):
    """A move the day gives to one crane alone, on the other in the plan: refused naming
    the row's crane (every move checked at once per crane)."""
    schedule = plan.schedule.copy()
    i = _open(schedule)
    move_id, crane = str(schedule.at[i, "move"]), str(schedule.at[i, "crane"])
    moves = tuple(replace(m, cranes=(crane,)) if m.id == move_id else m for m in day.moves)
    restricted = replace(day, moves=moves)
    other = _other(schedule, i)
    schedule.at[i, "crane"] = other
    with pytest.raises(
        ModelError, match=rf"\.crane: crane {other} cannot reach or lift move {move_id}"
    ):
        replan(restricted, Plan(schedule, plan.trajectories), [], NOW, solver="nearest")


def test_the_plan_as_written_passes_unchanged(day, plan):
    state = apply_events(day, [], NOW)
    checked_day, checked = check_plan(state, plan)
    assert checked_day.instance is state.instance
    pd.testing.assert_frame_equal(
        checked.schedule[["move", "crane", "pick"]], plan.schedule[["move", "crane", "pick"]]
    )
    # and a re-planned day, checked again, is a plan to re-plan from
    again = replan(day, plan, [], NOW, solver="nearest")
    check_plan(apply_events(day, [], NOW + 600), Plan.of(again))


@pytest.mark.parametrize(
    ("what", "edit", "problem"),
    EDITS[:4] + EDITS[8:12],
    ids=[e[0] for e in EDITS[:4] + EDITS[8:12]],
)
def test_the_command_line_says_it_in_one_line(tmp_path, capsys, day, plan, what, edit, problem):
    schedule, trajectories = edit(plan.schedule.copy(), plan.trajectories.copy())
    path = tmp_path / "edited.csv"
    schedule.to_csv(path, index=False)
    trajectories.to_csv(tmp_path / "edited.trajectories.csv", index=False)
    code = main(["replan", str(DATA / "day_small.yaml"), "--plan", str(path), "--now", "3000",
                 "--out", str(tmp_path / "new.csv"), "--solver", "nearest", "-q"])  # fmt: skip
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "edited" in err and "internal error" not in err
    assert not (tmp_path / "new.csv").exists()


NUMERIC = ("start", "arrive", "pick", "drop", "end", "pick_x", "pick_y", "drop_x", "seq")


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    column=st.sampled_from(NUMERIC),
    k=st.integers(0, 30),
    change=st.one_of(
        st.floats(-500, 500).filter(lambda v: abs(v) > 1e-3),
        st.sampled_from([np.nan, np.inf, -1e9, 1e12]),
    ),
)
def test_any_edit_of_a_started_row_is_refused_or_fits_the_day(day, plan, column, k, change):
    schedule = plan.schedule.copy()
    i = _started(schedule, k)
    schedule[column] = schedule[column].astype(float)
    schedule.at[i, column] = schedule.at[i, column] + change
    try:
        result = replan(day, Plan(schedule, plan.trajectories), [], NOW, solver="nearest")
    except YardoptError:
        return  # one line naming the row (a SolverError, a bug, is not one)
    state = apply_events(day, [], NOW)
    assert (
        schedule_problems(state.instance, result.schedule, trajectories=result.trajectories) == []
    )


# ---------------------------------------------------------------- trains that have left


def _train_rows(plan: Plan, train: str, state) -> tuple[set[str], set[str]]:
    """The train's moves picked before NOW, and those still to do in the day (not those
    the events drop anyway: ready only after the train leaves)."""
    mine = plan.schedule[plan.schedule["train"] == train]
    open_ = set(mine["move"][mine["pick"] >= NOW]) & {m.id for m in state.instance.moves}
    return set(mine["move"][mine["pick"] < NOW]), open_


def test_a_train_reported_gone_leaves_its_boxes_behind(day, plan):
    events = [Event(NOW, "train_departure", train="TR02", at=NOW - 100)]
    done, left = _train_rows(plan, "TR02", apply_events(day, events, NOW))
    assert done and left
    result = replan(day, plan, events, NOW, solver="nearest")
    planned = set(result.schedule["move"])
    assert done <= planned and not (left & planned)  # kept what was done, dropped the rest
    assert "could leave on time" not in " ".join(result.late_trains())
    state = check_plan(apply_events(day, events, NOW), plan, events)[0]
    assert left <= set(state.cancelled)
    assert sum("train TR02 left at 2900 s without it" in n for n in state.notes) == len(left)
    problems = schedule_problems(state.instance, result.schedule, trajectories=result.trajectories)
    assert problems == []
    # a later re-plan from it knows the boxes are gone
    replan(day, result, events, NOW + 300, solver="nearest")


def test_a_departure_learnt_beforehand_is_when_the_train_is_due(day, plan):
    # told at 0 s that TR02 leaves at 2,900 s: at 3,000 s it is late and waits for them
    events = [Event(0.0, "train_departure", train="TR02", at=NOW - 100)]
    _, left = _train_rows(plan, "TR02", apply_events(day, events, NOW))
    assert left
    result = replan(day, plan, events, NOW, solver="nearest")
    assert left <= set(result.schedule["move"])
    state = check_plan(apply_events(day, events, NOW), plan, events)[0]
    assert any("train TR02 was due to leave before 3000 s" in n for n in state.notes)
    assert result.kpis["late_trains"] >= 1
