"""Generators at any size (issue 18): each lays out every size it accepts on one terminal
within the model's limits (the file it writes reads back), refuses one size more before
drawing anything, naming the largest, and draws today's sizes as it always has."""

from __future__ import annotations

import hashlib
import json

import pytest

import yardopt
from cli import main
from yardopt import InvalidArgument
from yardopt.generate import MIXED_MAX_MOVES, day, gcspet, mixed, prncs, with_cranes
from yardopt.io.gcspet import read_gcspet, write_dat
from yardopt.io.instance_file.writing import instance_to_dict
from yardopt.model import MAX_EXTENT

#: ``instance_to_dict`` digests of instances drawn before the generators learnt their
#: limits (computed with the code of 875d5ab): the sizes that fitted then are drawn the
#: same now. ``mixed(6300, seed=6)`` has rails of 9,997 m, a hair inside the limit.
DRAWN_BEFORE = {
    "prncs(55, seed=0)": "82976df42d8da636",
    "prncs(300, 200, seed=3)": "06397e6b3ba1184b",
    "prncs(638, seed=1)": "f90f9ade5378f881",
    "prncs(724, 362, seed=2)": "6e952f21abce2d64",
    "mixed(150, seed=0)": "f5a0c93835e4fdab",
    "mixed(600, seed=5)": "5aa926d034bce8b3",
    "mixed(2500, seed=1)": "569f83fee061b02a",
    "mixed(6100, seed=0)": "94af578335b6cbe5",
    "mixed(6300, seed=6)": "2d7303bedbcc1308",
    "day(seed=0)": "73187012c746e8d8",
    "day(8, 20, 250, 3, seed=0)": "c2b3e9b0280cfffe",
    "day(cranes=28, seed=5)": "7957ae9490d55bf1",
    "day(trains=4, wagons=3, truck_moves=2700, cranes=3, track_length=100.0, seed=2)": (
        "9cdba6a1107e9cf3"
    ),
    "day(tracks=2216, seed=1)": "d473aa431fc5b7d0",
    "with_cranes(prncs(30, seed=2), 3)": "ab932df630a5ba77",
}
#: The GCSPET file's lines of ``gcspet(100, 6, seed=3)``, digested the same way.
GCSPET_BEFORE = "1bb93df7b9c8547f"


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@pytest.mark.parametrize("call", sorted(DRAWN_BEFORE))
def test_todays_sizes_draw_the_instances_they_always_have(call):
    namespace = {"prncs": prncs, "mixed": mixed, "day": day, "with_cranes": with_cranes}
    instance = eval(call, namespace)
    assert (
        _digest(json.dumps(instance_to_dict(instance), sort_keys=True, default=str))
        == (DRAWN_BEFORE[call])
    )


def test_gcspet_draws_the_jobs_it_always_has():
    assert _digest("\n".join(gcspet(100, 6, seed=3).lines())) == GCSPET_BEFORE


def _reads_back(instance, tmp_path, *, csv=False):
    """The instance written and read back (``read_instance`` builds and checks it)."""
    path = tmp_path / f"{instance.name}.yaml"
    yardopt.write_instance(instance, path, moves_csv=csv)
    back = yardopt.read_instance(path)
    assert back.n_moves == instance.n_moves
    assert back.terminal.rails_length == instance.terminal.rails_length <= MAX_EXTENT
    return back


def _refused(call, *needles):
    with pytest.raises(InvalidArgument) as caught:
        call()
    text = str(caught.value)
    assert len(text.splitlines()) == 1
    for needle in needles:
        assert needle in text, text


def test_prncs_lays_out_its_longest_trains_and_refuses_one_box_more(tmp_path):
    _reads_back(prncs(638, seed=7), tmp_path)
    _reads_back(prncs(724, 362, seed=7), tmp_path)
    _refused(
        lambda: prncs(639),
        "n_containers: prncs lays out at most 638 boxes, one a flatcar",
        "(724 on 362 flatcars of two boxes)",
        "10,008 m",
        "`yardopt generate day`",
    )
    _refused(lambda: prncs(725, 363), "n_containers:", "at most 724 boxes on 363 flatcars")
    _refused(lambda: prncs(700, 639), "n_flatcars: prncs lays out at most 638 flatcars")
    # exactly 10 km of train and rails, which summed in floats used to end at 10,001 m
    assert prncs(647, 611).terminal.rails_length == MAX_EXTENT


