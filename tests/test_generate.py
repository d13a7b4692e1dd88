"""Generators: seeded, valid, and scaling to thousands of moves."""

from __future__ import annotations

import pytest

import yardopt
from yardopt.generate import mixed, prncs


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
