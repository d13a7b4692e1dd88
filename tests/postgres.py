"""A real, throw-away PostgreSQL server for the tests.

The planning service (``yardopt.service``) runs on SQLite and on PostgreSQL, and the two
differ where it matters (locking, isolation, types, ``RETURNING``), so its PostgreSQL tests
run against a real server rather than a mock. The server is private to the test session:
``initdb`` makes a cluster in a temporary folder, ``pg_ctl`` starts it on a free port of
127.0.0.1, and at the end it is stopped and the folder removed. No system-wide cluster, no
password, nothing left behind; under pytest-xdist every worker process starts its own
server (session scope is per process), on its own port and in its own folder.

Use the fixtures by importing them into a test module and re-exporting them (pytest finds
fixtures among the module's names; ``__all__`` tells ruff the import is used, and that the
test functions' parameters of the same names redefine nothing)::

    from .postgres import postgres_empty_url, postgres_url

    __all__ = ["postgres_empty_url", "postgres_url"]

Each fixture is self-contained: a module may import either one alone.

Fixtures
--------
postgres_url
    Session scope: an SQLAlchemy URL, ``postgresql+psycopg://yardopt@127.0.0.1:PORT/
    yardopt_test``, of a database that lives as long as the session.
postgres_empty_url
    Function scope: the URL of a new, empty database on the same server, dropped after
    the test.

Notes
-----
``initdb`` refuses to run as root, and the tests run as root here and in CI. Under root
the server's programs are therefore run as the ``postgres`` system user (Debian's
``postgresql`` package makes it), in a folder owned by that user under a parent every user
can traverse.

Where no server binaries are installed the fixtures skip their tests with the reason,
unless ``YARDOPT_REQUIRE_POSTGRES`` is set (CI sets it), then they fail: a CI run must not
pass by skipping the database tests.

Durability is switched off (``fsync``, ``synchronous_commit``, ``full_page_writes``):
the cluster is thrown away, and a test database need not survive a power cut.
"""

from __future__ import annotations

import contextlib
import os
import pwd
import re
import shutil
import socket
import stat
import subprocess
import tempfile
import time
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NoReturn

import pytest

__all__ = ["PostgresServer", "find_bindir", "postgres_empty_url", "postgres_url"]

#: the cluster's superuser; trust authentication, so no password
USER = "yardopt"
#: the session's database
DATABASE = "yardopt_test"
#: how long the server may take to accept connections
READY_TIMEOUT = 30.0
#: the system user that runs the server when the tests run as root
SYSTEM_USER = "postgres"
#: the server programs the fixture needs, all in one folder
PROGRAMS = ("initdb", "pg_ctl", "postgres")


class Unavailable(Exception):
    """No PostgreSQL server can be started here (the reason is the message)."""


def _has_programs(folder: Path) -> bool:
    return all(os.access(folder / name, os.X_OK) for name in PROGRAMS)


def _version_key(folder: Path) -> tuple[int, ...]:
    # /usr/lib/postgresql/<version>/bin: 9.6 < 10 < 15 as numbers, not as strings
    return tuple(int(part) for part in re.findall(r"\d+", folder.parent.name))


def find_bindir() -> Path:
    """The folder of the PostgreSQL server programs (``initdb``, ``pg_ctl``, ``postgres``).

    Returns
    -------
    Path
        The first folder that holds all three of: ``pg_config --bindir``, the newest
        ``/usr/lib/postgresql/*/bin`` (Debian's layout), the folder of ``initdb`` on PATH
        with symbolic links followed.

    Raises
    ------
    Unavailable
        None of them holds the programs.
    """
    candidates: list[Path] = []
    pg_config = shutil.which("pg_config")
    if pg_config is not None:
        # Debian's libpq-dev brings a pg_config naming a bindir without the server, so
        # every candidate is checked for the programs themselves
        with contextlib.suppress(OSError, subprocess.SubprocessError):
            out = subprocess.run(
                [pg_config, "--bindir"], capture_output=True, text=True, timeout=10, check=True
            ).stdout.strip()
            if out:
                candidates.append(Path(out))
    candidates += sorted(Path("/usr/lib/postgresql").glob("*/bin"), key=_version_key, reverse=True)
    initdb = shutil.which("initdb")
    if initdb is not None:
        # /usr/local/bin/initdb may be a link into the real bindir, where postgres is
        candidates.append(Path(initdb).resolve().parent)
    candidates = list(dict.fromkeys(candidates))  # one folder named twice is looked at once
    for folder in candidates:
        if _has_programs(folder):
            return folder
    looked = ", ".join(str(folder) for folder in candidates) or "no candidate folder"
    raise Unavailable(
        f"PostgreSQL server binaries are not installed (no {'/'.join(PROGRAMS)} in "
        f"pg_config --bindir, /usr/lib/postgresql/*/bin or on PATH; looked in {looked})"
    )


