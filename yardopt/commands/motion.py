"""``yardopt motion``: the swing-control profiles for one axis move compared (duration,
peak and residual swing, simulated non-linearly), the chosen one's replay written."""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

import yardopt
from yardopt.commands.common import (
    Subparsers,
    add_command,
    note,
    plotting,
    png_file,
    positive_float,
    save_png,
    say,
    write_csv,
)
from yardopt.motion.compare import compare_profiles
from yardopt.motion.profiles import FAMILIES

#: Default axis limits: Liebherr RMG speeds, assumed accelerations.
AXIS_DEFAULTS = {"trolley": (1.67, 0.3), "gantry": (1.92, 0.1)}


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(subparsers, "motion", "compare swing-control profiles for one axis move", run,
                    writes=("csv", "plot"))  # fmt: skip
    p.add_argument("--distance", type=positive_float, required=True, help="m")
    p.add_argument("--cable-length", type=positive_float, required=True, help="m")
    p.add_argument("--axis", choices=["trolley", "gantry"], default="trolley")
    p.add_argument(
        "--profile", choices=list(FAMILIES), default="zv", help="family written by --csv"
    )
    p.add_argument("--swing-limit", type=positive_float, default=2.0, help="deg")
    p.add_argument("--residual-limit", type=positive_float, default=0.5, help="deg")
    p.add_argument("--speed", type=positive_float, help="m/s (default: the axis's)")
    p.add_argument("--acceleration", type=positive_float, help="m/s^2")
    p.add_argument("--csv", help="write the chosen profile's replay: t, x, v, a, theta")
    p.add_argument("--plot", type=png_file, help="write a PNG of position, velocity and swing")


def run(args: argparse.Namespace) -> int:
    speed, accel = AXIS_DEFAULTS[args.axis]
    speed = args.speed or speed
    accel = args.acceleration or accel
    yardopt.AxisLimits(speed, accel)  # the bounds of a crane's drives, before any table
    table, _, runs = compare_profiles(
        args.distance, speed, accel, args.cable_length, args.swing_limit, args.residual_limit
    )
    say(
        f"{args.axis}: {args.distance:g} m at up to {speed:g} m/s and {accel:g} m/s^2, cable "
        f"{args.cable_length:g} m, swing limit {args.swing_limit:g} deg, residual limit "
        f"{args.residual_limit:g} deg (swing simulated non-linearly)"
    )
    say(_shown(table).to_string())
    if args.csv:
        write_csv(args.csv, runs[args.profile][["t", "x", "v", "a", "theta"]])
        note(args, f"{args.profile} profile written to {args.csv}")
    if args.plot:
        save_png(plotting().plot_motion(runs, swing_limit_deg=args.swing_limit), Path(args.plot))
        note(args, f"figure written to {args.plot}")
    return 0


def _shown(table: pd.DataFrame) -> pd.DataFrame:
    """The comparison with its units: seconds, degrees, yes or NO."""
    shown = table.copy()
    for col in ("duration", "overhead"):
        shown[col] = shown[col].map(lambda v: f"{v:.2f} s")
    for col in ("peak_swing", "residual_swing"):
        shown[col] = shown[col].map(lambda v: f"{v:.3f} deg")
    shown["ok"] = shown["ok"].map({True: "yes", False: "NO"})
    return shown
