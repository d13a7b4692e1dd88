"""What swing control costs: every profile family side by side, simulated."""

from __future__ import annotations

import numpy as np
import pandas as pd

from yardopt.motion.pendulum import simulate
from yardopt.motion.profiles import FAMILIES, PROMISES, G, Profile, fastest_profile

#: Slack (rad) allowed on simulated swing against a limit: integration and sampling error.
SWING_TOLERANCE = 1e-5


def compare_profiles(
    distance: float,
    speed: float,
    acceleration: float,
    cable_length: float,
    swing_limit_deg: float,
    residual_limit_deg: float,
    *,
    families: tuple[str, ...] = FAMILIES,
    g: float = G,
) -> tuple[pd.DataFrame, dict[str, Profile], dict[str, pd.DataFrame]]:
    """Design each family's fastest profile and check it with the non-linear simulation.

    Returns
    -------
    table
        One row per family: ``duration`` and ``overhead`` (s, against the plain
        trapezoid), simulated ``peak_swing`` and ``residual_swing`` (degrees),
        what the family promises and whether the simulation keeps it (``ok``).
    profiles, simulations
        The designed profiles and their simulations, by family.
    """
    theta = float(np.radians(swing_limit_deg))
    residual = float(np.radians(residual_limit_deg))
    rows, profiles, runs = [], {}, {}
    for family in families:
        profile = fastest_profile(family, distance, speed, acceleration, cable_length, theta, g=g)
        run = simulate(profile, cable_length, g=g)
        promises_peak, promises_residual = PROMISES[family]
        ok = (not promises_peak or run.attrs["peak"] <= theta + SWING_TOLERANCE) and (
            not promises_residual or run.attrs["residual"] <= residual + SWING_TOLERANCE
        )
        profiles[family], runs[family] = profile, run
        rows.append(
            {
                "family": family,
                "duration": profile.duration,
                "peak_swing": float(np.degrees(run.attrs["peak"])),
                "residual_swing": float(np.degrees(run.attrs["residual"])),
                "promises": "+".join(
                    p for p, on in (("peak", promises_peak), ("residual", promises_residual)) if on
                )
                or "-",
                "ok": ok,
            }
        )
    table = pd.DataFrame(rows).set_index("family")
    if "trapezoid" in table.index:
        table.insert(1, "overhead", table["duration"] - table.loc["trapezoid", "duration"])
    return table, profiles, runs
