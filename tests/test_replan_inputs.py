"""What ``yardopt.replan`` and ``yardopt replan`` take: events as a file, Events or
mappings; every number checked before any work, naming the argument or option; errors
naming the events file's row and field or ``--now``; the events' notes counted."""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

import yardopt
from cli import main
from tests.conftest import DATA
from yardopt.day.events import Event
from yardopt.day.replanning import replan
from yardopt.errors import InvalidArgument, ModelError

DAY = str(DATA / "day_small.yaml")
NOW = 3000.0


@pytest.fixture(scope="module")
def day():
    return yardopt.read_instance(DAY)


@pytest.fixture(scope="module")
def morning(day):
    return yardopt.solve(day, "nearest")


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory):
    folder = tmp_path_factory.mktemp("replan_inputs")
    plan = folder / "plan.csv"
    assert main(["solve", DAY, "--solver", "nearest", "--out", str(plan), "-q"]) == 0
    return plan


def _later_move(morning):
    schedule = morning.schedule
    return str(schedule[schedule["pick"] > NOW + 1000].iloc[0]["move"])


def test_events_as_a_file_as_events_and_as_mappings(tmp_path, day, morning):
    gone = _later_move(morning)
    row = {"time": NOW - 10, "kind": "cancel", "move": gone}
    path = tmp_path / "events.json"
    path.write_text(json.dumps([row]))
    runs = [[row], [Event(**row)], path, str(path)]
    for events in runs:
        result = replan(day, morning, events, NOW, solver="static", time_limit=None)
        assert gone not in set(result.schedule["move"].astype(str))


BAD_ARGUMENTS = [
    ({"events": 5}, "events"),
    ({"events": {"time": 1, "kind": "cancel", "move": "G1"}}, "events"),
    ({"events": [3]}, r"events\[0\]"),
    ({"events": {Event(1, "cancel", move="G1")}}, "events"),
    ({"time_limit": -1}, "time_limit"),
    ({"time_limit": math.nan}, "time_limit"),
    ({"time_limit": "1"}, "time_limit"),
    ({"horizon": -5}, "horizon"),
    ({"horizon": math.nan}, "horizon"),
    ({"horizon": 0}, "horizon"),
    ({"stability": "300"}, "stability"),
    ({"stability": math.nan}, "stability"),
    ({"stability": 1e300}, "stability"),
    ({"slack": -100}, "slack"),
    ({"slack": math.inf}, "slack"),
    ({"now": 1e12}, "now"),
    ({"now": "600"}, "now"),
    ({"now": True}, "now"),
    ({"seed": -1}, "seed"),
    ({"max_iterations": 2.5}, "max_iterations"),
]


@pytest.mark.parametrize(("kwargs", "name"), BAD_ARGUMENTS)
def test_bad_arguments_are_refused_naming_them_before_any_work(day, kwargs, name):
    # the plan is not even a plan: the arguments are checked first
    with pytest.raises(InvalidArgument, match=name) as caught:
        replan(day, None, **({"now": NOW} | kwargs))
    assert "\n" not in str(caught.value) and len(str(caught.value)) < 300


def test_an_events_mapping_error_names_its_index(day, morning):
    with pytest.raises(ModelError, match=r"events\[1\]: extra: a cancel event does not take"):
        replan(day, morning, [Event(1, "cancel", move="G1"), {"time": 1, "kind": "cancel",
               "move": "G1", "extra": 5}], NOW)  # fmt: skip


def _cli(plan, *extra, instance=DAY, out=None):
    out = out or str(plan.parent / "x.csv")
    return main(["replan", instance, "--plan", str(plan), "--out", out, *extra])


BAD_OPTIONS = [
    (["--now", "60", "--slack", "-100"], "--slack"),
    (["--now", "60", "--slack", "nan"], "--slack"),
    (["--now", "60", "--stability", "nan"], "--stability"),
    (["--now", "60", "--stability", "-1"], "--stability"),
    (["--now", "60", "--stability", "1e300"], "--stability"),
    (["--now", "60", "--slack", "1e12"], "--slack"),
    (["--now", "60", "--horizon", "0"], "--horizon"),
    (["--now", "60", "--time-limit", "-1"], "--time-limit"),
    (["--now", "60", "--solver", "nope"], "--solver"),
    (["--now", "60", "--objective", "bogus"], "--objective"),
]


@pytest.mark.parametrize(("extra", "needle"), BAD_OPTIONS)
def test_every_option_is_checked_before_any_work(plan_file, extra, needle, capsys):
    # the instance does not exist: an option's error comes first
    assert _cli(plan_file, *extra, instance="no/such/day.yaml") == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err and "day.yaml" not in err


@pytest.mark.parametrize(
    ("events", "now", "needle"),
    [
        (None, "1e12", "--now: 1e+12 s is more than"),
        ("time,kind,crane,until\n10,crane_down,RMG1,1e12\n", "100", "events.csv: row 2.until"),
        ("time,kind,move,extra\n10,cancel,G0001,5\n", "100", "events.csv: row 2.extra"),
    ],
)
def test_errors_name_the_events_row_or_now(plan_file, events, now, needle, capsys):
    extra = ["--now", now]
    if events is not None:
        path = plan_file.parent / "events.csv"
        path.write_text(events)
        extra += ["--events", str(path)]
    assert _cli(plan_file, *extra) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err and "plan.csv" not in err


def test_a_new_moves_duplicate_container_names_the_events_row(plan_file, day, capsys):
    taken = day.moves[0].container
    path = plan_file.parent / "new.csv"
    path.write_text(
        "time,kind,move,container,from,to\n"
        f"10,new_move,X1,{taken},lane L1 x 200,block B1 bay 5 row 1 tier 3\n"
    )
    assert _cli(plan_file, "--now", "100", "--events", str(path)) == 2
    err = capsys.readouterr().err.strip()
    assert "new.csv row 2: container:" in err and "plan.csv" not in err


def test_many_notes_are_counted_not_all_printed(plan_file, day, capsys):
    crane = day.cranes[0].id
    rows = [{"time": float(i % 3000), "kind": "crane_up", "crane": crane} for i in range(3000)]
    path = plan_file.parent / "notes.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    assert _cli(plan_file, "--now", "3000", "--events", str(path), "--solver", "static") == 0
    out = capsys.readouterr().out
    first = out.splitlines()[0]
    assert "and 2,997 more notes" in first and len(first) < 1000
