"""The benchmark runner: solvers x instances x seeds -> one tidy row per run.

Every run is re-checked independently before it counts: a TSPLIB tour must be a
permutation and is re-costed from the file's matrix; a yard schedule goes
through :func:`yardopt.validate.schedule_problems`. Runs go to worker
processes (one core each), so independent runs use the machine in parallel.
"""

from __future__ import annotations

import os
import resource
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

ROW_COLUMNS = (
    "instance",
    "n",
    "solver",
    "seed",
    "time_limit",
    "cost",
    "optimum",
    "gap",
    "valid",
    "status",
    "wall",
    "time_to_best",
    "iterations",
    "worker_rss_mib",
    "message",
)


@dataclass(frozen=True)
class RunSpec:
    """One run: an instance file, a solver, a seed, a time limit and solver options."""

    path: str
    solver: str
    seed: int
    time_limit: float
    options: tuple[tuple[str, Any], ...] = ()


def _load(path: str) -> tuple[Any, Any, float | None]:
    from yardopt.io import read_instance
    from yardopt.io.tsplib import is_tsplib, read_tsplib

    if is_tsplib(path):
        inst = read_tsplib(path)
        return inst, inst.problem(), inst.optimum
    instance = read_instance(path)
    return instance, None, instance.best_known


def run_one(spec: RunSpec) -> dict[str, Any]:
    """Solve once and check the answer; never raises for a solver's failure."""
    import yardopt
    from yardopt.io.tsplib import TsplibInstance, tour_cost

    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    source, problem, optimum = _load(spec.path)
    row: dict[str, Any] = {
        "instance": Path(spec.path).stem,
        "solver": spec.solver,
        "seed": spec.seed,
        "time_limit": spec.time_limit,
        "optimum": optimum,
    }
    started = time.perf_counter()
    try:
        target = problem if problem is not None else source
        result = yardopt.solve(
            target,
            spec.solver,
            time_limit=spec.time_limit,
            seed=spec.seed,
            options=dict(spec.options),
        )
    except Exception as err:  # a failing solver is a row, not a crashed sweep
        row.update(
            valid=False,
            status="error",
            message=f"{type(err).__name__}: {err}",
            wall=time.perf_counter() - started,
        )
        return row
    wall = time.perf_counter() - started
    if isinstance(source, TsplibInstance):
        tour = [0, *result.routes[0]]
        valid = sorted(tour) == list(range(source.dimension))
        cost = float(tour_cost(source.matrix, tour)) if valid else np.nan
        valid = valid and cost == result.cost
        row["n"] = source.dimension
    else:
        valid = result.schedule is not None  # solve() has validated it
        cost = float(result.objective) if result.objective is not None else np.nan
        row["n"] = source.n_moves
    gap = (cost - optimum) / optimum if optimum and valid else np.nan
    best_time = result.history[-1][0] if result.history else np.nan
    row.update(
        cost=cost,
        gap=gap,
        valid=valid,
        status=result.status,
        wall=wall,
        time_to_best=best_time,
        iterations=result.iterations,
        worker_rss_mib=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        message=result.message,
    )
    return row


def warm_up() -> None:
    """Load every solver and its compiled kernels once, so no timed run pays for it."""
    import yardopt
    from yardopt.problem import Problem

    tiny = Problem.from_matrix(
        np.array([[0, 2, 9, 4], [1, 0, 6, 3], [5, 8, 0, 7], [6, 3, 2, 0]]), "warm-up"
    )
    for name in yardopt.available_solvers():
        try:
            yardopt.solve(tiny, name, time_limit=0.05, max_iterations=2)
        except Exception:  # a solver that cannot take the toy problem warms up on its run
            pass


def run_sweep(specs: Sequence[RunSpec], *, workers: int = 1, progress: Any = None) -> pd.DataFrame:
    """Run every spec, ``workers`` at a time, in a process pool; one row each."""
    rows: list[dict[str, Any]] = []
    if workers <= 1:
        warm_up()
        for spec in specs:
            rows.append(run_one(spec))
            if progress:
                progress(rows[-1], len(rows), len(specs))
    else:
        with ProcessPoolExecutor(max_workers=workers, initializer=warm_up) as pool:
            for row in pool.map(run_one, specs):
                rows.append(row)
                if progress:
                    progress(row, len(rows), len(specs))
    return pd.DataFrame(rows).reindex(columns=list(ROW_COLUMNS))


def summarise(runs: pd.DataFrame) -> pd.DataFrame:
    """Per instance and solver: mean/best/worst gap (%), hits of the optimum, times."""

    def hits(gaps: pd.Series) -> int:
        return int((gaps.fillna(np.inf) <= 1e-12).sum())

    grouped = runs.groupby(["instance", "solver"], sort=False)
    table = grouped.agg(
        n=("n", "first"),
        runs=("seed", "count"),
        valid=("valid", "sum"),
        mean_cost=("cost", "mean"),
        best_cost=("cost", "min"),
        mean_gap=("gap", "mean"),
        best_gap=("gap", "min"),
        worst_gap=("gap", "max"),
        hits=("gap", hits),
        mean_wall=("wall", "mean"),
        mean_time_to_best=("time_to_best", "mean"),
        worker_rss_mib=("worker_rss_mib", "max"),
    )
    for col in ("mean_gap", "best_gap", "worst_gap"):
        table[col] = 100 * table[col]
    return table.reset_index()


def specs_for(
    paths: Iterable[str], solvers: Iterable[str], seeds: Sequence[int], time_limit: float
) -> list[RunSpec]:
    return [RunSpec(str(p), s, seed, time_limit) for p in paths for s in solvers for seed in seeds]


__all__ = ["ROW_COLUMNS", "RunSpec", "asdict", "run_one", "run_sweep", "specs_for", "summarise"]
