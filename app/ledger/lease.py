"""Keeping a claimed command's lease alive while a worker executes it.

Heartbeat at most every third of the lease: two missed beats still leave the lease held, and a
worker whose beats stop (it died or hung) loses the command to another worker within one lease.
The worker must still pass `complete=(command_id, lease_token)` to `Ledger.append`: that check,
not the keeper, is what stops a slow worker and its replacement from both completing.
"""

from __future__ import annotations

import logging
import threading
from datetime import datetime
from types import TracebackType
from typing import Protocol

from app.ledger.errors import LeaseLost, UnknownCommand
from app.ledger.records import ClaimedCommand

logger = logging.getLogger(__name__)


class Heartbeats(Protocol):
    """The part of `Ledger` a LeaseKeeper needs."""

    def heartbeat(self, command_id: str, lease_token: str, lease_seconds: float) -> datetime:
        """Extend the lease; raise LeaseLost when the token no longer holds it."""
        ...


class LeaseKeeper:
    """Context manager that heartbeats a claimed command every lease/3 on a daemon thread."""

    def __init__(self, ledger: Heartbeats, claimed: ClaimedCommand, lease_seconds: float) -> None:
        if lease_seconds <= 0:
            raise ValueError("lease_seconds must be positive")
        self.lost = threading.Event()
        self.expires_at = claimed.lease_expires_at
        self._ledger = ledger
        self._claimed = claimed
        self._lease_seconds = lease_seconds
        self._stop = threading.Event()
        self._thread = threading.Thread(
            target=self._run, name=f"lease-{claimed.command_id}", daemon=True
        )

    def __enter__(self) -> LeaseKeeper:
        self._thread.start()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._stop.set()
        self._thread.join()

    def _run(self) -> None:
        interval = self._lease_seconds / 3
        while not self._stop.wait(interval):
            try:
                self.expires_at = self._ledger.heartbeat(
                    self._claimed.command_id, self._claimed.lease_token, self._lease_seconds
                )
            except (LeaseLost, UnknownCommand):
                self.lost.set()
                return
            except Exception:
                # A transient database error: keep beating; if the lease does run out, the
                # completion check rejects this worker's result.
                logger.warning("heartbeat for %s failed", self._claimed.command_id, exc_info=True)