def _free_port() -> int:
    # the kernel picks a free port; another process may take it before the server binds
    # it, which start() answers by trying again with another
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        port: int = sock.getsockname()[1]
        return port


def _traversable_by_all(folder: Path) -> bool:
    # the postgres user must reach the cluster's folder through every parent
    for parent in folder.resolve().parents:
        if not parent.stat().st_mode & stat.S_IXOTH:
            return False
    return True


@dataclass
class PostgresServer:
    """A PostgreSQL cluster of its own in a temporary folder, for one test session.

    Parameters
    ----------
    bindir
        The folder of ``initdb``, ``pg_ctl`` and ``postgres`` (see `find_bindir`).
    """

    bindir: Path
    root: Path | None = None
    port: int = 0
    started: bool = False

    @property
    def data(self) -> Path:
        assert self.root is not None
        return self.root / "data"

    @property
    def log(self) -> Path:
        assert self.root is not None
        return self.root / "server.log"

    def url(self, database: str = DATABASE) -> str:
        """The SQLAlchemy URL of ``database`` on this server (psycopg 3, over TCP)."""
        return f"postgresql+psycopg://{USER}@127.0.0.1:{self.port}/{database}"

    def connect(self, database: str = "postgres") -> Any:
        """A psycopg connection in autocommit mode (CREATE/DROP DATABASE need it)."""
        import psycopg

        return psycopg.connect(
            host="127.0.0.1",
            port=self.port,
            user=USER,
            dbname=database,
            autocommit=True,
            connect_timeout=5,
        )

    # -- the programs -------------------------------------------------------------------

    def _command(self, program: str, *args: str) -> list[str]:
        command = [str(self.bindir / program), *args]
        if os.geteuid() != 0:
            return command
        # initdb and postgres refuse to run as root; runuser (util-linux, on every Debian)
        # switches user without a password or a login shell, setpriv is the fallback
        if shutil.which("runuser"):
            return ["runuser", "-u", SYSTEM_USER, "--", *command]
        if shutil.which("setpriv"):
            user = pwd.getpwnam(SYSTEM_USER)
            return [
                "setpriv",
                f"--reuid={user.pw_uid}",
                f"--regid={user.pw_gid}",
                "--init-groups",
                "--",
                *command,
            ]
        raise Unavailable("running as root, and neither runuser nor setpriv is installed")

    def _run(self, program: str, *args: str, timeout: float = 60) -> None:
        done = subprocess.run(
            self._command(program, *args),
            capture_output=True,
            text=True,
            timeout=timeout,
            cwd=self.root,  # the postgres user may not read the caller's folder
            check=False,
        )
        if done.returncode != 0:
            raise RuntimeError(
                f"{program} {' '.join(args)} failed ({done.returncode}):\n"
                f"{done.stdout}{done.stderr}{self._log_tail()}"
            )

    def _log_tail(self) -> str:
        try:
            return "\n--- server log ---\n" + self.log.read_text(errors="replace")[-4000:]
        except OSError:
            return ""

    # -- life cycle ----------------------------------------------------------------------

    def _make_root(self) -> Path:
        if os.geteuid() != 0:
            return Path(tempfile.mkdtemp(prefix="yardopt-pg-"))
        try:
            user = pwd.getpwnam(SYSTEM_USER)
        except KeyError:
            raise Unavailable(
                f"running as root, and there is no {SYSTEM_USER!r} system user to run the "
                "server as (initdb refuses root; Debian's postgresql package makes the user)"
            ) from None
        # under a parent the postgres user can traverse: $TMPDIR may be private to root
        base = Path(tempfile.gettempdir())
        if not _traversable_by_all(base / "x"):
            base = Path("/tmp")
        root = Path(tempfile.mkdtemp(prefix="yardopt-pg-", dir=base))
        os.chown(root, user.pw_uid, user.pw_gid)
        # 0o755: other users may reach the unix socket here (psql -h FOLDER) and read the
        # log while debugging; the data folder inside is initdb's, 0o700
        root.chmod(0o755)
        return root

    def start(self) -> None:
        """Make the cluster, start the server and create the session's database."""
        self.root = self._make_root()
        # locale C: no dependence on the machine's locales, and the fastest collation;
        # --no-sync: initdb need not flush a cluster that is thrown away
        self._run(
            "initdb",
            f"--pgdata={self.data}",
            f"--username={USER}",
            "--auth=trust",
            "--encoding=UTF8",
            "--locale=C",
            "--no-sync",
        )
        for attempt in range(3):
            self.port = _free_port()
            settings = {
                "listen_addresses": "'127.0.0.1'",
                "port": str(self.port),
                # the socket in our folder: the default /var/run/postgresql may not exist
                # or may belong to a system cluster
                "unix_socket_directories": f"'{self.root}'",
                "fsync": "off",
                "synchronous_commit": "off",
                "full_page_writes": "off",
            }
            options = " ".join(f"-c {name}={value}" for name, value in settings.items())
            try:
                self._run(
                    "pg_ctl",
                    f"--pgdata={self.data}",
                    f"--log={self.log}",
                    f"--options={options}",
                    "--wait",
                    f"--timeout={int(READY_TIMEOUT)}",
                    "start",
                    timeout=READY_TIMEOUT + 10,
                )
                break
            except RuntimeError:
                # a port taken between _free_port and the server's bind: another port
                if attempt == 2 or "already in use" not in self._log_tail():
                    raise
        self.started = True
        self._wait_ready()
        with self.connect() as connection:
            connection.execute(f'CREATE DATABASE "{DATABASE}"')

    def _wait_ready(self) -> None:
        # pg_ctl --wait has seen the server up; a connection over TCP, the way the tests
        # connect, is the proof
        deadline = time.monotonic() + READY_TIMEOUT
        while True:
            try:
                with self.connect():
                    return
            except Exception as error:
                if time.monotonic() > deadline:
                    raise RuntimeError(
                        f"the PostgreSQL server on port {self.port} did not accept "
                        f"connections within {READY_TIMEOUT:.0f} s: {error}{self._log_tail()}"
                    ) from error
                time.sleep(0.1)

    def stop(self) -> None:
        """Stop the server at once (nothing to keep) and remove its folder."""
        try:
            if self.started:
                self._run("pg_ctl", f"--pgdata={self.data}", "--mode=immediate", "stop")
                self.started = False
        finally:
            if self.root is not None:
                shutil.rmtree(self.root, ignore_errors=True)
                self.root = None


