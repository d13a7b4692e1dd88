"""The benchmark runner: solvers x instances x seeds -> one tidy row per run.

Every run is re-checked independently before it counts: a TSPLIB tour must be a
permutation and is re-costed from the file's matrix; a yard schedule goes
through :func:`yardopt.timing.validate.schedule_problems`. A solver that does not
support an instance gives a ``skipped`` row with the reason. Runs go to worker
processes (``workers``, each with a stated share of the cores) or to a Dask
cluster; the CSV is rewritten atomically after every run, so an interrupted
sweep resumes where it stopped.
"""

from __future__ import annotations

import contextlib
import json
import resource
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numba
import numpy as np
import pandas as pd

from yardopt import api
from yardopt.day.sweep import Workers
from yardopt.errors import ModelError, YardoptError
from yardopt.io.atomic import atomic_write
from yardopt.io.cells import csv_text, restored_frame
from yardopt.io.markdown import markdown_table
from yardopt.registry import get
from yardopt.sources import READERS, read_source
from yardopt.timing.problem import Problem

ROW_COLUMNS = (
    "instance",
    "path",
    "n",
    "solver",
    "seed",
    "time_limit",
    "iterations_limit",
    "objective",
    "cost",
    "levels",
    "optimum",
    "bound",
    "gap",
    "gap_to",
    "gap_level",
    "valid",
    "status",
    "wall",
    "time_to_best",
    "iterations",
    "worker_rss_mib",
    "lateness",
    "late_moves",
    "truck_waiting",
    "truck_wait_mean",
    "truck_wait_max",
    "empty_travel",
    "makespan",
    "lateness_bound",
    "truck_waiting_bound",
    "empty_travel_bound",
    "makespan_bound",
    "message",
    "history",
    "complete",
)


def _suffixes() -> tuple[str, ...]:
    return tuple(READERS)


INSTANCE_SUFFIXES = _suffixes()
#: Solvers whose ``workers`` option takes the run's share of cores.
THREADED = {"exact": "workers"}


@dataclass(frozen=True)
class RunSpec:
    """One run: an instance file, a solver, a seed, its limits and solver options."""

    path: str
    solver: str
    seed: int
    time_limit: float | None = 10.0
    iterations: int | None = None
    options: tuple[tuple[str, Any], ...] = ()
    cores: int = 1

    def key(self) -> tuple[str, str, int, float, float]:
        return (self.path, self.solver, self.seed, _limit(self.time_limit), _limit(self.iterations))


def _num(value: float | None) -> float:
    return float("nan") if value is None else float(value)


def _limit(value: float | None) -> float:
    """A limit as a dictionary key: no limit (None, or NaN read back from CSV) is -1."""
    return -1.0 if value is None or value != value else float(value)


def instance_paths(items: Iterable[str | Path]) -> list[str]:
    """Instance files named directly, or found (recursively) in named folders."""
    found: list[str] = []
    for item in items:
        path = Path(item)
        if path.is_dir():
            found += sorted(
                str(p)
                for p in path.rglob("*")
                if p.suffix.lower() in INSTANCE_SUFFIXES and p.is_file()
            )
        else:
            found.append(str(path))
    return found


