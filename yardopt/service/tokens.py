"""Access tokens: who may read and who may write.

A token is 32 random bytes (``secrets.token_urlsafe``), shown once when it is made and
stored only as its SHA-256: a fast hash is enough for a secret that cannot be guessed
(no password stretching needed), and a stolen database gives no token. Roles:

``viewer``
    reads the plan, its versions, the KPIs and every crane's work orders.
``crane:K``
    reads crane K's work orders and reports K's jobs done.
``planner``
    everything: events in, completions of any crane (a TOS reporting for its cranes).
"""

from __future__ import annotations

import hashlib
import re
import secrets
from dataclasses import dataclass

from yardopt.errors import InvalidArgument

ROLES = ("planner", "viewer", "crane")
#: A token's name: what logs and the event log show as its sender.
NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.@-]{0,99}")


@dataclass(frozen=True)
class Access:
    """Who a request comes from: the token's name, its role and, for a crane, which."""

    name: str
    role: str
    crane: str | None = None

    def reads_plan(self) -> bool:
        return self.role in ("planner", "viewer")

    def reads_crane(self, crane: str) -> bool:
        return self.reads_plan() or (self.role == "crane" and self.crane == crane)

    def reports_done(self, crane: str) -> bool:
        return self.role == "planner" or (self.role == "crane" and self.crane == crane)

    def sends_events(self) -> bool:
        return self.role == "planner"

    @property
    def sender(self) -> str:
        """The name the event log keeps for what this token sent."""
        return f"{self.name} ({self.role}{':' + self.crane if self.crane else ''})"


def parse_role(text: str) -> tuple[str, str | None]:
    """``planner``, ``viewer`` or ``crane:CRANE`` as (role, crane).

    Raises
    ------
    InvalidArgument
        Any other text, naming ``--role``.
    """
    role, _, crane = text.partition(":")
    if role not in ROLES or (role == "crane") != bool(crane):
        raise InvalidArgument(
            f"--role: {text!r} is not a role (planner, viewer or crane:CRANE, e.g. crane:RMG1)"
        )
    return role, crane or None


def check_name(name: str) -> str:
    """A token's name, refused unless it is 1-100 letters, digits or ``_.@-``."""
    if not NAME.fullmatch(name):
        raise InvalidArgument(
            f"--add-token: {name!r} is not a token name (1-100 letters, digits, _ . @ -)"
        )
    return name


def new_token() -> str:
    """A new secret token."""
    return secrets.token_urlsafe(32)


def digest(token: str) -> str:
    """What is stored of ``token``."""
    return hashlib.sha256(token.encode("utf-8", "surrogatepass")).hexdigest()


__all__ = ["ROLES", "Access", "check_name", "digest", "new_token", "parse_role"]
