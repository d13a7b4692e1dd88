"""The real service for the tests: ``yardopt serve`` started as a subprocess on a free
port, with tokens made by ``yardopt serve --add-token``, waited for until its first
plan is committed, and killed at the end (or on demand, with SIGKILL)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import httpx

from yardopt.service import store
from yardopt.service.database import connect
from yardopt.service.tokens import parse_role

from .conftest import ROOT


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def yardopt(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """``yardopt ARGS`` run to its end, its output captured."""
    return subprocess.run([sys.executable, "-m", "yardopt", *args], cwd=cwd, env=_env(),
                          capture_output=True, text=True, timeout=timeout)  # fmt: skip


def _env() -> dict[str, str]:
    return dict(
        os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])
    )


def add_token(db: str, name: str, role: str, cwd: Path | None = None) -> str:
    """A new token on ``db`` (what ``yardopt serve --add-token`` prints; made here
    without a process of its own: each would import yardopt anew, seconds apiece)."""
    engine = connect(db)
    try:
        kind, crane = parse_role(role)
        return store.add_token(engine, name, kind, crane)
    finally:
        engine.dispose()


class Served:
    """One ``yardopt serve`` process on ``db`` (its log in ``folder/serve.log``)."""

    def __init__(self, db: str, folder: Path, instance: Path | None, options: Sequence[str]):
        self.db, self.folder = db, folder
        self.port = free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        self.log_path = folder / f"serve-{self.port}.log"
        args = ["serve", *([str(instance)] if instance else []), "--db", db,
                "--port", str(self.port), "--quiet", *options]  # fmt: skip
        with self.log_path.open("w") as log:
            command = [sys.executable, "-m", "yardopt", *args]
            self.process = subprocess.Popen(
                command, cwd=folder, env=_env(), stdout=log, stderr=subprocess.STDOUT
            )

    def log(self) -> str:
        return self.log_path.read_text()[-4000:]

    def wait_for_plan(self, token: str, timeout: float = 120) -> dict[str, Any]:
        """The health once the first plan is committed."""
        return self.wait_for_version(token, 1, timeout)

    def get(self, path: str, token: str | None = None, **kw: Any) -> httpx.Response:
        return httpx.get(self.base + path, headers=_auth(token), timeout=30, **kw)

    def post(self, path: str, token: str | None = None, **kw: Any) -> httpx.Response:
        return httpx.post(self.base + path, headers=_auth(token), timeout=30, **kw)

    def wait_for_version(self, token: str, version: int, timeout: float = 60) -> dict[str, Any]:
        """The health once plan ``version`` (or a later one) is committed."""
        deadline = time.monotonic() + timeout
        health: dict[str, Any] = {}
        while True:
            assert self.process.poll() is None, f"the server ended:\n{self.log()}"
            try:  # a server just started may not listen yet
                health = self.get("/api/health", token).json()
                if (health.get("version") or 0) >= version:
                    return dict(health)
            except httpx.TransportError:
                pass
            assert time.monotonic() < deadline, f"no version {version}: {health}\n{self.log()}"
            time.sleep(0.1)

    def kill(self) -> None:
        """SIGKILL, as a machine losing power would end it (no clean-up runs)."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGKILL)
            self.process.wait(timeout=30)

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.kill()


def _auth(token: str | None) -> dict[str, str]:
    return {} if token is None else {"Authorization": f"Bearer {token}"}
