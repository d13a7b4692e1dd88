"""Scale (issue [10]): wall time, peak memory, objective, bound and gap per solver at the
sizes big terminals have, each run in a process of its own (so its peak memory is its
own), with the time limit beside each.

Instances: for one crane the ``mixed`` train of the issue's measurements
(``yardopt.generate.mixed``), for several cranes generated days (``yardopt.generate.day``)
long enough to keep the cranes about 60 % busy. ``nearest`` runs with no time limit;
``aco`` (one crane, up to 10,000 moves) and ``fleet`` (several) with the limit. The rule the
limit must keep: wall <= limit x 1.1 + 2 s, compiling excluded (done once, before).

With ``--phases`` it times the fixed work of a solve instead (issue [16]): reading the
file, building the problem (the travel matrices apart), the bounds, the solver, the
evaluator (with the KPIs) and the validator, per instance and solver, each run in a
process of its own after a warm-up run that compiles every kernel (so no phase counts
compiling); with ``--repeat`` each phase is the least over that many runs (a machine
shared with other work slows some runs). Instances: the one-crane week
(``yardopt.generate.day`` with one crane over 168 h, 9,958 moves) and the generated days
of ``--sizes`` moves on ``--cranes`` (more than one crane).

Usage: python benchmarks/scale.py [--time-limit 60] [--sizes 1000,2000,5000,10000,20000]
       [--cranes 1,4,6] [--out scale.csv]
       python benchmarks/scale.py --phases [--sizes 10000,20000] [--cranes 6]
       [--solvers nearest,fleet] [--time-limit 60] [--instances DIR] [--repeat 1]
       [--out phases.csv]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from yardopt.io.atomic import atomic_write
from yardopt.io.markdown import markdown_table

ROOT = Path(__file__).resolve().parent.parent
#: Seconds a move keeps a crane busy, roughly, and the share of time it is busy.
MOVE_SECONDS, BUSY = 150.0, 0.6

CHILD = """
import json, resource, sys, time
import yardopt
from yardopt.api import prepare
path, solver, limit = sys.argv[1], sys.argv[2], sys.argv[3]
prepare(solver)  # compiling is outside the limit (and cached after the first time)
started = time.perf_counter()
instance = yardopt.read_instance(path)
result = yardopt.solve(instance, solver, time_limit=None if limit == "none" else float(limit),
                       started=started)
wall = time.perf_counter() - started
print(json.dumps({
    "wall_s": wall,
    "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    "levels": list(result.cost.names),
    "cost": list(result.cost),  # seconds
    "bound": list(result.bound) if result.bound is not None else None,
    "gap": result.gap,
    "bound_methods": result.bound_methods,
    "late_moves": result.kpis.get("due_violations"),
    "truck_wait_mean_s": result.kpis.get("truck_wait_mean"),
    "iterations": result.iterations,
}))
"""


PHASES_CHILD = """
import json, resource, sys, time
import yardopt
from yardopt import api, sources
from yardopt.timing import problem as timing_problem
path, solver, limit = sys.argv[1], sys.argv[2], sys.argv[3]
api.prepare(solver)
spent = {}

def timed(owner, name, phase):
    inner = getattr(owner, name)
    def wrapper(*args, **kwargs):
        began = time.perf_counter()
        try:
            return inner(*args, **kwargs)
        finally:
            spent[phase] = spent.get(phase, 0.0) + time.perf_counter() - began
    setattr(owner, name, wrapper)

for owner, name, phase in (
    (timing_problem, "_travel_rows", "matrices"), (sources, "build_problem", "build"),
    (api, "_bounds", "bounds"), (sources, "evaluate", "evaluate"),
    (sources, "schedule_problems", "validate"), (sources.YardSource, "attach", "attach"),
    (api, "_solve_checked", "checked"),
):
    timed(owner, name, phase)
started = time.perf_counter()
instance = yardopt.read_instance(path)
read = time.perf_counter() - started
result = yardopt.solve(instance, solver, time_limit=None if limit == "none" else float(limit),
                       started=started)
