"""Benchmarks for the swing-limited motion model (issue [2]).

Prints three tables:

1. every profile family's duration and its simulated (non-linear) peak and
   residual swing, for d = 5, 30, 300 m at cable lengths 5, 15, 30 m;
2. the time and peak memory to build the full empty-move matrix of a
   2,000-move instance, per travel-time model;
3. the KPIs of the shipped instances under each motion model (same move
   order), which is how the default family was chosen.

Usage: python benchmarks/motion.py [--swing-limit DEG] [--moves N]
"""

from __future__ import annotations

import argparse
import dataclasses
import platform
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd

import yardopt
from yardopt.generate import mixed
from yardopt.io.markdown import markdown_table
from yardopt.motion import KinematicModel, empty_matrix
from yardopt.motion.compare import compare_profiles
from yardopt.motion.profiles import FAMILIES
from yardopt.motion.swing import SwingLimitedModel

ROOT = Path(__file__).resolve().parent.parent


def family_table(swing_limit: float, residual_limit: float) -> pd.DataFrame:
    rows = []
    for cable in (5.0, 15.0, 30.0):
        for distance in (5.0, 30.0, 300.0):
            table, _, _ = compare_profiles(distance, 1.67, 0.3, cable, swing_limit, residual_limit)
            for family, row in table.iterrows():
                rows.append(
                    {
                        "cable_m": cable,
                        "distance_m": distance,
                        "family": family,
                        "duration_s": round(row.duration, 2),
                        "overhead_s": round(row.overhead, 2),
                        "peak_deg": round(row.peak_swing, 3),
                        "residual_deg": round(row.residual_swing, 3),
                        "promises": row.promises,
                        "kept": row.ok,
                    }
                )
    return pd.DataFrame(rows)


def matrix_table(n_moves: int) -> pd.DataFrame:
    instance = mixed(n_moves, seed=3)
    crane = instance.cranes[0]
    origins = np.vstack([instance.crane_starts, instance.drops])
    rows = []
    models = [("kinematic", KinematicModel())] + [(f, SwingLimitedModel(f)) for f in FAMILIES]
    for name, model in models:
        started = time.perf_counter()
        model.duration(crane, origins[:2], instance.picks[:2], loaded=False)  # build tables
        model.duration(crane, origins[:2], instance.picks[:2], loaded=True)
        tables = time.perf_counter() - started
        best = np.inf
        for _ in range(3):
            tracemalloc.start()
            started = time.perf_counter()
            matrix = empty_matrix(model, crane, origins, instance.picks)
            best = min(best, time.perf_counter() - started)
            peak = tracemalloc.get_traced_memory()[1] / 2**20
            tracemalloc.stop()
        rows.append(
            {
                "model": name,
                "pairs": matrix.size,
                "tables_s": round(tables, 3),
                "matrix_s": round(best, 3),
                "peak_MiB": round(peak),
            }
        )
    return pd.DataFrame(rows)


def kpi_table() -> pd.DataFrame:
    rows = []
    for path in sorted((ROOT / "instances").glob("*.yaml")):
        base = yardopt.read_instance(path)
        for solver in ("fcfs", "nearest"):
            order = yardopt.solve(base, solver).routes
            for motion in ("kinematic", *FAMILIES[1:]):
                cranes = tuple(dataclasses.replace(c, motion=motion) for c in base.cranes)
                inst = dataclasses.replace(base, cranes=cranes)
                k = yardopt.timing.evaluate(inst, [[n - 1 for n in r] for r in order]).kpis
                rows.append(
                    {
                        "instance": base.name,
                        "order": solver,
                        "motion": motion,
                        "makespan_s": round(k["makespan"], 1),
                        "empty_travel_s": round(k["empty_travel"], 1),
                        "loaded_travel_s": round(k["loaded_travel"], 1),
                    }
                )
    frame = pd.DataFrame(rows)
    plain = frame[frame.motion == "kinematic"].set_index(["instance", "order"])["makespan_s"]
    frame["vs_kinematic"] = [
        f"{100 * (r.makespan_s / plain[(r.instance, r.order)] - 1):+.2f} %"
        for r in frame.itertuples()
    ]
    return frame


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--swing-limit", type=float, default=0.5)
    parser.add_argument("--residual-limit", type=float, default=0.5)
    parser.add_argument("--moves", type=int, default=2000)
    args = parser.parse_args()
    print(
        f"# machine: {platform.machine()}, {platform.processor() or 'cpu'}, "
        f"python {platform.python_version()}, numpy {np.__version__}\n"
    )
    print(
        f"## Profile families, trolley 1.67 m/s, 0.3 m/s^2, swing limit {args.swing_limit} "
        f"deg, residual limit {args.residual_limit} deg (simulated non-linearly)\n"
    )
    print(markdown_table(family_table(args.swing_limit, args.residual_limit)))
    print(f"\n## Empty-move matrix, {args.moves} moves\n")
    print(markdown_table(matrix_table(args.moves)))
    print("\n## Shipped instances, same move order under each motion model\n")
    print(markdown_table(kpi_table()))


if __name__ == "__main__":
    main()