def _unavailable(reason: str) -> NoReturn:
    if os.environ.get("YARDOPT_REQUIRE_POSTGRES"):
        pytest.fail(f"PostgreSQL is required here (YARDOPT_REQUIRE_POSTGRES) but: {reason}")
    pytest.skip(reason)


# this process's server, started by the first test that asks for one. Not a fixture of its
# own: a test module imports only the fixtures it names, and a fixture that depended on a
# third one by name would not find it there.
_server: PostgresServer | None = None
# why the server could not be started (skip) or failed to start (fail), asked once
_unavailable_reason: str | None = None
_start_error: str | None = None


def _session_server(request: pytest.FixtureRequest) -> PostgresServer:
    global _server, _unavailable_reason, _start_error
    if _unavailable_reason is not None:
        _unavailable(_unavailable_reason)
    if _start_error is not None:
        pytest.fail(f"the test PostgreSQL server failed to start earlier: {_start_error}")
    if _server is not None:
        return _server
    try:
        import psycopg  # noqa: F401

        server = PostgresServer(find_bindir())
    except ImportError:
        _unavailable_reason = "psycopg (3) is not installed"
        _unavailable(_unavailable_reason)
    except Unavailable as why:
        _unavailable_reason = str(why)
        _unavailable(_unavailable_reason)
    # stopped when pytest is done with this process (each xdist worker is one)
    request.config.add_cleanup(server.stop)
    try:
        server.start()
    except Unavailable as why:
        _unavailable_reason = str(why)
        _unavailable(_unavailable_reason)
    except Exception as error:
        _start_error = str(error)
        raise
    _server = server
    return server


@pytest.fixture(scope="session")
def postgres_url(request: pytest.FixtureRequest) -> str:
    """The SQLAlchemy URL of the session's database, ``yardopt_test``.

    ``postgresql+psycopg://yardopt@127.0.0.1:PORT/yardopt_test``; the server lives until
    the test process ends.
    """
    return _session_server(request).url()


def new_database(request: pytest.FixtureRequest) -> str:
    """The URL of a new, empty database on this process's server, dropped when
    ``request``'s scope ends (a module-scoped fixture keeps it for its module)."""
    server = _session_server(request)
    name = f"yardopt_{uuid.uuid4().hex}"
    with server.connect() as connection:
        connection.execute(f'CREATE DATABASE "{name}"')

    def drop() -> None:
        # FORCE: a connection the test left open (an engine not disposed) must not keep
        # the database, and the test's failure must not turn into a hang here
        with server.connect() as connection:
            connection.execute(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)')

    request.addfinalizer(drop)
    return server.url(name)


@pytest.fixture
def postgres_empty_url(request: pytest.FixtureRequest) -> str:
    """The SQLAlchemy URL of a new, empty database for one test, dropped afterwards."""
    return new_database(request)
