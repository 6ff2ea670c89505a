"""Waiting for commands: LISTEN/NOTIFY on PostgreSQL with a polling backstop; polling on SQLite.

A notification is only a hint that work may be there; the claim decides. LISTEN connections can
die silently or noisily, so the PostgreSQL waiter re-checks the queue every `poll_seconds` and
reconnects after any error instead of raising to the worker.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable

import psycopg
from psycopg import sql

logger = logging.getLogger(__name__)

LISTENER_APPLICATION_NAME = "frame-ledger-listener"


def channel_for(role: str) -> str:
    """The PostgreSQL notification channel of a worker role."""
    return f"frame_cmd_{role}"


class PollingWaiter:
    """Waits by re-checking the queue every `poll_seconds` (SQLite)."""

    def __init__(self, poll_seconds: float = 0.05) -> None:
        self.poll_seconds = poll_seconds

    def wait(self, role: str, timeout_s: float, has_work: Callable[[], bool]) -> None:
        """Return when `has_work()` is true or `timeout_s` has passed."""
        deadline = time.monotonic() + timeout_s
        while not has_work():
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return
            time.sleep(min(remaining, self.poll_seconds))

    def close(self) -> None:
        """Nothing to release."""


class NotifyWaiter:
    """Waits for NOTIFY on the role's channel, polling every `poll_seconds` (PostgreSQL)."""

    def __init__(self, conninfo: str, poll_seconds: float = 1.0) -> None:
        self.poll_seconds = poll_seconds
        self._conninfo = conninfo
        self._conn: psycopg.Connection[tuple[object, ...]] | None = None
        self._channels: set[str] = set()
        self._lock = threading.Lock()

    def wait(self, role: str, timeout_s: float, has_work: Callable[[], bool]) -> None:
        """Return on a notification for `role`, when `has_work()` is true, or after `timeout_s`."""
        channel = channel_for(role)
        deadline = time.monotonic() + timeout_s
        if not self._lock.acquire(blocking=False):
            # Another thread of this process is listening; polling keeps this one's timeout.
            PollingWaiter(self.poll_seconds / 4).wait(role, timeout_s, has_work)
            return
        try:
            # Listen before the first check: work enqueued after the check then wakes us.
            self._listen(channel)
            while not has_work():
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return
                if self._notified(channel, min(remaining, self.poll_seconds)):
                    return
        finally:
            self._lock.release()

    def _notified(self, channel: str, seconds: float) -> bool:
        conn = self._conn
        if conn is None:
            time.sleep(seconds)
            self._listen(channel)
            return False
        try:
            for notify in conn.notifies(timeout=seconds, stop_after=1):
                if notify.channel == channel:
                    return True
        except psycopg.Error as exc:
            logger.warning("LISTEN connection lost (%s); polling until it is back", exc)
            self._drop()
        return False

    def _listen(self, channel: str) -> None:
        try:
            if self._conn is None:
                self._conn = psycopg.connect(
                    self._conninfo,
                    autocommit=True,
                    application_name=LISTENER_APPLICATION_NAME,
                    connect_timeout=5,
                )
                self._channels = set()
            if channel not in self._channels:
                self._conn.execute(sql.SQL("LISTEN {}").format(sql.Identifier(channel)))
                self._channels.add(channel)
        except psycopg.Error as exc:
            logger.warning("cannot LISTEN on %s (%s); polling instead", channel, exc)
            self._drop()

    def _drop(self) -> None:
        conn, self._conn = self._conn, None
        self._channels = set()
        if conn is not None:
            try:
                conn.close()
            except psycopg.Error:
                logger.debug("closing a dead LISTEN connection failed", exc_info=True)

    def close(self) -> None:
        """Close the LISTEN connection."""
        with self._lock:
            self._drop()
