"""Re-planning during the day (issue [11]): how fast a re-plan is, how good, and what
re-planning realises over a day compared with the morning plan kept as it stands and
with the dispatch rules terminals use today.

Two parts:

``latency``
    On generated days, at a time ``now`` chosen so that a given number of moves is
    still open, the day changes (trucks late or early, a train late, a crane down for
    half an hour, moves cancelled: drawn per case, all about the future) and
    ``yardopt.replan`` plans the rest with ``fleet`` within its time limit (1 s for 500
    open moves, 3 s for 2,000: the whole call, merge and validation included). Each
    re-plan is compared, component by component, with a plan of the same rest made from
    scratch (``fleet``, no warm start) in ``--scratch-time`` seconds.
``simulate``
    Days of 800 and 2,000 moves drawn ``--runs`` times under ``--deviation`` and run
    under each policy (``yardopt.day.simulation``): the realised late trains and lateness,
    truck waiting (mean, p95), empty travel and crane utilisation, mean and spread over
    the runs, and the re-plan latency (median, p95, max). Every realised day passes the
    validator.

Usage: python benchmarks/replan.py [--parts latency,simulate] [--sizes 800,2000]
       [--runs 30] [--workers 2] [--every 300] [--out replan_runs.csv]
"""

from __future__ import annotations

import argparse
import math
import platform
import resource
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

import numpy as np
import pandas as pd

import yardopt
from yardopt.day.events import Event, apply_events
from yardopt.day.replanning import Plan, replan, residual
from yardopt.day.simulation import POLICIES, simulate_runs, summary
from yardopt.generate import day
from yardopt.io.atomic import atomic_write
from yardopt.io.markdown import markdown_table

#: moves -> (trains, wagons, gate trucks, cranes, hours), as benchmarks/day.py
DAYS = {800: (8, 20, 250, 3, 24.0), 2000: (16, 25, 640, 4, 24.0)}
#: (day, open moves, time limit s): the issue's latency goals
LATENCY_CASES = ((2000, 500, 1.0), (2000, 2000, 3.0), (800, 500, 1.0))
DEVIATION = "truck=N(0,600),train=N(0,900),noshow=0.02,breakdown=0.5@1800,delay=0.05@120"


def _day(moves: int) -> yardopt.Instance:
    trains, wagons, trucks, cranes, hours = DAYS[moves]
    return day(trains, wagons, trucks, cranes, hours, seed=0)


def _changes(
    instance: yardopt.Instance, plans: list[Plan], now: float, seed: int, breakdown: bool
) -> list[Event]:
    """What the planner learns at ``now`` about the rest of the day, never about a move
    already picked: five trucks' real times (N(0, 600) s off their appointments) and a
    cancelled delivery (a planner's five-minute cycle), and with ``breakdown`` also a
    crane down for 30 min and a train 15 min late."""
    rng = np.random.default_rng(seed)
    # about moves none of the plans has picked yet
    picked = set().union(
        *(set(p.schedule.loc[p.schedule["pick"] < now + 60, "move"]) for p in plans)
    )
    rows = plans[0].schedule[~plans[0].schedule["move"].isin(picked)]
    events: list[Event] = []
    trucks = rows[(rows["truck"].fillna("") != "") & (rows["train"].fillna("") == "")]
    trucks = trucks[trucks["release"] <= now + 3600]  # the next hour's
    for row in trucks.sample(n=min(6, len(trucks)), random_state=seed).itertuples():
        if len(events) == 5 and str(row.origin).startswith("lane"):
            events.append(Event(now, "cancel", move=str(row.move)))
        elif len(events) < 5:
            at = max(now + 60, float(row.release) + rng.normal(0, 600))
            events.append(Event(now, "truck_arrival", move=str(row.move), at=at))
    if not breakdown:
        return events
    later = [t for t in instance.terminal.trains if t.arrival > now + 600]
    if later:
        train = later[int(rng.integers(len(later)))]
        ahead = [t for t in instance.terminal.trains if t.track == train.track
                 and t.arrival > train.arrival]  # fmt: skip
        if not ahead or min(t.arrival for t in ahead) > train.departure + 900:
            events.append(Event(now, "train_departure", train=train.id, at=train.departure + 900))
            events.append(Event(now, "train_arrival", train=train.id, at=train.arrival + 900))
    crane = instance.cranes[int(rng.integers(len(instance.cranes)))]
    events.append(Event(now, "crane_down", crane=crane.id, until=now + 1800))
    return events


