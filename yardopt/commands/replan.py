"""``yardopt replan``: the rest of the day planned again after events (a crane down, a
cancelled or new move, a late train), keeping what is under way (docs/replanning.md)."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import yardopt
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    add_replan_options,
    add_solve_options,
    check_out,
    check_seconds,
    kpi_table,
    note,
    progress,
    say,
    write_plan,
)
from yardopt.errors import ModelError
from yardopt.model import MAX_TIME, Instance, clock
from yardopt.objectives import parse_objective
from yardopt.sources import YardSource


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "replan",
                    "plan the rest of the day again after events, keeping what is under way",
                    run, reads=("instance", "plan", "events"), writes=("out",))  # fmt: skip
    p.add_argument("instance", help="the day's instance file (.yaml or .json)")
    p.add_argument("--plan", required=True, help="the plan being worked (yardopt solve --out CSV)")
    p.add_argument("--events", help="what has changed: events CSV or JSON (docs/replanning.md)")
    p.add_argument("--now", required=True,
                   help="time of the re-plan: seconds, HH:MM (a clock time when the instance "
                   "has a start, else from 0) or a date-time")  # fmt: skip
    p.add_argument("--out", required=True, help="write the whole day's new schedule (.csv/.json)")
    add_solve_options(p, solver="fleet", time_limit=1.0)
    add_replan_options(p)
    p.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args: argparse.Namespace) -> int:
    check_out(args.out, YardSource.plan_suffixes)
    _check_options(args)
    source = YardSource(yardopt.read_instance(args.instance))
    result = _replanned(args, source.instance)
    write_plan(source, result, Path(args.out))
    if args.json:
        payload = result.to_dict()
        payload.pop("schedule", None)
        say(json.dumps(payload, indent=1, default=str))
    else:
        say(f"{source.name}: {result.message}")
        say(f"solver {result.solver}: {result.status} in {result.runtime:.2f} s (the whole call)")
        for line in result.late_trains():
            say(line)
        say(kpi_table({"whole day": result}))
    note(args, f"schedule written to {args.out}")
    return 0


def _check_options(args: argparse.Namespace) -> None:
    """Every option refused before any work: argparse has checked the numbers' types
    and signs; here the seconds no plan can hold (beyond
    :data:`~yardopt.model.MAX_TIME`), the solver's name and the objective's text."""
    installed = yardopt.available_solvers()
    if args.solver != "auto" and args.solver not in installed:
        raise BadInput(
            f"--solver: unknown solver {args.solver[:60]!r} (installed: "
            f"{', '.join(sorted(installed))})"
        )
    if args.objective is not None:
        try:
            parse_objective(args.objective)
        except ModelError as err:
            raise BadInput(f"--objective: {err.problem}") from None
    check_seconds(args, ("stability", "horizon", "slack"))


def _now(text: str, instance: Instance) -> float:
    """``--now`` as seconds of the day's clock; errors name ``--now``."""
    try:
        now = clock.seconds(text, "--now", instance.start)
    except ModelError as err:
        raise BadInput(f"--now: {err.problem}") from None
    except (ValueError, OverflowError):
        raise BadInput(f"--now: not a time: {text[:60]!r}") from None
    if not (math.isfinite(now) and now >= 0):
        raise BadInput(f"--now: must be at or after the instance's start, got {text[:60]!r}")
    if now > MAX_TIME:
        raise BadInput(f"--now: {now:g} s is more than {MAX_TIME:,.0f} s (about 30 years)")
    return now


def _replanned(args: argparse.Namespace, instance: Instance) -> yardopt.Result:
    """The whole day's new plan; an error of the plan or the events names its file."""
    now = _now(args.now, instance)
    plan = yardopt.read_plan(args.plan)
    events = yardopt.read_events(args.events, instance.start) if args.events else []
    try:
        with progress(args) as callbacks:
            return yardopt.replan(
                instance,
                plan,
                events,
                now,
                solver=args.solver,
                time_limit=args.time_limit,
                max_iterations=args.iterations,
                seed=args.seed,
                objective=args.objective,
                stability=args.stability,
                horizon=args.horizon,
                slack=args.slack,
                callbacks=callbacks,
                started=args.started,
            )
    except ModelError as err:  # the plan or the events do not fit the day: say which file
        if err.source:
            raise
        named = {"events": args.events, "plan": args.plan}.get(err.field)
        raise ModelError(err.field, err.problem, named or args.plan) from None
