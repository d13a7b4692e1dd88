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
    SINGLE_WAGON,
    WAGON_GAP,
    add_rmg,
    container_id,
)
from yardopt.model import Instance, InstanceBuilder, Reach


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
        the difference are two-platform wagons carrying two boxes.
    mean_interarrival
        Mean seconds between truck arrivals (Poisson arrivals), so a queue builds
        up when the crane is slower than the trucks.
    """
    if n_containers < 1:
        raise InvalidArgument("n_containers must be >= 1")
    n_flatcars = n_flatcars or n_containers
    if not n_containers / 2 <= n_flatcars <= n_containers:
        raise InvalidArgument("n_flatcars must lie between n_containers / 2 and n_containers")
    rng = np.random.default_rng(seed)
    builder = InstanceBuilder(name or f"prncs_{n_containers}", rails_length=1.0)
    doubles = n_containers - n_flatcars
    places: list[str] = []
    x = 20.0
    is_double = np.zeros(n_flatcars, bool)
    is_double[rng.choice(n_flatcars, size=doubles, replace=False)] = True
    builder.add_track("T1", y=4.5, deck_height=1.2)
    for w in range(n_flatcars):
        length, slots = DOUBLE_WAGON if is_double[w] else SINGLE_WAGON
        builder.add_flatcar("T1", f"W{w + 1:03d}", x=round(x, 3), length=length, slots=slots)
        places += [f"flatcar W{w + 1:03d} slot {s}" for s in slots]
        x += length + WAGON_GAP
    rails = math.ceil(x + 20.0)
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
