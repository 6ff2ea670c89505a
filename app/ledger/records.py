"""Value objects that cross the ledger's boundary: what callers write and what they read back."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from typing import Any


@dataclass(frozen=True)
class NewEvent:
    """An event to append; `type` is a stable name such as "ScanAcquired", never a Python path."""

    type: str
    payload: dict[str, Any]
    schema_version: int = 1
    idempotency_key: str | None = None


@dataclass(frozen=True)
class RecordedEvent:
    """An event as stored, with its global position, stream version and hash-chain link."""

    position: int
    stream_id: str
    version: int
    type: str
    schema_version: int
    payload: dict[str, Any]
    recorded_at: datetime
    idempotency_key: str | None
    prev_hash: str
    hash: str


@dataclass(frozen=True)
class NewCommand:
    """A command to enqueue for a worker role, in the same transaction as the events."""

    command_id: str
    stream_id: str
    role: str
    type: str
    payload: dict[str, Any]


@dataclass(frozen=True)
class ClaimedCommand:
    """A command a worker holds under a lease until it completes, fails or the lease expires."""

    command_id: str
    stream_id: str
    role: str
    type: str
    payload: dict[str, Any]
    lease_token: str
    lease_expires_at: datetime
    attempt: int


@dataclass(frozen=True)
class AppendResult:
    """The stored events of an append; the earlier ones when it had already been appended."""

    events: tuple[RecordedEvent, ...]
    already_appended: bool


@dataclass(frozen=True)
class Problem:
    """One finding of `Ledger.verify`, naming the first position it concerns when there is one."""

    position: int | None
    kind: str
    message: str


@dataclass(frozen=True)
class VerificationReport:
    """What `Ledger.verify` checked, what it found, and the head an auditor should hold."""

    events_checked: int
    blobs_checked: int
    problems: tuple[Problem, ...]
    head_position: int
    head_hash: str

    @property
    def ok(self) -> bool:
        """True when verification found no problem."""
        return not self.problems