def run_one(spec: RunSpec) -> dict[str, Any]:
    """Solve once and check the answer; a solver's failure is a row, never a raise.

    The result is re-checked by its source (:mod:`yardopt.sources`): a TSPLIB tour
    re-costed from the file's matrix, a yard plan by the evaluator and the validator,
    a GCSPET plan against GCSPET's rules. A run cut short by Ctrl-C raises
    ``KeyboardInterrupt`` instead of giving a row.
    """
    # the run's share of the cores for the compiled kernels that run on several (the
    # travel matrices): a mask on numba's pool, not NUMBA_NUM_THREADS, which numba
    # refuses to see change once its threads have started in this process
    numba.set_num_threads(max(1, min(spec.cores, numba.config.NUMBA_NUM_THREADS)))
    row: dict[str, Any] = {
        "instance": Path(spec.path).stem,
        "path": spec.path,
        "solver": spec.solver,
        "seed": spec.seed,
        "time_limit": _num(spec.time_limit),
        "iterations_limit": _num(spec.iterations),
        "complete": True,
    }
    try:
        source = read_source(spec.path)
        solver = get(spec.solver)
    except YardoptError as err:
        row.update(valid=False, status="error", message=str(err))
        return row
    row["n"] = source.n_moves
    optimum = getattr(source.instance, "optimum", None) or getattr(
        source.instance, "best_known", None
    )
    row["optimum"] = optimum
    try:
        problem = source.problem(None)  # held through the solve: built once (YardSource)
        reason = solver.supports(problem)
    except YardoptError as err:
        row.update(valid=False, status="error", message=str(err))
        return row
    if reason:
        row.update(valid=False, status="skipped", message=reason)
        return row
    options = dict(spec.options)
    if spec.solver in THREADED:
        options.setdefault(THREADED[spec.solver], spec.cores)
    started = time.perf_counter()
    try:
        result = api.solve(
            source,
            spec.solver,
            time_limit=spec.time_limit,
            max_iterations=spec.iterations,
            seed=spec.seed,
            options=options,
        )
    except Exception as err:  # a failing solver is a row, not a crashed sweep
        row.update(
            valid=False,
            status="error",
            message=f"{type(err).__name__}: {err}",
            wall=time.perf_counter() - started,
        )
        return row
    if result.stop_reason == "interrupted":
        raise KeyboardInterrupt  # a run cut short is no measurement: stop the sweep
    wall = time.perf_counter() - started
    cost, bound = result.cost, result.bound  # in seconds for yard instances
    single = len(cost) == 1
    if optimum and single:
        reference, gap_to = (float(optimum), "optimum")
        gap = (cost[0] - reference) / reference
        gap_level = cost.names[0]
    else:
        gap_to, gap = "bound", result.gap if result.gap is not None else np.nan
        gap_level = _gap_level(cost, bound)
    # histories in the reported cost's units (seconds for yard instances), first level
    history = [[round(t, 4), int(i), float(c[0])] for t, i, c in result.history]
    kpis = result.kpis or {}
    row.update(
        objective=result.objective_name,
        cost=cost[0],
        levels=json.dumps(list(cost)),
        bound=bound[0] if bound is not None else np.nan,
        gap=gap,
        gap_to=gap_to,
        gap_level=gap_level,
        valid=True,  # yardopt.solve re-checked it through its source
        status=result.status,
        wall=wall,
        time_to_best=result.time_to_best if result.time_to_best is not None else np.nan,
        iterations=result.iterations,
        worker_rss_mib=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        message=result.message,
        history=json.dumps(history),
        lateness=kpis.get("lateness", np.nan),
        late_moves=kpis.get("due_violations", np.nan),
        truck_waiting=kpis.get("truck_wait_total", np.nan),
        truck_wait_mean=kpis.get("truck_wait_mean", np.nan),
        truck_wait_max=kpis.get("truck_wait_max", np.nan),
        empty_travel=kpis.get("empty_travel", np.nan),
        makespan=kpis.get("makespan", np.nan),
        **{f"{c}_bound": v for c, v in result.component_bounds.items() if c != "tour"},
    )
    return row


def _gap_level(cost: Any, bound: Any) -> str:
    if bound is None:
        return ""
    for name, value, low in zip(cost.names, cost, bound, strict=True):
        if value > low + 1e-9 * max(1.0, abs(low)):
            return str(name)
    return ""


def warm_up() -> None:
    """Load every solver and its compiled kernels once, so no timed run pays for it."""
    tiny = Problem.from_matrix(
        np.array([[0, 2, 9, 4], [1, 0, 6, 3], [5, 8, 0, 7], [6, 3, 2, 0]]), "warm-up"
    )
    for name, solver in api.available_solvers().items():
        prepare = getattr(solver, "prepare", None)
        if prepare is not None:
            prepare()
        try:
            api.solve(tiny, name, time_limit=0.05, max_iterations=2)
        except Exception:  # a solver that cannot take the toy problem warms up on its run
            pass


def _write(frame: pd.DataFrame, out: Path) -> None:
    """The run table, no text cell a spreadsheet would run (an instance named
    ``=HYPERLINK(...)``: :func:`~yardopt.io.cells.csv_text`); :func:`_done` reads it back."""
    atomic_write(out, csv_text(frame))


def _done(out: Path | None) -> pd.DataFrame:
    """The finished runs of an earlier sweep: rows that say they are complete (a row
    cut in half by a crash lacks its last column and is run again)."""
    if out is None or not out.exists():
        return pd.DataFrame(columns=list(ROW_COLUMNS))

    try:
        frame = restored_frame(pd.read_csv(out))  # the texts as they were, apostrophes off
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as err:
        raise ModelError("", f"cannot resume from it: {err}".splitlines()[0], str(out)) from None
    frame = frame.reindex(columns=list(ROW_COLUMNS))
    return frame[frame["complete"] == True].copy()  # noqa: E712 - booleans or NaN


