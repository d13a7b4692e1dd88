"""``yardopt serve``: the live planning service (docs/service.md), and its tokens.

``yardopt serve INSTANCE --db URL`` starts the service on a day (the day is stored on
the first start; later starts take it from the database); ``yardopt serve --db URL
--add-token NAME --role ROLE`` prints a new token alone on stdout and exits;
``--revoke-token NAME`` ends one.
"""

from __future__ import annotations

import argparse
import math
import socket
import sys

from sqlalchemy import Engine

import yardopt
from yardopt.commands.common import (
    BadInput,
    Subparsers,
    add_command,
    add_replan_options,
    check_seconds,
    positive_float,
    say,
    seed,
)
from yardopt.io.instance_file import instance_to_dict
from yardopt.model import MAX_TIME, Instance, clock
from yardopt.service import store
from yardopt.service.clock import DayClock
from yardopt.service.database import connect
from yardopt.service.tokens import parse_role


def add_parser(subparsers: Subparsers) -> None:
    p = add_command(
        subparsers,
        "serve",
        "the live planning service: events in, each crane's next jobs out",
        run,
        reads=("instance",),
    )
    p.add_argument(
        "instance",
        nargs="?",
        help="the day's instance file (stored on the first start; later starts "
        "read the day from the database)",
    )
    p.add_argument(
        "--db", required=True, help="the database: sqlite:///day.db or postgresql://user@host/db"
    )
    p.add_argument("--host", default="127.0.0.1", help="address to listen on")
    p.add_argument("--port", type=_port, default=8080, help="port to listen on")
    p.add_argument(
        "--speed",
        type=positive_float,
        help="a simulated clock this many times as fast as real time (default: "
        "real time from the day's start; a day without one starts at --start-at)",
    )
    p.add_argument(
        "--start-at",
        default="0",
        help="with a simulated clock, the day's time to start from (s or HH:MM)",
    )
    p.add_argument(
        "--plan-time", type=positive_float, default=30.0, help="seconds for the day's first plan"
    )
    p.add_argument(
        "--replan-time",
        type=positive_float,
        default=0.7,
        help="seconds for each re-plan, the whole call",
    )
    p.add_argument("--seed", type=seed, default=0, help="the searches' seed")
    add_replan_options(p)
    p.add_argument("--add-token", metavar="NAME", help="make a token, print it and exit")
    p.add_argument("--role", help="the new token's role: planner, viewer or crane:CRANE")
    p.add_argument("--revoke-token", metavar="NAME", help="end a token and exit")


def _port(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port is 0 to 65535, not {port}")
    return port


def run(args: argparse.Namespace) -> int:
    if args.add_token is not None or args.revoke_token is not None:
        return _tokens(args)
    if args.role is not None:
        raise BadInput("--role: goes with --add-token")
    # every option refused before anything is stored: a time no plan can hold would
    # make every re-plan refuse its events
    check_seconds(args, ("stability", "horizon", "slack", "plan_time", "replan_time"))
    _check_port(args.host, args.port)
    engine = connect(args.db)
    instance, day_clock = _day(args, engine)
    _serve(args, engine, instance, day_clock)
    return 0


def _tokens(args: argparse.Namespace) -> int:
    if args.add_token is not None and args.revoke_token is not None:
        raise BadInput("--add-token and --revoke-token: one at a time")
    engine = connect(args.db)
    if args.revoke_token is not None:
        store.revoke_token(engine, args.revoke_token)
        if not args.quiet:
            say(f"token {args.revoke_token} revoked", file=sys.stderr)
        return 0
    if args.role is None:
        raise BadInput("--add-token: needs --role planner, viewer or crane:CRANE")
    role, crane = parse_role(args.role)
    loaded = store.load_day(engine)
    if crane is not None and loaded is not None:
        cranes = [c.id for c in loaded[0].cranes]
        if crane not in cranes:
            raise BadInput(f"--role: the day has no crane {crane!r} ({', '.join(cranes)})")
    say(store.add_token(engine, args.add_token, role, crane))
    return 0


def _day(args: argparse.Namespace, engine: Engine) -> tuple[Instance, DayClock]:
    """The day and its clock: from the database, or (first start) from the instance
    file, stored; a restart with another ``--speed`` re-anchors the clock at the
    day's time it has reached."""
    loaded = store.load_day(engine)
    if loaded is None:
        if args.instance is None:
            raise BadInput("instance: the database holds no day yet: give the day's file")
        instance = yardopt.read_instance(args.instance)
        day_clock = _new_clock(args, instance)
        store.save_day(engine, instance, day_clock)
        return instance, day_clock
    instance, day_clock = loaded
    if args.instance is not None:
        given = yardopt.read_instance(args.instance)
        if instance_to_dict(given) != instance_to_dict(instance):
            raise BadInput(
                f"{args.instance}: the database holds another day ({instance.name}): start "
                "without the file to go on with it, or use a new database"
            )
    if args.speed is not None and args.speed != day_clock.speed:
        day_clock = DayClock.simulated(day_clock.now(), args.speed)
        store.save_clock(engine, day_clock)
    return instance, day_clock


def _new_clock(args: argparse.Namespace, instance: Instance) -> DayClock:
    if args.speed is None and instance.start is not None:
        return DayClock.real(instance.start)
    try:
        begin = clock.seconds(args.start_at, "--start-at", instance.start)
    except yardopt.ModelError as err:
        raise BadInput(f"--start-at: {err.problem}") from None
    if not (math.isfinite(begin) and 0 <= begin <= MAX_TIME):
        raise BadInput(f"--start-at: {args.start_at!r} is not a time of the day")
    return DayClock.simulated(begin, args.speed or 1.0)


def _check_port(host: str, port: int) -> None:
    """The address is free to listen on (else one line and exit 2, before any work)."""
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as err:
        raise BadInput(f"--host: {host!r} is not an address here ({err.strerror})") from None
    family, kind, proto, _, address = infos[0]
    with socket.socket(family, kind, proto) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(address)
        except OSError as err:
            raise BadInput(f"--port: cannot listen on {host}:{port}: {err.strerror}") from None


def _serve(
    args: argparse.Namespace, engine: Engine, instance: Instance, day_clock: DayClock
) -> None:
    # imported here: the web stack is loaded by the command that serves, not by every one
    import uvicorn

    from yardopt.service.app import Service, create_app
    from yardopt.service.planner import Planner, Settings

    settings = Settings(
        plan_time=args.plan_time,
        replan_time=args.replan_time,
        seed=args.seed,
        stability=args.stability,
        horizon=args.horizon,
        slack=args.slack,
        quiet=args.quiet,
    )
    service = Service(engine, instance, day_clock)
    service.planner = Planner(
        engine,
        instance,
        day_clock,
        settings,
        on_commit=lambda v, now: service.publish("plan", {"version": v, "now": now}),
        on_failure=lambda message: service.publish("failure", {"message": message}),
    )
    if not args.quiet:
        shown = engine.url.render_as_string(hide_password=True)
        say(
            f"yardopt serve: day {instance.name} ({instance.n_moves} moves, "
            f"{len(instance.cranes)} cranes) at http://{args.host}:{args.port}/ on {shown}; "
            f"clock x{day_clock.speed:g}",
            file=sys.stderr,
        )
    uvicorn.run(
        create_app(service),
        host=args.host,
        port=args.port,
        log_level="error" if args.quiet else "warning",
        access_log=False,
        # open streams (the boards) never end by themselves: a stop waits 2 s for them
        timeout_graceful_shutdown=2,
    )


__all__ = ["add_parser", "run"]
