"""``yardopt simulate``: drawn days (trucks and trains off their times, no-shows, crane
breakdowns) run under dispatch policies, and what each realises compared."""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yardopt
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    count,
    note,
    plotting,
    positive_float,
    save_png,
    seed,
    write_csv,
)
from yardopt.day.simulation import POLICIES, summary, trains_table


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "simulate",
                    "run drawn days under dispatch policies and compare what they realise", run,
                    reads=("instance",), writes=("out", "trains_out", "plot"))  # fmt: skip
    p.add_argument("instance", help="the day's instance file (.yaml or .json)")
    p.add_argument("--policy", default="static,replan,fcfs,nearest",
                   help="comma list of static, replan, fcfs, nearest")  # fmt: skip
    p.add_argument(
        "--deviation",
        default="truck=N(0,600),train=N(0,900)",
        help="what differs from the plan: truck=N(mean,sd), train=N(mean,sd), noshow=SHARE, "
        "breakdown=PER_CRANE_DAY@REPAIR_S, delay=SHARE@EXTRA_S, truck_notice=S, train_notice=S",
    )
    p.add_argument(
        "--seed", type=seed, default=0, help="first run's seed (runs: seed, seed+1, ...)"
    )
    p.add_argument("--runs", type=count, default=30,
                   help="drawn days per policy (800 moves: minutes a run)")  # fmt: skip
    p.add_argument("--plan-time", type=positive_float, default=30.0,
                   help="seconds for the morning plan (fleet)")  # fmt: skip
    p.add_argument("--replan-time", type=positive_float, default=0.5,
                   help="seconds per re-plan (policy replan)")  # fmt: skip
    p.add_argument("--every", type=float, default=300.0,
                   help="the planner's cycle (s): news is planned in at its next tick")  # fmt: skip
    p.add_argument("--stability", type=float, default=300.0, help="as in yardopt replan")
    p.add_argument("--slack", type=float, default=900.0,
                   help="the replan policy's time in hand before due times (s)")  # fmt: skip
    p.add_argument("--out", default="runs.csv", help="the runs table (CSV)")
    p.add_argument("--trains-out", help="also write every train's lateness per run (CSV)")
    p.add_argument("--plot", help="write a PNG comparing the policies across runs")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")


def _policies(text: str) -> list[str]:
    policies = [p.strip() for p in text.split(",") if p.strip()]
    unknown = [p for p in policies if p not in POLICIES]
    if unknown or not policies:
        raise BadInput(f"--policy: unknown {unknown[0] if unknown else '(none)'!r} "
                       f"(one or more of {', '.join(POLICIES)})")  # fmt: skip
    return policies


def _throttled(every: float) -> Callable[[str], None]:
    """A progress line on stderr at most every ``every`` seconds (a run's end always)."""
    last = [-math.inf]

    def say(text: str) -> None:
        now = time.perf_counter()
        if text.startswith("run ") or now - last[0] >= every:
            last[0] = now
            print(text, file=sys.stderr)

    return say


def run(args: argparse.Namespace) -> int:
    instance = yardopt.read_instance(args.instance)
    policies = _policies(args.policy)
    deviations = yardopt.parse_deviations(args.deviation)
    kept: list[Any] = []
    runs = yardopt.simulate_runs(
        instance,
        policies,
        deviations,
        runs=args.runs,
        seed=args.seed,
        plan_time=args.plan_time,
        replan_time=args.replan_time,
        every=args.every,
        stability=args.stability,
        slack=args.slack,
        progress=None if args.quiet else _throttled(5.0),
        keep=kept,
    )
    write_csv(args.out, runs)
    if args.trains_out:
        write_csv(args.trains_out, trains_table(kept))
        note(args, f"per-train lateness written to {args.trains_out}")
    table = summary(runs)
    if args.json:
        print(table.to_json(orient="records", indent=1))
    else:
        print(f"{instance.name}: {args.runs} drawn days ({deviations}) per policy")
        print(table.set_index("policy").T.to_string(float_format=lambda v: f"{v:,.2f}"))
    note(args, f"runs written to {args.out}")
    if args.plot:
        save_png(plotting().plot_runs(runs), Path(args.plot))
        note(args, f"figure written to {args.plot}")
    return 0
