"""The model's field checks: what each accepts, what it returns, and the one-line error
naming the field for what it refuses."""

from __future__ import annotations

import math

import pytest

from yardopt.errors import ModelError
from yardopt.model import checks


@pytest.mark.parametrize(
    ("check", "value", "message"),
    [
        (checks.finite, True, "speed: must be a number, got True"),
        (checks.finite, "3", "speed: must be a number, got '3'"),
        (checks.finite, None, "speed: must be a number, got None"),
        (checks.finite, math.inf, "speed: must be finite, got inf"),
        (checks.finite, math.nan, "speed: must be finite, got nan"),
        (checks.positive, 0, "speed: must be > 0, got 0"),
        (checks.positive, -2.5, "speed: must be > 0, got -2.5"),
        (checks.non_negative, -1e-3, "speed: must be >= 0, got -0.001"),
        (checks.count, 0, "speed: must be a whole number >= 1, got 0"),
        (checks.count, 2.0, "speed: must be a whole number >= 1, got 2.0"),
        (checks.count, True, "speed: must be a whole number >= 1, got True"),
        (checks.identifier, "", "speed: must be a non-empty text, got ''"),
        (checks.identifier, "  ", "speed: must be a non-empty text, got '  '"),
        (checks.identifier, 7, "speed: must be a non-empty text, got 7"),
        (checks.identifier, "RMG 1", "speed: must not contain spaces, got 'RMG 1'"),
        (checks.plan_time, 2e9, "speed: 2e+09 s is more than 1,000,000,000 s (about 30 years)"),
        (checks.plan_time, -2e9, "speed: -2e+09 s is more than 1,000,000,000 s"),
    ],
)
def test_each_check_refuses_with_one_line_naming_the_field(check, value, message):
    with pytest.raises(ModelError) as caught:
        check(value, "speed")
    assert str(caught.value).startswith(message)
    assert caught.value.field == "speed"


@pytest.mark.parametrize(
    ("check", "value", "expected"),
    [
        (checks.finite, 3, 3.0),
        (checks.finite, -1.5, -1.5),
        (checks.positive, 1e-9, 1e-9),
        (checks.non_negative, 0, 0.0),
        (checks.count, 4, 4),
        (checks.identifier, "W07", "W07"),
    ],
)
def test_each_check_returns_what_it_passed(check, value, expected):
    result = check(value, "field")
    assert result == expected and type(result) is type(expected)


def test_unique_names_the_second_use():
    checks.unique(["T1", "T2"], "tracks")
    with pytest.raises(ModelError, match=r"tracks\[2\]\.id: id 'T1' is used twice"):
        checks.unique(["T1", "T2", "T1"], "tracks")


def test_within_says_what_the_bounds_are_of():
    checks.within(1.0, "speed", 0.01, 20.0, "m/s")
    with pytest.raises(
        ModelError, match=r"speed: 25 m/s is outside what a crane can do \[0.01, 20\]"
    ):
        checks.within(25.0, "speed", 0.01, 20.0, "m/s")
    with pytest.raises(ModelError, match="outside what a terminal has"):
        checks.within(2e4, "rails_length", 0.0, checks.MAX_EXTENT, "m", "a terminal has")


def test_a_time_at_the_limit_passes():
    checks.plan_time(checks.MAX_TIME, "release")
    checks.plan_time(-checks.MAX_TIME, "release")
