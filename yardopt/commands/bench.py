"""``yardopt bench``: solvers on instance files or folders, a table of cost, gap, time
and memory; runs on this machine's processes or a Dask cluster, resumed from ``--out``."""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from yardopt.bench import instance_paths, run_sweep, specs_for, summary_markdown
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    chosen_solvers,
    count,
    plotting,
    png_file,
    positive_float,
    save_png,
    say,
)
from yardopt.day.sweep import SCHEDULER_VARIABLE, scheduler
from yardopt.io import atomic_write


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "bench", "benchmark solvers on instance files or folders", run,
                    reads=("instances",), writes=("out", "markdown", "plot"))  # fmt: skip
    p.add_argument("instances", nargs="+", help="yard, GCSPET and TSPLIB files, or folders")
    p.add_argument("--solvers", default="aco,ortools,nearest,fcfs")
    p.add_argument("--seeds", type=count, default=10)
    p.add_argument(
        "--deterministic-runs", type=count, default=1, help="runs of solvers that ignore the seed"
    )
    p.add_argument("--time-limit", type=positive_float, default=10.0, help="seconds per run")
    p.add_argument("--iterations", type=count, help="iteration limit per run")
    add_where_options(p)
    p.add_argument("--out", default="bench_runs.csv", help="run table; resumed if it exists")
    p.add_argument("--markdown", help="write the summary table")
    p.add_argument("--plot", type=png_file, help="write gap-vs-time and convergence figures (PNG)")


def add_where_options(p: argparse.ArgumentParser) -> None:
    """Where a sweep's runs go (``bench``, ``simulate``): processes of this machine or a
    Dask cluster (:class:`yardopt.day.sweep.Workers`); :func:`cluster_of` reads them."""
    p.add_argument("--workers", type=count, default=1, help="parallel runs on this machine")
    p.add_argument("--cluster", help=f"Dask scheduler address (or {SCHEDULER_VARIABLE})")


def cluster_of(args: argparse.Namespace) -> str | None:
    """The Dask scheduler named by ``--cluster`` or the environment, if any."""
    return scheduler(args.cluster)


def run(args: argparse.Namespace) -> int:
    paths = instance_paths(args.instances)
    if not paths:
        raise BadInput("bench: no instance files found")
    for path in paths:
        if not Path(path).exists():
            raise BadInput(f"{path}: no such file")
    solvers = chosen_solvers(args.solvers)
    cluster = cluster_of(args)
    cores = max(1, (os.cpu_count() or 1) // max(1, args.workers)) if not cluster else 1
    specs = specs_for(
        paths,
        solvers,
        list(range(args.seeds)),
        args.time_limit,
        iterations=args.iterations,
        deterministic_runs=args.deterministic_runs,
        cores=cores,
    )
    where = f"Dask cluster {cluster}" if cluster else f"{args.workers} worker process(es)"
    if not args.quiet:
        most = sum(spec.time_limit or 0.0 for spec in specs) / max(1, args.workers)
        say(
            f"bench: {len(specs)} runs on {where}, {cores} core(s) per run; at most about "
            f"{most:,.0f} s of search (the time limits)",
            file=sys.stderr,
        )
    progress = None if args.quiet else _progress_line(time.perf_counter())
    runs = run_sweep(specs, workers=args.workers, out=args.out, cluster=cluster, progress=progress)
    text = summary_markdown(runs)
    say(text)
    if args.markdown:
        atomic_write(args.markdown, text + "\n")
    if args.plot:
        save_png(plotting().plot_bench(runs), Path(args.plot))
    return 0


def _progress_line(started: float) -> Callable[[dict[str, Any], int, int], None]:
    """A line on stderr after each run: a bar, the time so far and left, the run."""

    def show(row: dict[str, Any], done: int, total: int) -> None:
        gap = row.get("gap")
        shown = f"{100 * gap:.3f} %" if isinstance(gap, float) and gap == gap else row["status"]
        filled = int(30 * done / max(total, 1))
        elapsed = time.perf_counter() - started
        # what is left at the pace so far (done and total count only runs not resumed)
        eta = elapsed / max(done, 1) * (total - done)
        say(
            f"[{'#' * filled}{'.' * (30 - filled)}] {done}/{total} {elapsed:6.0f} s, "
            f"about {eta:,.0f} s left  {row['instance']} {row['solver']} seed {row['seed']}: "
            f"{shown}",
            file=sys.stderr,
        )

    return show
