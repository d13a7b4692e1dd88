"""``yardopt simulate``: drawn days (trucks and trains off their times, no-shows, crane
breakdowns) run under dispatch policies, and what each realises compared.

Every option and output is checked before the first run, and a line on stderr says
what the runs will cost. Each run goes to ``--out`` as it ends, so the same command
resumes a sweep that was stopped; Ctrl-C stops it at once (the run under way is
dropped), shows the finished runs and exits 130. ``--workers N`` runs the days on N
processes of this machine, ``--cluster ADDRESS`` on a Dask cluster, as ``yardopt
bench`` does: a task a drawn day.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import yardopt
from yardopt.commands.bench import add_where_options, cluster_of
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    count,
    nonnegative_float,
    note,
    plotting,
    png_file,
    positive_float,
    save_png,
    say,
    seed,
    write_csv,
)
from yardopt.day.simulation import (
    POLICIES,
    DayRun,
    Deviations,
    Runs,
    check_options,
    replans_ahead,
    run_days,
    summary,
    trains_of,
)
from yardopt.errors import ModelError
from yardopt.model import Instance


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
    p.add_argument("--every", type=nonnegative_float, default=300.0,
                   help="the planner's cycle (s): news is planned in at its next tick; "
                   "shorter than the notices")  # fmt: skip
    p.add_argument("--stability", type=nonnegative_float, default=300.0,
                   help="as in yardopt replan")  # fmt: skip
    p.add_argument("--slack", type=nonnegative_float, default=900.0,
                   help="the replan policy's time in hand before due times (s)")  # fmt: skip
    p.add_argument("--out", default="runs.csv",
                   help="the runs table (CSV), a line a run as it ends; resumed if it "
                   "exists")  # fmt: skip
    add_where_options(p)
    p.add_argument("--trains-out", help="also write every train's lateness per run (CSV)")
    p.add_argument("--plot", type=png_file, help="write a PNG comparing the policies across runs")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")


def _policies(text: str) -> list[str]:
    policies = [p.strip() for p in text.split(",") if p.strip()]
    unknown = [p for p in policies if p not in POLICIES]
    if unknown or not policies:
        raise BadInput(f"--policy: unknown {unknown[0] if unknown else '(none)'!r} "
                       f"(one or more of {', '.join(POLICIES)})")  # fmt: skip
    twice = [p for i, p in enumerate(policies) if p in policies[:i]]
    if twice:
        raise BadInput(f"--policy: {twice[0]!r} named twice")
    return policies


def _outputs(args: argparse.Namespace) -> None:
    """Every output writable before the first run: the right suffix, not a folder, no
    two the same file, and a folder it can go in (made here if missing)."""
    named = [("--out", args.out, ".csv"), ("--trains-out", args.trains_out, ".csv"),
             ("--plot", args.plot, ".png")]  # fmt: skip
    seen: dict[Path, str] = {}
    for flag, value, suffix in named:
        if not value:
            continue
        path = Path(value)
        if path.suffix.lower() != suffix:
            raise BadInput(f"{flag}: writes a {suffix} file, got {value!r}")
        if path.exists() and not path.is_file():
            raise BadInput(f"{flag}: {path} is not a file (a folder?)")
        if path.resolve() in seen:
            raise BadInput(f"{flag}: {path} is already written by {seen[path.resolve()]}")
        seen[path.resolve()] = flag
    for flag, value, _ in named:
        if not value:
            continue
        folder = Path(value).parent
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise BadInput(f"{flag}: cannot make the folder {folder}: {err.strerror}") from None
        if not os.access(folder, os.W_OK | os.X_OK):
            raise BadInput(f"{flag}: the folder {folder} cannot be written")


def _throttled(every: float) -> Callable[[str], None]:
    """A progress line on stderr at most every ``every`` seconds."""
    last = [-math.inf]

    def tell(text: str) -> None:
        now = time.perf_counter()
        if now - last[0] >= every:
            last[0] = now
            say(text, file=sys.stderr)

    return tell


def _duration(seconds: float) -> str:
    if seconds < 10:
        return f"{seconds:.1f} s"
    if seconds < 120:
        return f"{seconds:,.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:,.0f} min"
    if seconds < 172_800:
        return f"{seconds / 3600:,.1f} h"
    return f"{seconds / 86_400:,.1f} days"


def _cost_line(
    args: argparse.Namespace, instance: Instance, deviations: Deviations, policies: list[str]
) -> Callable[[Sequence[tuple[str, int]]], None]:
    """Before the first run, what the runs left will cost at their time limits: a
    morning plan a day for static and replan, a re-plan's limit for each of the
    replan policy's re-plans (the dispatch rules' re-plans take well under theirs)."""

    def tell(todo: Sequence[tuple[str, int]]) -> None:
        if args.quiet:
            return
        replans = replans_ahead(instance, deviations, args.seed, args.every)
        mornings = len({s for p, s in todo if p in ("static", "replan")})
        limits = mornings * args.plan_time
        limits += sum(p == "replan" for p, _ in todo) * replans * args.replan_time
        asked = args.runs * len(policies)
        resumed = f", {asked - len(todo):,} of them done in {args.out}" if len(todo) < asked else ""
        cluster, days = cluster_of(args), len({s for _, s in todo})
        where = (f" on the Dask cluster at {cluster}, a task a day" if cluster and todo else
                 f" on {args.workers} worker processes, a task a day"
                 if args.workers > 1 and days > 1 else "")  # fmt: skip
        say(f"simulate: {len(todo):,} runs to do ({args.runs:,} days x {len(policies)} "
              f"policies{resumed}), about {replans:,} re-plans a day; the time limits alone "
              f"(morning plan {args.plan_time:g} s, re-plan {args.replan_time:g} s) come to "
              f"~{_duration(limits)}{where}", file=sys.stderr)  # fmt: skip

    return tell


def _run_line(args: argparse.Namespace) -> Callable[[DayRun, int, int], None]:
    """After each run: what it realised, the time so far and about how much is left."""
    started = time.perf_counter()

    def tell(run: DayRun, done: int, todo: int) -> None:
        if args.quiet:
            return
        elapsed = time.perf_counter() - started
        left = elapsed / done * (todo - done)
        say(f"run {done}/{todo} {run.policy} seed {run.seed}: truck wait mean "
              f"{run.kpis['truck_wait_mean']:,.1f} s, lateness {run.kpis['lateness']:,.0f} s; "
              f"{_duration(elapsed)} so far, about {_duration(left)} left",
              file=sys.stderr)  # fmt: skip

    return tell


def run(args: argparse.Namespace) -> int:
    policies = _policies(args.policy)
    try:  # before anything is read or run, each named by its option
        deviations = yardopt.parse_deviations(args.deviation)
        check_options(deviations, every=args.every, stability=args.stability, slack=args.slack,
                      plan_time=args.plan_time, replan_time=args.replan_time)  # fmt: skip
    except ModelError as err:
        raise BadInput(f"--{err.field.replace('_', '-')}: {err.problem}") from None
    instance = yardopt.read_instance(args.instance)
    _outputs(args)
    done = run_days(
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
        out=args.out,
        progress=None if args.quiet else _throttled(5.0),
        on_start=_cost_line(args, instance, deviations, policies),
        on_run=_run_line(args),
        workers=args.workers,
        cluster=cluster_of(args),
    )
    _report(args, instance, deviations, done)
    if done.interrupted:
        say(f"yardopt: interrupted: {len(done.table)} of {done.asked} runs done, kept in "
              f"{args.out}; the same command runs the rest", file=sys.stderr)  # fmt: skip
        return 130
    return 0


def _report(
    args: argparse.Namespace, instance: Instance, deviations: Deviations, done: Runs
) -> None:
    """The summary of the finished runs on stdout, and the per-train table and figure."""
    runs = done.table
    if done.other:
        note(args, f"{args.out}: {done.other} runs of other options kept there, not shown")
    note(args, f"runs written to {args.out}")
    if args.trains_out:
        write_csv(args.trains_out, trains_of(runs))
        note(args, f"per-train lateness written to {args.trains_out}")
    if runs.empty:
        note(args, "no run finished: nothing to compare")
        return
    table = summary(runs)
    if args.json:
        say(table.to_json(orient="records", indent=1))
    else:
        days = runs["seed"].nunique()
        shown = f"{days} drawn days" if days == args.runs else f"{days} of {args.runs} drawn days"
        say(f"{instance.name}: {shown} ({deviations}) per policy")
        say(table.set_index("policy").T.to_string(float_format=lambda v: f"{v:,.2f}"))
    if args.plot:
        save_png(plotting().plot_runs(runs), Path(args.plot))
        note(args, f"figure written to {args.plot}")