def test_mixed_lays_out_its_largest_day_and_refuses_one_move_more(tmp_path):
    instance = _reads_back(mixed(MIXED_MAX_MOVES, seed=0), tmp_path, csv=True)
    # eight tracks under 10 km of rails do not hold it: the last wagons are on a ninth
    assert len(instance.terminal.tracks) == 9 and MIXED_MAX_MOVES == 6500
    assert all(car.x + car.length <= MAX_EXTENT for t in instance.terminal.tracks
               for car in t.flatcars)  # fmt: skip
    _refused(lambda: mixed(MIXED_MAX_MOVES + 1), "n_moves: mixed lays out at most 6,500 moves",
             "`yardopt generate day` makes larger days")  # fmt: skip


def test_a_day_at_its_largest_reads_back_and_one_more_is_refused(tmp_path):
    # a short track (a small yard block) so that its fullest day builds in a moment
    small = {"trains": 4, "wagons": 3, "cranes": 3, "track_length": 100.0, "seed": 2}
    _reads_back(day(truck_moves=2832, **small), tmp_path)
    _refused(lambda: day(truck_moves=2833, **small), "truck_moves: a day of 4 trains of 3 "
             "wagons lays out at most 2,832 gate trucks", "holds 2,880 boxes")  # fmt: skip
    # the default day's block holds 19,540 gate trucks beside its 16 trains
    _refused(lambda: day(truck_moves=19_541), "at most 19,540 gate trucks")
    _refused(lambda: day(trains=400, tracks=50, wagons=26, truck_moves=0),
             "trains: one terminal lays out at most 347 trains of 26 wagons")  # fmt: skip
    tiny = {"trains": 2, "wagons": 3, "truck_moves": 4}
    _reads_back(day(cranes=28, **tiny), tmp_path)
    _refused(lambda: day(cranes=29, **tiny), "cranes: at most 28 cranes start 25 m apart")
    _refused(lambda: day(cranes=10**9, **tiny), "cranes: at most 28 cranes")
    _reads_back(day(tracks=2218, **tiny), tmp_path)
    _refused(lambda: day(tracks=2219, **tiny), "tracks: at most 2218 tracks")
    _reads_back(day(hours=277_777.0, **tiny), tmp_path)
    _refused(lambda: day(hours=277_778.0, **tiny), "hours: a day of at most 277,777 h")
    _reads_back(day(trains=1, wagons=1, truck_moves=0, cranes=1, track_length=9940.0),
                tmp_path)  # fmt: skip
    _refused(lambda: day(cranes=20, track_length=9000.0, **tiny), "cranes: at most 19 cranes")
    _refused(lambda: day(track_length=9941.0, **tiny), "track_length: at most 9,940 m")


def test_gcspet_has_no_rails_to_outgrow(tmp_path):
    jobs = gcspet(20_000, 6, seed=1)
    write_dat(tmp_path / "big.dat", jobs)
    assert read_gcspet(tmp_path / "big.dat").n_jobs == 20_000


def test_with_cranes_refuses_cranes_the_rails_cannot_hold():
    longest = prncs(638)
    _refused(lambda: with_cranes(longest, 2), "n_cranes: at most 1 crane fit these rails",
             "10,018 m")  # fmt: skip
    assert len(with_cranes(prncs(600), 24).cranes) == 24
    _refused(lambda: with_cranes(prncs(600), 25), "n_cranes: at most 24 cranes")
    # five cranes start 23.6 m apart on 118 m of rails: refused, not left to the model
    _refused(lambda: with_cranes(prncs(5), 5), "5 cranes do not fit 25 m apart on the rails")


def test_the_cli_refuses_a_day_too_big_in_one_line(tmp_path, capsys):
    out = tmp_path / "m.yaml"
    args = ["generate", "mixed", "--moves", "10000", "--csv", "--out", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("yardopt: error: n_moves: mixed lays out at most 6,500 moves")
    assert len(err.splitlines()) == 1 and not out.exists()
