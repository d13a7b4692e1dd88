"""The solver registry: every solver pyproject.toml declares is found by its entry
point, or said to be missing with the reason; unknown names are refused with the
installed ones."""

from __future__ import annotations

import tomllib

import pytest

import yardopt
from yardopt import registry
from yardopt.solver import Capabilities

from .conftest import ROOT


def _declared() -> dict[str, str]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    return dict(project["project"]["entry-points"]["yardopt.solvers"])


def test_every_declared_solver_is_installed_or_says_why_not():
    declared = _declared()
    found, missing = registry.solvers(), registry.unavailable()
    assert set(found) | set(missing) == set(declared)
    assert not set(found) & set(missing)
    assert all(reason for reason in missing.values())
    for core in ("aco", "exact", "fcfs", "fleet", "held_karp", "nearest", "ortools"):
        assert core in found, core


@pytest.mark.parametrize("name", sorted(_declared()))
def test_a_solver_is_its_entry_points_class(name):
    if name in registry.unavailable():
        pytest.skip(registry.unavailable()[name])
    solver = registry.get(name)
    module, _, attribute = _declared()[name].partition(":")
    assert solver.__module__ == module and solver.__name__ == attribute
    assert solver.name == name
    assert isinstance(solver.capabilities, Capabilities)
    assert solver.description


def test_an_unknown_solver_names_the_installed_ones():
    with pytest.raises(yardopt.UnsupportedProblem, match=r"unknown solver 'simplex'.*fleet"):
        registry.get("simplex")


def test_a_solver_whose_package_is_missing_says_so(monkeypatch):
    monkeypatch.setattr(registry, "_load", lambda: ({"nearest": object}, {"lkh": "needs elkai"}))
    with pytest.raises(yardopt.UnsupportedProblem, match="cannot be loaded: needs elkai"):
        registry.get("lkh")


def test_no_installed_solver_at_all_tells_how_to_install(monkeypatch):
    monkeypatch.setattr(registry, "_load", lambda: ({}, {}))
    with pytest.raises(yardopt.UnsupportedProblem, match="pip install"):
        registry.solvers()