def latency(scratch_time: float, plan_time: float, cases: int) -> pd.DataFrame:
    rows = []
    for moves, open_moves, limit in LATENCY_CASES:
        instance = _day(moves)
        morning = yardopt.solve(instance, "fleet", time_limit=plan_time, seed=0)
        picks = np.sort(morning.schedule["pick"].to_numpy(float))
        now = max(60.0, float(picks[max(0, len(picks) - open_moves)]) - 1.0)
        for case in range(cases):
            at = now + 120.0 * case  # a few different moments near the same load
            breakdown = case % 2 == 1
            # a tool re-planning all day has refined the plan since the morning: here by
            # one re-plan of scratch_time seconds five minutes before, with no news
            refined = replan(instance, morning, [], max(0.0, at - 300.0),
                             time_limit=scratch_time, seed=case)  # fmt: skip
            worked = {"morning plan": Plan.of(morning), "refined at now - 300 s": Plan.of(refined)}
            events = _changes(instance, list(worked.values()), at, case, breakdown)
            for name, plan in worked.items():
                rows.append(_latency_case(instance, plan, name, events, at, limit, breakdown,
                                          scratch_time, case))  # fmt: skip
    return pd.DataFrame(rows)


def _latency_case(
    instance: yardopt.Instance,
    plan: Plan,
    worked: str,
    events: list[Event],
    at: float,
    limit: float,
    breakdown: bool,
    scratch_time: float,
    seed: int,
) -> dict[str, Any]:
    started = time.perf_counter()
    result = replan(instance, plan, events, at, time_limit=limit, seed=seed)
    wall = time.perf_counter() - started
    static = replan(instance, plan, events, at, solver="static", time_limit=None)
    rest = residual(apply_events(instance, events, at), plan)
    assert rest.instance is not None
    scratch = yardopt.solve(rest.instance, "fleet", time_limit=scratch_time, seed=seed,
                            objective=result.objective_name)  # fmt: skip
    row: dict[str, Any] = {
        "day": f"{instance.n_moves} moves, {len(instance.cranes)} cranes",
        "plan being worked": worked,
        "change": "breakdown" if breakdown else "trucks",
        "open": rest.instance.n_moves,
        "now_s": at,
        "limit_s": limit,
        "wall_s": wall,
        "reassigned": int(result.kpis["reassigned_moves"]) if result.kpis else 0,
        "work_orders": len(rest.work_orders),
    }
    pairs = zip(result.cost, scratch.cost, static.cost, strict=True)  # all in seconds
    for name, (mine, theirs, kept) in zip(result.cost.names, pairs, strict=True):
        row[f"{name}_s"] = mine
        row[f"{name}_scratch_s"] = theirs
        row[f"{name}_static_s"] = kept
        row[f"{name}_gap"] = (mine - theirs) / theirs if theirs > 1e-9 else (
            0.0 if mine <= 1e-9 else math.inf
        )  # fmt: skip
    print(f"latency {row['day']} ({worked}), {row['open']} open at {at:,.0f} s: {wall:.2f} s "
          f"(limit {limit:g}); " + ", ".join(
              f"{n} {row[f'{n}_s']:,.0f} vs {row[f'{n}_scratch_s']:,.0f}"
              for n in result.cost.names), flush=True)  # fmt: skip
    return row