def run_sweep(
    specs: Sequence[RunSpec],
    *,
    workers: int = 1,
    out: str | Path | None = None,
    cluster: str | Any | None = None,
    progress: Callable[[dict[str, Any], int, int], None] | None = None,
) -> pd.DataFrame:
    """Run every spec not already in ``out``; return all rows (old and new).

    Parameters
    ----------
    workers
        Local worker processes (ignored with ``cluster``); where the runs go, and a
        run whose process died run again: :class:`yardopt.day.sweep.Workers`.
    out
        CSV to resume from and to rewrite atomically after each run.
    cluster
        A Dask scheduler address (or a ``distributed.Client``) to send the runs to.
    """
    out = Path(out) if out is not None else None
    previous = _done(out)
    seen = {
        (r.path, r.solver, int(r.seed), _limit(r.time_limit), _limit(r.iterations_limit))
        for r in previous.itertuples()
    }
    todo = [s for s in specs if s.key() not in seen]
    rows: list[dict[str, Any]] = previous.to_dict("records")

    def record(row: dict[str, Any]) -> None:
        rows.append(row)
        if out is not None:
            _write(pd.DataFrame(rows).reindex(columns=list(ROW_COLUMNS)), out)
        if progress:
            progress(row, len(rows) - len(previous), len(todo))

    with (
        Workers(workers=workers, cluster=cluster, setup=warm_up) as where,
        contextlib.closing(where.completed(run_one, todo)) as finished,
    ):
        for row in finished:
            record(row)
    frame = pd.DataFrame(rows).reindex(columns=list(ROW_COLUMNS))
    order = {s.key(): i for i, s in enumerate(specs)}
    frame["_order"] = [
        order.get(
            (r.path, r.solver, int(r.seed), _limit(r.time_limit), _limit(r.iterations_limit)),
            len(order),
        )
        for r in frame.itertuples()
    ]
    return frame.sort_values("_order", kind="stable").drop(columns="_order").reset_index(drop=True)


def summarise(runs: pd.DataFrame) -> pd.DataFrame:
    """Per instance and solver: mean/best/worst gap (%), hits of the optimum, times."""

    def hits(gaps: pd.Series) -> int:
        return int((gaps.fillna(np.inf) <= 1e-12).sum())

    done = runs[runs["status"] != "skipped"]
    grouped = done.groupby(["instance", "solver"], sort=False)
    table = grouped.agg(
        n=("n", "first"),
        runs=("seed", "count"),
        valid=("valid", "sum"),
        mean_cost=("cost", "mean"),
        best_cost=("cost", "min"),
        mean_gap=("gap", "mean"),
        best_gap=("gap", "min"),
        worst_gap=("gap", "max"),
        gap_to=("gap_to", "first"),
        hits=("gap", hits),
        mean_wall=("wall", "mean"),
        mean_time_to_best=("time_to_best", "mean"),
        worker_rss_mib=("worker_rss_mib", "max"),
    )
    for col in ("mean_gap", "best_gap", "worst_gap"):
        table[col] = 100 * table[col]
    return table.reset_index()


#: Columns of the Markdown summary (:func:`summary_markdown`).
SUMMARY_COLUMNS = (
    "instance",
    "n",
    "solver",
    "runs",
    "valid",
    "mean_cost",
    "mean_gap",
    "best_gap",
    "worst_gap",
    "gap_to",
    "hits",
    "mean_time_to_best",
    "mean_wall",
    "worker_rss_mib",
)


def summary_markdown(runs: pd.DataFrame) -> str:
    """The per-instance, per-solver summary as a Markdown table, with skip reasons."""
    text = markdown_table(summarise(runs)[list(SUMMARY_COLUMNS)])
    skipped = runs[runs["status"] == "skipped"].drop_duplicates(["instance", "solver"])
    notes = [f"- {r.solver} skipped {r.instance}: {r.message}" for r in skipped.itertuples()]
    if (runs["solver"] == "lkh").any():
        notes.append("- lkh is LKH-3 through elkai: non-commercial licence, a peer only")
    return text + ("\n\n" + "\n".join(notes) if notes else "")


def specs_for(
    paths: Iterable[str],
    solvers: Iterable[str],
    seeds: Sequence[int],
    time_limit: float | None,
    *,
    iterations: int | None = None,
    deterministic_runs: int = 1,
    cores: int = 1,
) -> list[RunSpec]:
    """Every (instance, solver, seed); solvers that ignore the seed run ``deterministic_runs``."""
    installed = api.available_solvers()
    specs = []
    for path in paths:
        for solver in solvers:
            stochastic = getattr(installed.get(solver), "stochastic", True)
            chosen = seeds if stochastic else list(range(min(deterministic_runs, len(seeds))))
            specs += [
                RunSpec(str(path), solver, seed, time_limit, iterations, cores=cores)
                for seed in chosen
            ]
    return specs


__all__ = [
    "ROW_COLUMNS",
    "SUMMARY_COLUMNS",
    "RunSpec",
    "instance_paths",
    "run_one",
    "run_sweep",
    "specs_for",
    "summarise",
    "summary_markdown",
    "warm_up",
]