total = time.perf_counter() - started
phases = {
    "read_s": read,
    "build_s": spent["build"] - spent.get("matrices", 0.0),
    "matrices_s": spent.get("matrices", 0.0),
    "bounds_s": spent["bounds"],
    "solve_s": spent["checked"] - spent["bounds"] - spent["attach"],
    "evaluate_s": spent.get("evaluate", 0.0),
    "validate_s": spent.get("validate", 0.0),
}
phases["other_s"] = total - sum(phases.values())
print(json.dumps({
    "moves": instance.n_moves, **phases, "total_s": total,
    "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    "cost": list(result.cost),
}))
"""
#: The one-crane week of the phase table: ``day`` with one crane over 168 h (9,958 moves).
WEEK_1 = {"trains": 88, "wagons": 25, "truck_moves": 2500, "cranes": 1, "hours": 168.0,
          "tracks": 4, "seed": 1}  # fmt: skip


def instance_for(moves: int, cranes: int, folder: Path) -> Path:
    from yardopt.generate import day, mixed
    from yardopt.io import write_instance

    if cranes == 1:
        path = folder / f"scale_{moves}_1.yaml"
        write_instance(mixed(moves, seed=1), path)
        return path
    hours = max(24.0, moves * MOVE_SECONDS / (cranes * 3600.0 * BUSY))
    gate = moves // 4
    per_train = 2 * 25 * 2 * 0.85
    trains = max(1, round((moves - gate) / per_train))
    tracks = max(4, math.ceil(trains / max(1, int(hours / 6))))
    instance = day(trains, 25, gate, cranes, hours, tracks=min(tracks, 8), seed=1)
    path = folder / f"scale_{moves}_{cranes}.yaml"
    write_instance(instance, path)
    return path


def _child(code: str, *argv: str) -> dict[str, object]:
    done = subprocess.run(
        [sys.executable, "-c", code, *argv],
        cwd=ROOT, capture_output=True, text=True, env=dict(os.environ),
    )  # fmt: skip
    if done.returncode != 0:
        return {"note": (done.stderr.strip().splitlines() or ["failed"])[-1][:80]}
    return dict(json.loads(done.stdout.strip().splitlines()[-1]))


def phases(args: argparse.Namespace) -> None:
    """The fixed costs of a solve at size, phase by phase (``--phases``)."""
    from yardopt.generate import day
    from yardopt.io import write_instance

    rows = []
    started = time.perf_counter()
    solvers = args.solvers.split(",")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(args.instances or tmp)  # --instances: written once, then reused
        folder.mkdir(parents=True, exist_ok=True)
        week = folder / "week_1.yaml"
        if not week.exists():
            write_instance(day(**WEEK_1, name="week_1"), week)  # type: ignore[arg-type]
        paths = [("week_1", week, 1)]
        for moves in (int(v) for v in args.sizes.split(",")):
            for cranes in (int(v) for v in args.cranes.split(",") if int(v) > 1):
                path = folder / f"scale_{moves}_{cranes}.yaml"
                if not path.exists():
                    path = instance_for(moves, cranes, folder)
                paths.append((f"day_{moves}_{cranes}", path, cranes))
        warm = folder / "warm.yaml"  # compiles every kernel the runs call, outside them
        if not warm.exists():
            write_instance(day(2, 6, 30, 2, 8.0, seed=4), warm)
        for solver in solvers:
            _child(PHASES_CHILD, str(warm), solver, "1")
        for name, path, cranes in paths:
            for solver in solvers:
                limit = "none" if solver == "nearest" else str(args.time_limit)
                if solver == "fleet" and cranes == 1:
                    continue
                row = {"instance": name, "cranes": cranes, "solver": solver, "limit_s": limit}
                runs = [_child(PHASES_CHILD, str(path), solver, limit) for _ in range(args.repeat)]
                row.update(runs[0])
                for key in (k for k in runs[0] if k.endswith("_s")):  # the least of each phase
                    row[key] = min(float(r.get(key, math.inf)) for r in runs)  # type: ignore[arg-type]
                rows.append(row)
                print(f"# {name}, {solver}: done", flush=True)
    frame = pd.DataFrame(rows)
    if args.out:
        atomic_write(args.out, frame.to_csv(index=False))
    columns = ["instance", "moves", "cranes", "solver", "limit_s", "read_s", "build_s",
               "matrices_s", "bounds_s", "solve_s", "evaluate_s", "validate_s", "other_s",
               "total_s", "rss_mib", "note"]  # fmt: skip
    print(
        f"# {len(frame)} runs, {time.perf_counter() - started:.0f} s; {platform.machine()}, "
        f"{os.cpu_count()} cores, python {platform.python_version()}, numpy {np.__version__}\n"
    )
    print(markdown_table(frame[[c for c in columns if c in frame.columns]], digits=2))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--sizes", default="1000,2000,5000,10000,20000")
    parser.add_argument("--cranes", default="1,4,6")
    parser.add_argument("--out", help="write every run as CSV")
    parser.add_argument("--phases", action="store_true", help="time the phases of a solve")
    parser.add_argument("--solvers", default="nearest,fleet", help="with --phases")
    parser.add_argument("--instances", help="with --phases: a folder to keep the instances in")
    parser.add_argument(
        "--repeat", type=int, default=1, help="with --phases: runs of each, the least time kept"
    )
    args = parser.parse_args()
    if args.phases:
        phases(args)
        return
    rows = []
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        for moves in (int(v) for v in args.sizes.split(",")):
            for cranes in (int(v) for v in args.cranes.split(",")):
                path = instance_for(moves, cranes, Path(tmp))
                searcher = "aco" if cranes == 1 else "fleet"
                runs = [("nearest", "none")]
                if not (searcher == "aco" and moves > 10_000):  # aco's goal stops at 10,000
                    runs.append((searcher, str(args.time_limit)))
                for solver, limit in runs:
                    done = subprocess.run(
                        [sys.executable, "-c", CHILD, str(path), solver, limit],
                        cwd=ROOT, capture_output=True, text=True, env=dict(os.environ),
                    )  # fmt: skip
                    row = {"moves": moves, "cranes": cranes, "solver": solver,
                           "time_limit_s": limit}  # fmt: skip
                    if done.returncode != 0:
                        row["note"] = (done.stderr.strip().splitlines() or ["failed"])[-1][:80]
                    else:
                        row.update(json.loads(done.stdout.strip().splitlines()[-1]))
                    rows.append(row)
                    print(f"# {moves} moves, {cranes} cranes, {solver}: done", flush=True)
    frame = pd.DataFrame(rows)
    if args.out:
        atomic_write(args.out, frame.to_csv(index=False))
    if "cost" in frame:
        frame["first_level"] = [
            f"{c[0]:,.0f}" if isinstance(c, list) else "" for c in frame["cost"]
        ]
        frame["truck_waiting"] = [
            f"{c[1]:,.0f}" if isinstance(c, list) and len(c) > 1 else "" for c in frame["cost"]
        ]
        frame["gap"] = [
            "" if g is None or (isinstance(g, float) and math.isnan(g))
            else ("unbounded" if math.isinf(g) else f"{100 * g:.1f} %")
            for g in frame.get("gap", [])
        ]  # fmt: skip
    columns = [c for c in ("moves", "cranes", "solver", "time_limit_s", "wall_s", "rss_mib",
                           "first_level", "truck_waiting", "late_moves", "truck_wait_mean_s",
                           "gap", "note") if c in frame.columns]  # fmt: skip
    print(
        f"# {len(frame)} runs, {time.perf_counter() - started:.0f} s; {platform.machine()}, "
        f"{os.cpu_count()} cores, python {platform.python_version()}, numpy {np.__version__}; "
        f"driver peak RSS {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f} MiB\n"
    )
    print(markdown_table(frame[columns], digits=1))


if __name__ == "__main__":
    main()
