"""The same plans before and after a change that should not change them: every shipped
instance (and a generated day, a GCSPET file, a TSPLIB file, a re-plan and a simulated
day) solved by every solver that takes it, on an iteration budget (no time limit, so a
run does not depend on the machine's speed), each plan reduced to a fingerprint.

Run it before a refactoring and after, with ``--out`` each time, and compare the two
files (``--against before.csv`` prints the rows that differ and exits 1 if any does).

Usage: python benchmarks/fingerprints.py [--out fingerprints.csv] [--against before.csv]
       [--quick]
"""

from __future__ import annotations

import argparse
import hashlib
import sys
import time
from pathlib import Path

import pandas as pd

import yardopt
from yardopt.io.atomic import atomic_write
from yardopt.io.markdown import markdown_table

ROOT = Path(__file__).resolve().parents[1]
#: Iterations per stochastic solver: enough to move a search away from its start.
BUDGET = {"fleet": 2000, "aco": 30, "ortools": 200}
#: Options that make a solver's run reproducible (one CP-SAT worker, a fixed hint).
OPTIONS = {"exact": {"workers": 1, "hint_seconds": 0.2}}
#: Solvers run on each instance (those that decline it are listed with their reason).
SOLVERS = ("nearest", "fcfs", "fleet", "aco", "ortools", "held_karp", "exact")


def _fingerprint(result: yardopt.Result) -> str:
    text = repr((result.routes, result.order))
    if result.schedule is not None:
        columns = [c for c in ("move", "crane", "start", "pick", "end") if c in result.schedule]
        text += result.schedule[columns].round(6).to_csv(index=False)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _instances(quick: bool) -> dict[str, object]:
    from yardopt.generate import day, gcspet

    found: dict[str, object] = {}
    for path in sorted((ROOT / "instances").glob("*.yaml")):
        if quick and path.stem.startswith("day_800"):
            continue
        found[path.stem] = yardopt.read_instance(path)
    found["day_small"] = yardopt.read_instance(ROOT / "tests/data/day_small.yaml")
    found["generated_day"] = day(2, 6, 30, 2, 8.0, seed=4)
    found["gcspet_8_2"] = gcspet(8, 2, 0.4, seed=3)
    found["tiny_atsp"] = yardopt.read_source(ROOT / "tests/data/tsplib/tiny.atsp")
    found["gcspet_example"] = yardopt.read_source(ROOT / "tests/data/gcspet/example.dat")
    return found


def _budget(solver: str, moves: int) -> dict[str, object]:
    if solver in ("exact", "held_karp"):
        return {"time_limit": None if moves <= 12 else 20.0}
    # OR-Tools keeps a clock of its own (10 s without a limit): a limit far beyond what
    # the iterations take keeps the run bound by iterations, not by the machine's speed
    limit = 600.0 if solver == "ortools" else None
    return {"time_limit": limit, "max_iterations": BUDGET.get(solver)}


def rows(quick: bool) -> list[dict[str, object]]:
    out: list[dict[str, object]] = []
    for name, thing in _instances(quick).items():
        source = yardopt.read_source(thing) if isinstance(thing, str) else thing
        for solver in SOLVERS:
            started = time.perf_counter()
            try:
                moves = int(getattr(source, "n_moves", 0) or 0)
                if solver == "exact" and moves > 12:
                    continue  # a time-limited CP-SAT run depends on the machine
                result = yardopt.solve(
                    source, solver, seed=0, options=OPTIONS.get(solver), **_budget(solver, moves)
                )
            except yardopt.UnsupportedProblem as err:
                out.append({"instance": name, "solver": solver, "cost": "", "plan": str(err)})
                continue
            out.append(
                {
                    "instance": name,
                    "solver": solver,
                    "cost": str(tuple(round(float(v), 6) for v in result.cost)),
                    "plan": _fingerprint(result),
                    "seconds": round(time.perf_counter() - started, 2),
                }
            )
            print(f"{name:>16} {solver:>10} {out[-1]['plan']}", file=sys.stderr)
    out += _day_rows()
    return out


def _day_rows() -> list[dict[str, object]]:
    """A re-plan after a crane breakdown and a simulated day, on iteration budgets."""
    inst = yardopt.read_instance(ROOT / "instances/mixed_150.yaml")
    two = yardopt.generate.with_cranes(inst, 2)
    morning = yardopt.solve(two, "fleet", max_iterations=500, seed=1)
    now = float(morning.schedule["pick"].median())
    events = [yardopt.Event(now, "crane_down", crane=two.cranes[0].id, until=now + 900)]
    out = []
    for solver in ("fleet", "nearest", "static"):
        again = yardopt.replan(
            two, morning, events, now, solver=solver, time_limit=None, max_iterations=300, seed=2
        )
        out.append(
            {
                "instance": "mixed_150 x2 replan",
                "solver": solver,
                "cost": str({k: round(float(v), 6) for k, v in sorted(again.kpis.items())}),
                "plan": _fingerprint(again),
            }
        )
    runs = yardopt.simulate_runs(
        two,
        policies=("static", "replan", "nearest"),
        deviations=yardopt.parse_deviations("truck=N(0,300),breakdown=0.5@900"),
        runs=1,
        seed=3,
        iterations=(300, 100),
    )
    for _, row in runs.iterrows():
        kept = {k: v for k, v in row.items() if "latency" not in str(k) and "seconds" not in str(k)}
        out.append(
            {
                "instance": "mixed_150 x2 simulate",
                "solver": str(row["policy"]),
                "cost": str(sorted((str(k), str(v)) for k, v in kept.items())),
                "plan": hashlib.sha256(str(kept).encode()).hexdigest()[:16],
            }
        )
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path)
    parser.add_argument("--against", type=Path, help="a file of an earlier run to compare")
    parser.add_argument("--quick", action="store_true", help="leave out the 804-move day")
    args = parser.parse_args()
    table = pd.DataFrame(rows(args.quick))
    print(markdown_table(table.drop(columns=["seconds"], errors="ignore")))
    if args.out:
        atomic_write(args.out, table.to_csv(index=False))
    if args.against:
        before = pd.read_csv(args.against, keep_default_na=False, dtype=str)
        now = table.astype(str)
        # rows of one side only (a --quick run against a full one) are not compared
        joined = before.merge(now, on=["instance", "solver"], suffixes=("_before", ""))
        differ = joined[
            (joined["plan_before"] != joined["plan"]) | (joined["cost_before"] != joined["cost"])
        ]
        if len(differ):
            print(markdown_table(differ[["instance", "solver", "cost_before", "cost", "plan"]]))
            return 1
        print(f"all {len(joined)} rows as before")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
