"""GCSPET files: reading, writing, the generator, and the CLI on them."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import cli
import yardopt
from tests.conftest import DATA
from yardopt.errors import ModelError
from yardopt.generate import GCSPET_LARGE, GCSPET_SMALL, gcspet
from yardopt.io.gcspet import read_gcspet, read_sched, sched_text, write_dat, write_sched
from yardopt.timing.validate import gcspet_problems

GCSPET = DATA / "gcspet"


def test_the_brief_example_round_trips(tmp_path):
    inst, paths = read_sched(GCSPET / "example.sched")
    assert sched_text(inst, paths) == (GCSPET / "example.sched").read_text()
    write_sched(tmp_path / "again.sched", inst, paths)
    again, paths_again = read_sched(tmp_path / "again.sched")
    assert (again.ids == inst.ids).all() and list(paths_again) == [0, 1, 2, 3]
    assert gcspet_problems(inst, paths) == []


def test_dat_and_sched_describe_the_same_jobs():
    dat = read_gcspet(GCSPET / "example.dat")
    sched, _ = read_sched(GCSPET / "example.sched")
    # the same columns; the .sched adds ids, the .dat numbers its columns from 0
    for field in ("positions", "processing", "truck", "loading", "arrival"):
        assert (getattr(dat, field) == getattr(sched, field)).all()
    assert dat.ids.tolist() == list(range(10)) and not dat.has_ids and sched.has_ids


def test_problem_from_the_example():
    inst = read_gcspet(GCSPET / "example.dat", rails="open")
    p = inst.problem()
    assert p.n_cranes == 4 and p.n_moves == 10 and p.objective.name == "makespan_waiting"
    assert p.rails.safety == 2 and p.rails.speed == 1
    # open: the rails run on past the bays, every crane can reach every bay
    assert p.eligible.all()
    assert p.rails.low[0] == 1 - 6 and p.rails.high[-1] == 10 + 6
    # bounded (the default): crane 1 keeps to bays 1-4, crane 4 to bays 7-10
    q = read_gcspet(GCSPET / "example.dat").problem()
    assert (q.rails.low[0], q.rails.high[0], q.rails.low[-1], q.rails.high[-1]) == (1, 4, 7, 10)
    assert q.eligible[0, 1:].tolist() == (inst.positions <= 4).tolist()
    # job at bay 9: truck unload (5) before train unload (8) before train load (9)
    pairs = {tuple(v) for v in p.precedence.tolist()}
    assert {(8, 9), (8, 10), (9, 10)} <= pairs and (10, 9) not in pairs
    assert p.travel[0, 0, 3] == abs(2 - 3)


@pytest.mark.parametrize(
    "name, message",
    [
        ("short_row", "line 4 (job positions): has 2 values, expected 3"),
        ("not_integer", "line 4 (job positions): expected comma-separated integers"),
        ("bad_type", "line 5 (job types): values must be 1 or 2"),
        ("zero_processing", "processing times: must be > 0"),
        ("truncated", "too few lines"),
        ("crane_count", "line 3 (crane start positions): has 1 values, expected 2"),
        ("cranes_too_close", "crane start positions: cranes must be listed in rail order"),
        ("huge_integer", "line 4 (job positions): a value is beyond 64-bit integers"),
        ("billion_jobs", "line 4 (job positions): has 3 values, expected 1000000000"),
        ("not_utf8", "file: is not a text file (UTF-8)"),
        # found by tests/test_fuzz.py: a count line blank or a list was an IndexError
        ("blank_count", "line 1 (jobs): expected one integer, got ','"),
        ("two_counts", "line 2 (cranes): expected one integer, got '2,3'"),
    ],
)
def test_bad_files_are_named_with_the_line(name, message, capsys):
    path = GCSPET / "bad" / f"{name}.dat"
    with pytest.raises(ModelError) as err:
        read_gcspet(path)
    assert str(path) in str(err.value) and message in str(err.value)
    assert cli.main(["solve", str(path)]) == 2
    out = capsys.readouterr()
    assert "Traceback" not in out.err and len(out.err.strip().splitlines()) == 1


@pytest.mark.parametrize("jobs, cranes", [GCSPET_SMALL[0], GCSPET_SMALL[-1], GCSPET_LARGE[-1]])
def test_generator_follows_the_published_distributions(jobs, cranes):
    inst = gcspet(jobs, cranes, 0.4, seed=3)
    again = gcspet(jobs, cranes, 0.4, seed=3)
    assert (inst.positions == again.positions).all() and (inst.arrival == again.arrival).all()
    assert inst.n_jobs == jobs and inst.n_cranes == cranes
    assert inst.processing.min() >= 3 and inst.processing.max() <= 10
    assert int(inst.truck.sum()) == round(0.4 * jobs)
    assert (inst.arrival[~inst.truck] == 0).all()
    latest = inst.processing.sum() // cranes
    assert inst.arrival[inst.truck].min() >= 1 and inst.arrival[inst.truck].max() <= latest
    # at most two train jobs and two truck jobs a position (GCSPET.jl's generator)
    for kind in (False, True):
        assert np.bincount(inst.positions[inst.truck == kind]).max() <= 2
    assert inst.positions.min() >= 1 and inst.positions.max() <= jobs
    step = round(jobs / cranes)
    assert (np.diff(inst.crane_starts) == step).all()
    # of each kind, a second job at a position loads, after the first unloads
    for kind in (False, True):
        mine = inst.truck == kind
        for bay in np.flatnonzero(np.bincount(inst.positions[mine]) == 2):
            at = np.flatnonzero(mine & (inst.positions == bay))
            assert inst.loading[at].tolist() == [False, True]
    assert gcspet(jobs, cranes, 0.4, seed=4).positions.tolist() != inst.positions.tolist()


def test_cli_solves_a_dat_into_a_valid_sched(tmp_path, capsys):
    dat, sched = tmp_path / "g.dat", tmp_path / "g.sched"
    assert (
        cli.main(["generate", "gcspet", "--moves", "12", "--cranes", "3", "--out", str(dat)]) == 0
    )
    assert read_gcspet(dat).n_cranes == 3
    args = ["solve", str(dat), "--solver", "fleet", "--time-limit", "1", "--out", str(sched), "-q"]
    assert cli.main(args) == 0
    assert cli.main(["validate", str(dat), "--schedule", str(sched)]) == 0
    assert "valid schedule" in capsys.readouterr().out
    # move one job's processing point by a bay: the validator must say so
    inst, paths = read_sched(sched)
    crane = next(c for c, (_, _, j) in paths.items() if (j >= 0).any())
    x, t, j = paths[crane]
    busy = int(np.flatnonzero(j >= 0)[0])
    x = x.copy()
    x[busy] += 1
    paths[crane] = (x, t, j)
    write_sched(sched, inst, paths)
    assert cli.main(["validate", str(dat), "--schedule", str(sched)]) == 1
    assert "INVALID" in capsys.readouterr().out


def test_sched_of_another_instance_is_refused(tmp_path, capsys):
    other = gcspet(10, 4, 0.5, seed=9)
    write_dat(tmp_path / "other.dat", other)
    code = cli.main(
        ["validate", str(tmp_path / "other.dat"), "--schedule", str(GCSPET / "example.sched")]
    )
    assert code == 1 and "not" in capsys.readouterr().out


def test_cli_plots_a_gcspet_plan(tmp_path):
    pytest.importorskip("matplotlib")
    args = ["solve", str(GCSPET / "hand.dat"), "--solver", "exact", "--plot", str(tmp_path), "-q"]
    assert cli.main(args) == 0
    assert (tmp_path / "time_space.png").stat().st_size > 1000


def test_generator_puts_up_to_four_jobs_at_a_position():
    # as GCSPET.jl's own 10_4_0.5_3.dat has 3 jobs at location 9: across seeds, some
    # positions hold 3 or 4 jobs (a train and a truck pair)
    most = max(np.bincount(gcspet(40, 2, 0.5, seed=s).positions).max() for s in range(20))
    assert most in (3, 4)


@pytest.mark.parametrize("rails", ["bounded", "open"])
def test_rails_readings_give_valid_plans_and_say_which(rails, tmp_path, capsys):
    inst = read_gcspet(GCSPET / "example.dat", rails=rails)
    zones = inst.zones()
    if rails == "bounded":  # GCSPET.jl: crane c of K in [(c-1)(s+1)+1, n-(K-c)(s+1)]
        k, s, n = inst.n_cranes, inst.safety, inst.n_jobs
        assert zones.tolist() == [[(c - 1) * (s + 1) + 1, n - (k - c) * (s + 1)]
                                  for c in range(1, k + 1)]  # fmt: skip
    result = yardopt.solve(inst, "fleet", max_iterations=2000, seed=0)
    assert f"rails {rails}" in result.message
    sched = tmp_path / "plan.sched"
    args = ["solve", str(GCSPET / "example.dat"), "--solver", "fleet", "--iterations", "2000",
            "--rails", rails, "--out", str(sched), "-q"]  # fmt: skip
    assert cli.main(args) == 0
    assert cli.main(["validate", str(GCSPET / "example.dat"), "--schedule", str(sched),
                     "--rails", rails]) == 0  # fmt: skip


def test_bounded_validation_refuses_a_crane_outside_its_zone(tmp_path):
    from yardopt.io.gcspet import trajectories_of

    inst = read_gcspet(GCSPET / "example.dat", rails="open")
    wide = None
    for seed in range(30):  # a plan that uses the room past the end bays
        result = yardopt.solve(inst, "fleet", max_iterations=3000, seed=seed)
        problem = inst.problem()
        timing = problem.interference_timing(result.routes, result.order)
        paths = trajectories_of(inst, timing.trajectories)
        xs = np.concatenate([x for x, _, _ in paths.values()])
        if xs.min() < 1 or xs.max() > inst.n_jobs:
            wide = paths
            break
    if wide is None:
        pytest.skip("no plan here went past the end bays")
    bounded = read_gcspet(GCSPET / "example.dat", rails="bounded")
    assert gcspet_problems(inst, wide) == []
    assert gcspet_problems(bounded, wide)  # a crane outside GCSPET.jl's zone


def test_speed_is_time_per_bay():
    inst = read_gcspet(GCSPET / "example.dat")
    slow = dataclasses.replace(inst, speed=3)
    p, q = inst.problem(), slow.problem()
    assert (q.travel_matrix(0) == 3 * p.travel_matrix(0)).all()
    with pytest.raises(yardopt.ModelError, match="speed"):
        dataclasses.replace(inst, speed=0)


def test_a_sched_numbering_jobs_from_one_is_refused(tmp_path, capsys):
    text = (GCSPET / "example.sched").read_text().splitlines()
    ids = [int(v) for v in text[3].split(",")]
    assert sorted(ids) == list(range(len(ids)))  # GCSPET.jl's own schedules: from 0
    text[3] = ",".join(str(v + 1) for v in ids)
    bad = tmp_path / "one.sched"
    bad.write_text("\n".join(text) + "\n")
    assert cli.main(["validate", str(GCSPET / "example.dat"), "--schedule", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "numbers the jobs 1 to" in err and err.count("\n") == 1


@pytest.mark.parametrize(("rails", "fails"), [("bounded", True), ("open", False)])
def test_a_job_beyond_every_cranes_reach_is_the_files_error(tmp_path, rails, fails, capsys):
    # found by tests/test_fuzz.py: a job at bay -1 left no crane eligible, and the
    # zoning of the dispatch rules failed on it (an internal error, exit 1)
    path = tmp_path / "x.dat"
    path.write_text("3\n2\n1,10\n-1,6,9\n1,1,1\n10,10,10\n1,1,1\n0,0,0\n")
    code = cli.main(["solve", str(path), "--rails", rails, "-q"])
    err = capsys.readouterr().err
    if fails:
        assert code == 2 and err.count("\n") == 1
        assert "job positions: job 0 at bay -1 is beyond every crane's reach" in err
    else:
        assert code == 0 and not err
