"""Swing-aware travel times: tables within 0.05 s of the exact design, one seam with the
kinematic model, and what swing control costs a schedule."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import yardopt
from yardopt.motion import KinematicModel, empty_matrix, model_for
from yardopt.motion.profiles import FAMILIES
from yardopt.motion.swing import DurationTable, SwingLimitedModel, axis_conditions

#: The bound the issue sets on table interpolation (s).
TABLE_ERROR = 0.05


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("axis", ["gantry", "trolley"])
@pytest.mark.parametrize("loaded", [False, True])
def test_table_interpolation_error_is_bounded(family, axis, loaded, prncs_55):
    crane = prncs_55.cranes[0]
    table = SwingLimitedModel(family).table(crane, axis, loaded)
    rng = np.random.default_rng(7)
    d = np.concatenate(
        [
            rng.uniform(0, table.max_distance, 20000),
            rng.uniform(0, 3, 5000),
            table.roots[1:-1] ** 2 * 1.0001,
        ]
    )
    assert np.abs(table(d) - table.exact(d)).max() <= TABLE_ERROR


@pytest.mark.parametrize("cable", [2.0, 15.0, 60.0])
def test_tables_hold_for_other_physics(cable):
    table = DurationTable.build("period_matched", 1.2, 0.4, cable, np.radians(0.7), 500.0)
    d = np.random.default_rng(1).uniform(0, 500, 20000)
    assert np.abs(table(d) - table.exact(d)).max() <= TABLE_ERROR


def test_trapezoid_family_equals_the_kinematic_model(ten_moves):
    crane = ten_moves.cranes[0]
    origins = np.vstack([ten_moves.crane_starts, ten_moves.drops])
    plain = empty_matrix(KinematicModel(), crane, origins, ten_moves.picks)
    table = empty_matrix(SwingLimitedModel("trapezoid"), crane, origins, ten_moves.picks)
    assert table == pytest.approx(plain, abs=1e-3)


@pytest.mark.parametrize("family", FAMILIES[1:])
def test_swing_control_never_speeds_a_move_up(family, mixed_150):
    crane = mixed_150.cranes[0]
    origins = np.vstack([mixed_150.crane_starts, mixed_150.drops])
    plain = empty_matrix(KinematicModel(), crane, origins, mixed_150.picks)
    swing = empty_matrix(SwingLimitedModel(family), crane, origins, mixed_150.picks)
    assert (swing >= plain - 1e-6).all()


def test_loaded_and_empty_conditions_differ(prncs_55):
    crane = dataclasses.replace(prncs_55.cranes[0], empty_swing_limit_deg=4.0)
    _, _, l_empty, th_empty = axis_conditions(crane, "trolley", loaded=False)
    _, _, l_loaded, th_loaded = axis_conditions(crane, "trolley", loaded=True)
    assert l_loaded == pytest.approx(l_empty + crane.payload_offset)
    assert th_empty == pytest.approx(np.radians(4.0)) and th_loaded < th_empty


def test_longer_cables_cost_more_time(prncs_55):
    short = dataclasses.replace(prncs_55.cranes[0], cable_length=3.0)
    long = dataclasses.replace(prncs_55.cranes[0], cable_length=30.0)
    model = SwingLimitedModel("zv")
    a, b = np.zeros(3), np.array([40.0, 15.0, 0.0])
    assert model.duration(short, a, b, loaded=True) < model.duration(long, a, b, loaded=True)


def test_table_grows_for_points_beyond_the_reach(prncs_55):
    crane, model = prncs_55.cranes[0], SwingLimitedModel("zvd")
    far = model.duration(crane, np.zeros(3), np.array([5000.0, 0, 0]), loaded=False)
    exact = model.table(crane, "gantry", False).exact(5000.0)
    assert model.table(crane, "gantry", False).max_distance >= 5000
    # plus lifting 9.8 m and lowering 9.8 m at 1 m/s, 0.2 m/s^2: 9.8 / 1 + 1 / 0.2 each
    assert float(far) == pytest.approx(float(exact) + 2 * (9.8 + 5.0), abs=0.1)


def test_model_for_shares_one_model_per_family(prncs_55):
    crane = prncs_55.cranes[0]
    assert model_for(crane) is model_for(dataclasses.replace(crane, id="other"))
    assert model_for(crane).name == crane.motion == "zv"


def test_solve_reports_the_swing_control_overhead(prncs_55, ten_moves):
    result = yardopt.solve(prncs_55, "nearest")
    assert result.kpis["swing_overhead"] > 0
    assert result.kpis["swing_overhead"] < result.kpis["makespan"]
    assert "swing_overhead" not in yardopt.solve(ten_moves, "nearest").kpis  # kinematic crane
