"""What every generated terminal is built from: wagons, track spacing, the Liebherr RMG
and the container ids trucks and trains bring."""

from __future__ import annotations

from typing import Any

import numpy as np

from yardopt.model import MAX_EXTENT, AxisLimits, HoistLimits, InstanceBuilder, Reach

#: Wagon lengths (m) and slot offsets: single 40 ft platforms and two-platform
#: articulated wagons for two 40 ft boxes.
SINGLE_WAGON = (14.6, {"A": 7.3})
DOUBLE_WAGON = (26.5, {"A": 6.7, "B": 19.8})
#: An 80 ft wagon (Sggrss type: 26.4 m over buffers) with two 40 ft slots.
WAGON_80FT = (26.4, {"A": 6.6, "B": 19.8})
WAGON_GAP = 1.0
TRACK_PITCH = 4.5

LIEBHERR: dict[str, Any] = {
    "gantry": AxisLimits(1.92, 0.1),
    "trolley": AxisLimits(1.67, 0.3),
    "hoist": HoistLimits(0.5, 1.0, 0.2),
}
CRANE_ASSUMPTIONS = (
    "crane: Liebherr RMG (Felixstowe North Rail Terminal datasheet): gantry 1.92 m/s, "
    "trolley 1.67 m/s, hoist 0.5 m/s loaded and 1.0 m/s empty, lift 9.8 m",
    "accelerations are assumed (no datasheet gives them): gantry 0.1, trolley 0.3, hoist 0.2 m/s^2",
    "spreader lock and unlock take 10 s each (assumed)",
)
#: The longest rails (m) an instance may have (:data:`yardopt.model.MAX_EXTENT`): a size
#: whose layout would need longer ones is refused, naming the largest that fits.
LONGEST_RAILS = MAX_EXTENT
#: What a refusal of a train too long for one terminal points to.
LARGER_DAYS = "`yardopt generate day` makes larger days"
#: Gantry-to-gantry distance (m) two RMGs keep: a portal about 20 m long along the
#: rails plus 5 m of safety gap (an assumption, stated in files that use it).
RMG_SAFETY_DISTANCE = 25.0


def container_id(rng: np.random.Generator, used: set[str]) -> str:
    """A new ISO 6346-like container id (owner code, ``U``, seven digits), not in
    ``used`` (which it joins)."""
    while True:
        owner = "".join(rng.choice(list("ABCDEFGHIJKLMNOPRSTUVWXYZ"), size=3))
        ident = f"{owner}U{int(rng.integers(0, 10**7)):07d}"
        if ident not in used:
            used.add(ident)
            return ident


def add_rmg(
    builder: InstanceBuilder,
    crane_id: str,
    start: tuple[float, float, float],
    reach: Reach,
) -> None:
    """A Liebherr RMG, lifting to 9.8 m, locking and unlocking in 10 s."""
    builder.add_crane(
        crane_id,
        start=start,
        reach=reach,
        travel_height=9.8,
        lock_time=10.0,
        unlock_time=10.0,
        **LIEBHERR,
    )
