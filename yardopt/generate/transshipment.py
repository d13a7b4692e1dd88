"""``prncs``: the direct truck -> flatcar transshipment of Zhang et al. (J. Adv. Transp.
2020): a pre-manifest matches every container to one flatcar slot and trucks bring
them."""

from __future__ import annotations

import math

import numpy as np

from yardopt.errors import InvalidArgument
from yardopt.generate.equipment import (
    CRANE_ASSUMPTIONS,
    DOUBLE_WAGON,
    LARGER_DAYS,
    LONGEST_RAILS,
    SINGLE_WAGON,
    WAGON_GAP,
    add_rmg,
    container_id,
)
from yardopt.model import Instance, InstanceBuilder, Reach

#: Free rails (m) before the first wagon and after the last.
_END = 20.0


def prncs(
    n_containers: int = 55,
    n_flatcars: int | None = None,
    *,
    seed: int = 0,
    mean_interarrival: float = 180.0,
    name: str | None = None,
) -> Instance:
    """Trucks bring ``n_containers`` 40 ft boxes straight onto their flatcars.

    Parameters
    ----------
    n_containers
        Boxes (moves), one per truck.
    n_flatcars
        Wagons in the train (default: one per box); when fewer than the boxes,
        the difference are two-platform wagons carrying two boxes. The train stands on
        one track, so the rails (10 km at most) hold at most 638 boxes one a wagon and
        724 on 362 wagons of two: a longer train is refused before anything is drawn
        (:func:`~yardopt.generate.day` draws more trains).
    mean_interarrival
        Mean seconds between truck arrivals (Poisson arrivals), so a queue builds
        up when the crane is slower than the trucks.
    """
    if n_containers < 1:
        raise InvalidArgument("n_containers must be >= 1")
    explicit = bool(n_flatcars)
    n_flatcars = n_flatcars or n_containers
    if not n_containers / 2 <= n_flatcars <= n_containers:
        raise InvalidArgument("n_flatcars must lie between n_containers / 2 and n_containers")
    _check_length(n_containers, n_flatcars, explicit)
    rng = np.random.default_rng(seed)
    builder = InstanceBuilder(name or f"prncs_{n_containers}", rails_length=1.0)
    doubles = n_containers - n_flatcars
    places: list[str] = []
    x = _END
    is_double = np.zeros(n_flatcars, bool)
    is_double[rng.choice(n_flatcars, size=doubles, replace=False)] = True
    builder.add_track("T1", y=4.5, deck_height=1.2)
    for w in range(n_flatcars):
        length, slots = DOUBLE_WAGON if is_double[w] else SINGLE_WAGON
        builder.add_flatcar("T1", f"W{w + 1:03d}", x=round(x, 3), length=length, slots=slots)
        places += [f"flatcar W{w + 1:03d} slot {s}" for s in slots]
        x += length + WAGON_GAP
    # the wagons' length is checked exactly; summed in floats it may end a hair past a
    # whole metre that it reaches exactly
    rails = min(math.ceil(x + _END), int(LONGEST_RAILS))
    builder.rails_length = rails
    builder.add_lane("L1", y=26.0)
    add_rmg(builder, "RMG1", (10.0, 15.0, 9.8), Reach(0.0, rails, 0.0, 31.0))
    arrivals = np.cumsum(rng.exponential(mean_interarrival, n_containers))
    arrivals -= arrivals[0]
    manifest = rng.permutation(len(places))
    used: set[str] = set()
    for i in range(n_containers):
        truck_x = float(np.clip(rng.normal(x / 2, x / 4), 5.0, rails - 5.0))
        builder.add_move(
            f"M{i + 1:03d}",
            container_id(rng, used),
            f"lane L1 x {truck_x:.1f}",
            places[manifest[i]],
            size_ft=40,
            weight=round(float(rng.uniform(8.0, 30.0)), 1),
            release=round(float(arrivals[i]), 1),
            truck=f"TRK{i + 1:03d}",
        )
    builder.description = (
        f"PRNCS direct transshipment: {n_containers} forty-foot containers "
        f"arrive by truck and go straight onto a train of {n_flatcars} "
        f"flatcars (generated, seed {seed})."
    )
    builder.assumptions = [
        *CRANE_ASSUMPTIONS,
        "span 31 m (Felixstowe): loading track at y = 4.5 m, truck lane at y = 26 m",
        f"{n_flatcars - doubles} single wagons of 14.6 m and {doubles} two-platform wagons "
        "of 26.5 m (two 40 ft boxes), 1 m between wagons",
        f"trucks arrive as a Poisson stream, mean {mean_interarrival:g} s apart; each "
        "parks along the lane near the middle of the train",
        "deck height 1.2 m, truck chassis 1.5 m, container height 2.591 m",
    ]
    return builder.build()


def _tenths(n_containers: int, n_flatcars: int) -> int:
    """The rails (tenths of a metre, exactly) a train of ``n_flatcars`` wagons for
    ``n_containers`` boxes needs: each wagon and the metre after it, and the free
    rails at both ends."""
    single, double = _WAGON_TENTHS
    doubles = n_containers - n_flatcars
    return round(10 * 2 * _END) + (n_flatcars - doubles) * single + doubles * double


#: A single and a two-platform wagon with the gap after it (tenths of a metre).
_WAGON_TENTHS = tuple(round(10 * (w[0] + WAGON_GAP)) for w in (SINGLE_WAGON, DOUBLE_WAGON))


def _check_length(n_containers: int, n_flatcars: int, explicit: bool) -> None:
    """Refuse a train whose rails would be longer than a terminal's, naming the most
    boxes (for these wagons) and wagons that fit."""
    longest = round(10 * LONGEST_RAILS)
    needed = _tenths(n_containers, n_flatcars)
    if needed <= longest:
        return
    single, double = _WAGON_TENTHS
    free = longest - _tenths(0, 0)
    one_each, two_each = free // single, 2 * (free // double)
    tail = (
        f"its rails would be {needed / 10:,.0f} m, longer than the {LONGEST_RAILS:,.0f} m a "
        f"terminal has; {LARGER_DAYS}"
    )
    if explicit and n_flatcars > one_each:
        raise InvalidArgument(
            f"n_flatcars: prncs lays out at most {one_each} flatcars on one track "
            f"({n_flatcars} flatcars: {tail})"
        )
    if explicit:
        # a box more turns a single wagon into a double: (double - single) tenths more
        fits = min(2 * n_flatcars, n_flatcars + (longest - _tenths(n_flatcars, n_flatcars))
                   // (double - single))  # fmt: skip
        most = f"{fits} boxes on {n_flatcars} flatcars"
    else:
        most = f"{one_each} boxes, one a flatcar"
    raise InvalidArgument(
        f"n_containers: prncs lays out at most {most} ({two_each} on {two_each // 2} "
        f"flatcars of two boxes) on one track ({n_containers} boxes: {tail})"
    )
