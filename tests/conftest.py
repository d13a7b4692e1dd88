"""Shared fixtures: paths to shipped instances, test data and ../shared."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
INSTANCES = ROOT / "instances"
SHARED = ROOT.parent / "shared"

# CI machines are shared and slow: judge properties, not speed
settings.register_profile(
    "ci", deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("dev", deadline=None, max_examples=40)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def ten_moves():
    import yardopt

    return yardopt.read_instance(INSTANCES / "ten_moves.yaml")


@pytest.fixture(scope="session")
def prncs_55():
    import yardopt

    return yardopt.read_instance(INSTANCES / "prncs_55.yaml")


@pytest.fixture(scope="session")
def mixed_150():
    import yardopt

    return yardopt.read_instance(INSTANCES / "mixed_150.yaml")


@pytest.fixture(scope="session")
def small():
    import yardopt

    return yardopt.read_instance(DATA / "small.yaml")