def latency_table(table: pd.DataFrame) -> str:
    """One row a re-plan: latency, and per level the re-plan, the 30 s plan from scratch
    and the old order kept (static), with the re-plan's gap to the scratch plan."""
    levels = [c[: -len("_scratch_s")] for c in table.columns if c.endswith("_scratch_s")]
    out = []
    for row in table.to_dict("records"):
        line: dict[str, Any] = {
            "day": row["day"], "plan being worked": row["plan being worked"],
            "change": row["change"], "open moves": row["open"],
            "limit s": row["limit_s"], "wall s": f"{row['wall_s']:.2f}",
            "work orders moved": f"{row['reassigned']} of {row['work_orders']}",
        }  # fmt: skip
        for level in levels[:3]:
            gap = row[f"{level}_gap"]
            shown = "" if math.isnan(gap) else "inf" if math.isinf(gap) else f"{100 * gap:+.1f} %"
            line[f"{level} s: re-plan / scratch / static (gap)"] = (
                f"{row[f'{level}_s']:,.0f} / {row[f'{level}_scratch_s']:,.0f} / "
                f"{row[f'{level}_static_s']:,.0f} ({shown})"
            )
        out.append(line)
    return markdown_table(pd.DataFrame(out))


def _one(job: tuple[int, int, dict[str, Any]]) -> pd.DataFrame:
    moves, seed, args = job
    frame = simulate_runs(_day(moves), args["policies"], args["deviation"], runs=1, seed=seed,
                          plan_time=args["plan_time"], replan_time=args["replan_time"],
                          every=args["every"], slack=args.get("slack", 0.0))  # fmt: skip
    frame.insert(0, "day", moves)
    frame["rss_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"simulated day {moves} seed {seed}: " + ", ".join(
        f"{r.policy} wait {r.truck_wait_mean:,.0f} s late {r.lateness:,.0f} s"
        for r in frame.itertuples()), flush=True)  # fmt: skip
    return frame


def simulation(
    sizes: list[int], runs: int, workers: int, args: dict[str, Any], out: str
) -> tuple[pd.DataFrame, list[str]]:
    """Every (day, seed) job; the runs table is rewritten after each job, so a failed or
    interrupted sweep keeps what it has. A job that fails is reported, not dropped."""
    jobs = [(moves, seed, args) for moves in sizes for seed in range(runs)]
    frames: list[pd.DataFrame] = []
    failed: list[str] = []

    def keep(job: tuple[int, int, dict[str, Any]], frame: pd.DataFrame | None, err: str) -> None:
        if frame is None:
            failed.append(f"day {job[0]} seed {job[1]}: {err}")
            print(f"FAILED day {job[0]} seed {job[1]}: {err}", flush=True)
            return
        frames.append(frame)
        atomic_write(out, pd.concat(frames, ignore_index=True).to_csv(index=False))

    with ProcessPoolExecutor(max(1, workers)) as pool:
        futures = {pool.submit(_one, job): job for job in jobs}
        for future in as_completed(futures):
            try:
                keep(futures[future], future.result(), "")
            except Exception as err:  # reported in the table's notes
                keep(futures[future], None, f"{type(err).__name__}: {err}".splitlines()[0])
    frame = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    if len(frame):
        frame = frame.sort_values(["day", "seed"], kind="stable").reset_index(drop=True)
    return frame, failed


def _pm(rows: pd.DataFrame, key: str, digits: int = 0) -> str:
    mean, sd = rows[f"{key}_mean"].iloc[0], rows[f"{key}_sd"].iloc[0]
    return f"{mean:,.{digits}f} ± {sd:,.{digits}f}"


