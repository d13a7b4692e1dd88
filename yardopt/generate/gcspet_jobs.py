"""``gcspet``: instances of Guo et al.'s GCSPET problem drawn from their published
distributions."""

from __future__ import annotations

import numpy as np

from yardopt.errors import InvalidArgument
from yardopt.io.gcspet import GcspetInstance

#: Guo et al.'s instance sizes (jobs x cranes), small and large sets.
GCSPET_SMALL = tuple((j, q) for j in (10, 15, 20, 25) for q in (2, 3, 4))
GCSPET_LARGE = tuple((j, q) for j in (40, 60, 80, 100) for q in (4, 5, 6))


def gcspet(
    n_jobs: int = 10,
    n_cranes: int = 2,
    truck_share: float = 0.3,
    *,
    seed: int = 0,
    name: str | None = None,
) -> GcspetInstance:
    """A GCSPET instance drawn from Guo et al.'s published distributions.

    Processing times ~ U{3..10}; truck jobs (``round(truck_share * n)`` of them)
    arrive ~ U{1, sum(p) / cranes}, train jobs at 0; positions ~ U{1..n}, at most
    two train jobs and two truck jobs a position (of each kind, the first unloads,
    the second loads: up to four jobs at one position, as GCSPET.jl's generator
    places them); cranes start evenly spaced (``step = round(n / cranes)``, the
    first at U{1..step-1}); one bay of safety, one time unit a bay (domain brief,
    section 5; Guo, Cheng, Wang & Boysen 2018).
    """
    if n_jobs < 1 or n_cranes < 1:
        raise InvalidArgument("n_jobs and n_cranes must be >= 1")
    if not 0 <= truck_share <= 1:
        raise InvalidArgument("truck_share must lie in [0, 1]")
    step = round(n_jobs / n_cranes)
    if n_cranes > 1 and step < 2:
        raise InvalidArgument(
            f"{n_cranes} cranes do not fit two bays apart over {n_jobs} positions"
        )
    rng = np.random.default_rng(seed)
    n_truck = round(truck_share * n_jobs)
    processing = rng.integers(3, 11, size=n_jobs)
    latest = max(1, int(processing.sum()) // n_cranes)
    truck = np.arange(n_jobs) >= n_jobs - n_truck
    arrival = np.where(truck, rng.integers(1, latest + 1, size=n_jobs), 0)
    positions = np.zeros(n_jobs, np.int64)
    loading = np.zeros(n_jobs, bool)
    # train and truck jobs are placed apart, each kind at most twice a position
    count: dict[tuple[bool, int], int] = {}
    for j in range(n_jobs):
        kind = bool(truck[j])
        while True:
            bay = int(rng.integers(1, n_jobs + 1))
            if count.get((kind, bay), 0) < 2:
                break
        loading[j] = count.get((kind, bay), 0) == 1
        count[(kind, bay)] = count.get((kind, bay), 0) + 1
        positions[j] = bay
    first = int(rng.integers(1, max(step - 1, 1) + 1))
    starts = np.array([first + c * step for c in range(n_cranes)], np.int64)
    label = name or f"{n_jobs}_{n_cranes}_{truck_share:g}_{seed}"
    return GcspetInstance(
        name=label,
        crane_starts=starts,
        ids=np.arange(n_jobs, dtype=np.int64),
        positions=positions,
        truck=truck,
        processing=processing.astype(np.int64),
        loading=loading,
        arrival=arrival.astype(np.int64),
    )
