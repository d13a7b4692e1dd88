"""TSPLIB benchmark (issues [3] and [4]): aco and ortools side by side.

Every ATSP instance in ../shared/data/tsplib/atsp (and with --symmetric the TSP
set), ``--seeds`` runs of ``--time-limit`` seconds per solver, ``--workers``
runs at a time (one core each). Writes the run table (CSV) and prints the
summary per instance and solver as Markdown.

Usage: python benchmarks/tsplib.py [--time-limit 10] [--seeds 10] [--workers 2]
       [--solvers aco,ortools] [--deterministic-runs 3] [--symmetric] [--out runs.csv]
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

from yardopt.bench import RunSpec, run_sweep, summarise
from yardopt.io.markdown import markdown_table

SHARED = Path(__file__).resolve().parent.parent.parent / "shared" / "data" / "tsplib"
DETERMINISTIC = {"ortools"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=10.0)
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument(
        "--deterministic-runs", type=int, default=3, help="runs of solvers that ignore the seed"
    )
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--solvers", default="aco,ortools")
    parser.add_argument("--symmetric", action="store_true", help="also the TSP set")
    parser.add_argument("--only", help="comma-separated instance names")
    parser.add_argument("--out", default="tsplib_runs.csv")
    args = parser.parse_args()
    paths = sorted((SHARED / "atsp").glob("*.atsp"))
    if args.symmetric:
        paths += sorted((SHARED / "tsp").glob("*.tsp"))
    if args.only:
        keep = set(args.only.split(","))
        paths = [p for p in paths if p.stem in keep]
    specs = []
    for path in paths:
        for solver in args.solvers.split(","):
            runs = args.deterministic_runs if solver in DETERMINISTIC else args.seeds
            specs += [RunSpec(str(path), solver, seed, args.time_limit) for seed in range(runs)]
    started = time.perf_counter()

    def progress(row, done, total):
        gap = row.get("gap")
        shown = f"{100 * gap:.3f} %" if gap == gap and gap is not None else "-"
        print(
            f"[{done}/{total}] {row['instance']} {row['solver']} seed {row['seed']}: gap {shown}",
            file=sys.stderr,
        )

    runs = run_sweep(specs, workers=args.workers, progress=progress)
    runs.to_csv(args.out, index=False)
    print(
        f"# {len(runs)} runs, {args.time_limit:g} s each, {args.workers} worker(s), "
        f"{time.perf_counter() - started:.0f} s; machine {platform.machine()}, "
        f"{platform.python_version()}, numpy {np.__version__}\n"
    )
    table = summarise(runs)
    cols = [
        "instance",
        "n",
        "solver",
        "runs",
        "valid",
        "mean_cost",
        "mean_gap",
        "best_gap",
        "worst_gap",
        "hits",
        "mean_time_to_best",
        "mean_wall",
        "worker_rss_mib",
    ]
    print(markdown_table(table[cols]))


if __name__ == "__main__":
    main()