def simulation_table(runs: pd.DataFrame) -> str:
    out = []
    for moves, frame in runs.groupby("day", sort=False):
        table = summary(frame)
        for policy in table["policy"]:
            rows = table[table["policy"] == policy]
            replans = rows["replans_mean"].iloc[0]
            latency = (f"{rows['latency_median_s'].iloc[0]:.2f} / "
                       f"{rows['latency_p95_s'].iloc[0]:.2f} / "
                       f"{rows['latency_max_s'].iloc[0]:.2f}")  # fmt: skip
            out.append({
                "day": f"{moves} moves", "policy": policy, "runs": int(rows["runs"].iloc[0]),
                "late trains": _pm(rows, "late_trains", 1), "lateness s": _pm(rows, "lateness"),
                "truck wait mean s": _pm(rows, "truck_wait_mean"),
                "truck wait p95 s": _pm(rows, "truck_wait_p95"),
                "empty travel s": _pm(rows, "empty_travel"),
                "utilisation": _pm(rows, "utilisation", 3),
                "re-plans": f"{replans:,.0f}", "latency s (median / p95 / max)": latency,
            })  # fmt: skip
    return markdown_table(pd.DataFrame(out))


def savings(runs: pd.DataFrame) -> str:
    """What ``replan`` realises against each other policy, run by run (common random
    numbers: the same drawn day): mean difference."""
    out = []
    for moves, frame in runs.groupby("day", sort=False):
        mine = frame[frame["policy"] == "replan"].set_index("seed")
        for other in [p for p in POLICIES if p != "replan" and p in set(frame["policy"])]:
            theirs = frame[frame["policy"] == other].set_index("seed")
            seeds = mine.index.intersection(theirs.index)
            if not len(seeds) or mine.empty:
                continue
            row: dict[str, Any] = {"day": f"{moves} moves", "against": other, "runs": len(seeds)}
            for key, label in (("late_trains", "late trains"), ("lateness", "lateness s"),
                               ("truck_wait_mean", "truck wait mean s"),
                               ("empty_travel", "empty travel s")):  # fmt: skip
                diff = mine.loc[seeds, key] - theirs.loc[seeds, key]
                base = theirs.loc[seeds, key].mean()
                share = f" ({100 * diff.mean() / base:+.0f} %)" if base > 0 else ""
                row[label] = f"{diff.mean():+,.1f}{share}"
            out.append(row)
    return markdown_table(pd.DataFrame(out)) if out else "(no replan runs)"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--parts", default="latency,simulate")
    parser.add_argument("--sizes", default="800,2000")
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--policies", default=",".join(POLICIES))
    parser.add_argument("--deviation", default=DEVIATION)
    parser.add_argument("--plan-time", type=float, default=30.0)
    parser.add_argument("--replan-time", type=float, default=0.5)
    parser.add_argument("--every", type=float, default=300.0)
    parser.add_argument("--slack", type=float, default=900.0, help="the replan policy's (s)")
    parser.add_argument("--scratch-time", type=float, default=30.0)
    parser.add_argument("--latency-cases", type=int, default=2)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--out", default="replan_runs.csv")
    parser.add_argument("--markdown", help="write the tables here too")
    args = parser.parse_args()
    parts = args.parts.split(",")
    print(f"machine: {platform.machine()}, {platform.python_version()}, numpy {np.__version__}")
    text = []
    if "latency" in parts:
        table = latency(args.scratch_time, args.plan_time, args.latency_cases)
        buffer = table.to_csv(index=False)
        atomic_write(args.out.replace(".csv", "_latency.csv"), buffer)
        text.append("Re-plan latency and quality against a plan from scratch\n")
        text.append(latency_table(table))
    if "simulate" in parts:
        sim_args = {"policies": args.policies.split(","), "deviation": args.deviation,
                    "plan_time": args.plan_time, "replan_time": args.replan_time,
                    "every": args.every, "slack": args.slack}  # fmt: skip
        sizes = [int(s) for s in args.sizes.split(",")]
        runs, failed = simulation(sizes, args.runs, args.workers, sim_args, args.out)
        if failed:
            text.append("Failed runs (not in the tables): " + "; ".join(failed) + "\n")
        text.append(f"\nSimulated days ({args.deviation}; planner cycle {args.every:g} s)\n")
        text.append(simulation_table(runs))
        text.append("\nWhat re-planning realises, run by run (replan minus the other)\n")
        text.append(savings(runs))
    report = "\n".join(text)
    print(report)
    if args.markdown:
        atomic_write(args.markdown, report + "\n")


if __name__ == "__main__":
    main()
