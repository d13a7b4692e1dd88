"""The planner's path at the sizes terminals have (issue [12]): a TOS export of a
generated day imported (`yardopt import`), planned, and written as a workbook and as
the HTML report, each step timed with its peak memory.

The export is written from the generated day in the shipped example's format
(instances/tos/: semicolons, kg, day.month.year date-times, its place codes) and read
back through instances/tos/mapping.yaml, so the figures are those of a real import.

Usage: python benchmarks/planner.py [--sizes 2000,5000] [--solver nearest]
       [--time-limit 60]
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import platform
import resource
import tempfile
import time
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

import yardopt
from yardopt.generate import day
from yardopt.io.excel import write_workbook
from yardopt.io.instance_file import instance_to_dict
from yardopt.io.markdown import markdown_table
from yardopt.io.tos import import_instance
from yardopt.report import write_report

ROOT = Path(__file__).resolve().parents[1]
MAPPING = ROOT / "instances" / "tos" / "mapping.yaml"
#: moves -> (trains, wagons, gate trucks, cranes, hours), as benchmarks/day.py
DAYS = {800: (8, 20, 250, 3, 24.0), 2000: (16, 25, 640, 4, 24.0), 5000: (40, 25, 1600, 6, 48.0)}
START = dt.datetime(2026, 5, 4, 6, 0)


def _code(place: Any) -> str:
    if place.kind == "block":
        return f"{place.ref}-{place.bay:02d}-{place.row:02d}-{place.tier}"
    if place.kind == "flatcar":
        return f"{place.ref}-{place.slot}"
    return f"LANE-{place.ref}-{place.x:g}"


def _clock(seconds: float | None) -> str:
    if seconds is None:
        return ""
    return (START + dt.timedelta(seconds=seconds)).strftime("%d.%m.%Y %H:%M:%S")


def write_export(instance: yardopt.Instance, folder: Path) -> tuple[Path, Path]:
    """The day as a TOS export and a terminal file (its layout, trains on the clock)."""
    export = folder / "export.csv"
    with export.open("w", newline="") as handle:
        writer = csv.writer(handle, delimiter=";")
        writer.writerow(["WORK_ORDER", "CNTR_NO", "ISO_TYPE", "LENGTH_FT", "GROSS_KG", "FROM_POS",
                         "TO_POS", "TRUCK_PLATE", "TRUCK_ETA", "TRAIN_NO", "CUTOFF", "CUSTOMER",
                         "HAZMAT_CLASS", "CUSTOMS_HOLD"])  # fmt: skip
        for i, m in enumerate(instance.moves):
            writer.writerow([m.id, m.container, "45G1", m.size_ft, round(m.weight * 1000),
                             _code(m.origin), _code(m.destination), m.truck or "",
                             _clock(m.release), instance.train_of(i) or "", _clock(m.due),
                             "DB Cargo", "", "N"])  # fmt: skip
    data = instance_to_dict(instance)
    data.pop("moves")
    data["start"] = START.isoformat()
    data["timezone"] = "Europe/Berlin"
    for train in data["terminal"].get("trains", []):  # instance files: ISO 8601
        for key in ("arrival", "departure"):
            train[key] = (START + dt.timedelta(seconds=train[key])).isoformat()
    terminal = folder / "terminal.yaml"
    terminal.write_text(yaml.safe_dump(data, sort_keys=False))
    return export, terminal


def _rss() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def run(moves: int, solver: str, time_limit: float) -> list[dict[str, object]]:
    trains, wagons, trucks, cranes, hours = DAYS[moves]
    generated = day(trains, wagons, trucks, cranes, hours, seed=0)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        export, terminal = write_export(generated, folder)
        steps: list[tuple[str, Any]] = []
        began = time.perf_counter()
        instance = import_instance(export, MAPPING, terminal)
        steps.append(("import (export -> instance)", time.perf_counter() - began))
        assert instance.n_moves == generated.n_moves
        began = time.perf_counter()
        result = yardopt.solve(instance, solver, time_limit=time_limit, seed=0)
        steps.append((f"solve ({solver}, validated)", time.perf_counter() - began))
        began = time.perf_counter()
        write_workbook(folder / "plan.xlsx", result, instance)
        steps.append(("workbook (.xlsx)", time.perf_counter() - began))
        began = time.perf_counter()
        write_report(str(folder / "plan.html"), instance, result)
        steps.append(("report (HTML, figures)", time.perf_counter() - began))
        sizes = {"workbook (.xlsx)": folder / "plan.xlsx", "report (HTML, figures)": folder /
                 "plan.html"}  # fmt: skip
        for step, seconds in steps:
            path = sizes.get(step)
            rows.append({
                "day": f"{instance.n_moves} moves, {len(instance.cranes)} cranes",
                "step": step,
                "time_s": round(seconds, 2),
                "file_MB": round(path.stat().st_size / 1e6, 2) if path else "",
                "peak_rss_MiB": round(_rss()),
            })  # fmt: skip
        late = result.kpis["late_trains"]
        rows[1]["step"] += f": {late} late trains"
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="2000,5000")
    parser.add_argument("--solver", default="nearest")
    parser.add_argument("--time-limit", type=float, default=60.0)
    args = parser.parse_args()
    rows = []
    for size in (int(s) for s in args.sizes.split(",")):
        rows += run(size, args.solver, args.time_limit)
    print(f"machine: {platform.machine()}, Python {platform.python_version()}, "
          f"yardopt {yardopt.__version__}")  # fmt: skip
    print(markdown_table(pd.DataFrame(rows)))


if __name__ == "__main__":
    main()
