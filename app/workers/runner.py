"""The worker loop shared by every role: claim, keep the lease, execute, record the outcome.

Workers hold no inspection logic: a handler turns one command into one input event (device or
model output, raw data stored as a blob first), and the episode service decides what follows.
"""

from __future__ import annotations

import logging
import signal
import threading
from collections.abc import Callable, Mapping
from types import FrameType

from app.domain.episode import events as ev
from app.ledger import ClaimedCommand, LeaseKeeper, LeaseLost, Ledger
from app.service import EpisodeService

logger = logging.getLogger(__name__)

Handler = Callable[[ClaimedCommand], ev.Event]


class DeviceError(RuntimeError):
    """A device or model failed to carry out a command; recorded as ActionFailed."""


class Worker:
    """Runs one role's handlers until stopped."""

    def __init__(self, role: str, worker_id: str, ledger: Ledger, service: EpisodeService,
                 handlers: Mapping[str, Handler], *, lease_seconds: float = 15.0,
                 poll_seconds: float = 0.5, max_deliveries: int = 5) -> None:
        self.role, self.worker_id = role, worker_id
        self.ledger, self.service, self.handlers = ledger, service, handlers
        self.lease_seconds, self.poll_seconds = lease_seconds, poll_seconds
        self.max_deliveries = max_deliveries
        self.stop = threading.Event()
        self.completed = 0

    def install_signal_handlers(self) -> None:
        """Finish the current command, then exit, on SIGTERM or SIGINT."""
        def _stop(signum: int, frame: FrameType | None) -> None:
            logger.info("%s: signal %d, stopping after the current command", self.worker_id,
                        signum)
            self.stop.set()
        signal.signal(signal.SIGTERM, _stop)
        signal.signal(signal.SIGINT, _stop)

    def run(self, max_commands: int | None = None) -> None:
        """Claim and execute commands until `stop` is set (or max_commands are done)."""
        while not self.stop.is_set():
            if max_commands is not None and self.completed >= max_commands:
                return
            try:
                if self.run_once():
                    continue
            except Exception:
                # The ledger may be briefly unreachable (restart, failover): an unrecorded
                # outcome is re-delivered when its lease runs out, so wait and carry on.
                logger.exception("%s: could not record an outcome; retrying", self.worker_id)
                self.stop.wait(self.poll_seconds)
                continue
            try:
                self.ledger.wait_for_commands(self.role, self.poll_seconds)
            except Exception:
                logger.exception("%s: waiting for commands failed", self.worker_id)
                self.stop.wait(self.poll_seconds)

    def run_once(self) -> bool:
        """Claim and execute at most one command; False when there was none."""
        claimed = self.ledger.claim(self.role, self.worker_id, self.lease_seconds)
        if claimed is None:
            return False
        handler = self.handlers.get(claimed.type)
        with LeaseKeeper(self.ledger, claimed, self.lease_seconds) as keeper:
            try:
                if claimed.attempt > self.max_deliveries:
                    # A command that keeps killing or stalling its workers becomes a recorded
                    # failure instead of an endless re-delivery loop.
                    raise DeviceError(f"gave up after {claimed.attempt - 1} deliveries")
                if handler is None:
                    raise DeviceError(f"role {self.role} has no handler for {claimed.type}")
                outcome = handler(claimed)
            except Exception as exc:  # any device, model or backend failure is an outcome too
                logger.warning("%s: %s failed: %s", self.worker_id, claimed.command_id, exc,
                               exc_info=not isinstance(exc, DeviceError))
                outcome = ev.ActionFailed(command_id=claimed.command_id, action=claimed.type,
                                          error=f"{type(exc).__name__}: {exc}")
        if keeper.lost.is_set():
            logger.warning("%s: lease on %s lost; dropping its result", self.worker_id,
                           claimed.command_id)
            return True
        episode_id = claimed.payload["episode_id"]
        try:
            self.service.submit(episode_id, outcome,
                                complete=(claimed.command_id, claimed.lease_token))
        except LeaseLost:
            logger.warning("%s: %s was taken over; result discarded", self.worker_id,
                           claimed.command_id)
            return True
        self.completed += 1
        return True
