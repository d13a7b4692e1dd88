"""GCSPET benchmark (issue [6]): Guo et al.'s small and large sets, generated, several cranes.

Small set: jobs {10, 15, 20, 25} x cranes {2, 3, 4}, five instances a size (seeds
0-4, truck shares 0.1-0.5 in turn). ``exact`` runs on instances up to
``--exact-jobs`` jobs with ``--exact-limit`` seconds; ``fleet``, ``ortools`` and
``fcfs`` on all. Large set: jobs {40, 60, 80, 100} x cranes {4, 5, 6}, ``--large``
instances a size, heuristics only (``fleet`` with ``--large-limit`` seconds).

Gaps are to the proven optimum where ``exact`` proved one, else to the best lower
bound any run found (the fleet bound, or CP-SAT's). Objective: makespan plus total
truck sojourn (Guo et al. 2018). Generated files go to ``--folder``.

Usage: python benchmarks/gcspet.py [--small-limit 10] [--exact-limit 60] [--large-limit 30]
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from yardopt.bench import RunSpec, run_sweep
from yardopt.generate import GCSPET_LARGE, GCSPET_SMALL, gcspet
from yardopt.io.gcspet import write_dat
from yardopt.io.markdown import markdown_table

SHARES = (0.1, 0.2, 0.3, 0.4, 0.5)


def _instances(folder: Path, sizes, count: int) -> list[tuple[str, int, int]]:
    out = []
    for jobs, cranes in sizes:
        for seed in range(count):
            share = SHARES[seed % len(SHARES)]
            path = folder / f"{jobs}_{cranes}_{share:g}_{seed}.dat"
            if not path.exists():
                write_dat(path, gcspet(jobs, cranes, share, seed=seed))
            out.append((str(path), jobs, cranes))
    return out


def _table(runs: pd.DataFrame, sizes: dict[str, tuple[int, int]]) -> pd.DataFrame:
    runs = runs[runs["status"].isin(["optimal", "feasible"])].copy()
    runs["jobs"] = runs["path"].map(lambda p: sizes[p][0])
    runs["cranes"] = runs["path"].map(lambda p: sizes[p][1])
    proven = runs[(runs["solver"] == "exact") & (runs["status"] == "optimal")]
    optimum = proven.groupby("path")["cost"].min()
    bound = runs.groupby("path")["bound"].max()
    runs["reference"] = runs["path"].map(lambda p: optimum.get(p, bound.get(p)))
    runs["to"] = runs["path"].map(lambda p: "optimum" if p in optimum else "bound")
    runs["gap"] = (runs["cost"] - runs["reference"]) / runs["reference"]
    rows = []
    for (jobs, cranes, solver), group in runs.groupby(["jobs", "cranes", "solver"]):
        opt = group[group["to"] == "optimum"]
        rows.append(
            {
                "jobs": jobs,
                "cranes": cranes,
                "solver": solver,
                "runs": len(group),
                "proven": int((group["status"] == "optimal").sum()) if solver == "exact" else "",
                "mean cost": f"{group['cost'].mean():.1f}",
                "gap to optimum": f"{100 * opt['gap'].mean():.2f} % ({len(opt)})"
                if len(opt)
                else "",
                "gap to bound": f"{100 * group['gap'].mean():.2f} %",
                "mean time s": f"{group['wall'].mean():.2f}",
                "max time s": f"{group['wall'].max():.2f}",
                "rss MiB": f"{group['worker_rss_mib'].max():.0f}",
            }
        )
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=5, help="instances per small size")
    parser.add_argument("--large", type=int, default=2, help="instances per large size")
    parser.add_argument("--small-limit", type=float, default=10.0)
    parser.add_argument("--exact-limit", type=float, default=60.0)
    parser.add_argument("--exact-jobs", type=int, default=20)
    parser.add_argument("--large-limit", type=float, default=30.0)
    parser.add_argument("--solvers", default="fleet,ortools,fcfs")
    parser.add_argument("--large-solvers", default="fleet,fcfs")
    parser.add_argument("--ortools-limit", type=float, help="default: the heuristics' limit")
    parser.add_argument("--folder", default="bench_gcspet_instances")
    parser.add_argument("--out", default="gcspet_runs.csv")
    parser.add_argument("--workers", type=int, default=1)
    args = parser.parse_args()
    folder = Path(args.folder)
    folder.mkdir(exist_ok=True)
    small = _instances(folder, GCSPET_SMALL, args.count)
    large = _instances(folder, GCSPET_LARGE, args.large)

    def limit(solver: str, default: float) -> float:
        return args.ortools_limit if solver == "ortools" and args.ortools_limit else default

    specs = []
    for path, jobs, _ in small:
        if jobs <= args.exact_jobs:
            specs.append(RunSpec(path, "exact", 0, args.exact_limit, cores=2))
        specs += [RunSpec(path, s, 0, limit(s, args.small_limit)) for s in args.solvers.split(",")]
    for path, _, _ in large:
        specs += [
            RunSpec(path, s, 0, limit(s, args.large_limit)) for s in args.large_solvers.split(",")
        ]
    started = time.perf_counter()
    runs = run_sweep(
        specs,
        workers=args.workers,
        out=args.out,
        progress=lambda r, d, t: print(
            f"[{d}/{t}] {r['instance']} {r['solver']} {r.get('status')} {r.get('cost')}",
            file=sys.stderr,
        ),
    )
    sizes = {p: (j, c) for p, j, c in small + large}
    print(
        f"# {len(runs)} runs in {time.perf_counter() - started:.0f} s; heuristics "
        f"{args.small_limit:g} s (small) / {args.large_limit:g} s (large), exact "
        f"{args.exact_limit:g} s on 2 workers; {platform.machine()}, python "
        f"{platform.python_version()}, numpy {np.__version__}\n"
    )
    print(markdown_table(_table(runs, sizes)))


if __name__ == "__main__":
    main()
