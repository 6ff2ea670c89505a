"""The worker loop shared by every role: claim, keep the lease, execute, record the outcome.

Workers hold no inspection logic: a handler turns one command into one input event (device or
model output, raw data stored as a blob first), and the episode service decides what follows.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
import threading
from collections.abc import Callable, Mapping
from types import FrameType, TracebackType

from app.cell.devices import DeviceFault
from app.domain.episode import events as ev
from app.ledger import ClaimedCommand, LeaseKeeper, LeaseLost, Ledger
from app.observability import log_context
from app.service import EpisodeService

logger = logging.getLogger(__name__)

Handler = Callable[[ClaimedCommand], ev.Event]


class DeviceError(RuntimeError):
    """A device or model failed to carry out a command; recorded as ActionFailed."""


class HeartbeatPublisher:
    """Context manager that keeps a worker's `worker_heartbeats` row fresh from a daemon thread.

    It beats once on entry (so readiness sees a new worker at once), then every `interval`
    seconds, reporting what `status()` returns: (commands done, current command id or None). On
    a clean exit it deletes the row, so a stopped worker stops counting as alive immediately; a
    killed one ages out. A failed beat (database briefly down) is logged once and retried.
    """

    def __init__(self, ledger: Ledger, role: str, worker_id: str, interval: float,
                 status: Callable[[], tuple[int, str | None]]) -> None:
        if interval <= 0:
            raise ValueError("heartbeat interval must be positive")
        self.ledger, self.role, self.worker_id = ledger, role, worker_id
        self.interval, self.status = interval, status
        self.host, self.pid = socket.gethostname(), os.getpid()
        self._stop = threading.Event()
        self._failing = False
        self._thread = threading.Thread(target=self._run, name=f"heartbeat-{worker_id}",
                                        daemon=True)

    def __enter__(self) -> HeartbeatPublisher:
        self.started_at = self.ledger.now()
        try:
            self.ledger.prune_heartbeats()
        except Exception:
            logger.warning("%s: could not prune stale heartbeat rows", self.worker_id,
                           exc_info=True)
        self.beat()
        self._thread.start()
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self._stop.set()
        self._thread.join()
        try:
            self.ledger.forget_worker(self.worker_id)
        except Exception:
            logger.warning("%s: could not remove its heartbeat row", self.worker_id,
                           exc_info=True)

    def beat(self) -> bool:
        """Write the row now; False (and logged once per outage) when the write failed."""
        done, current = self.status()
        try:
            self.ledger.record_heartbeat(worker_id=self.worker_id, role=self.role,
                                         host=self.host, pid=self.pid,
                                         started_at=self.started_at, commands_done=done,
                                         current_command_id=current)
        except Exception as exc:
            if not self._failing:
                logger.warning("%s: heartbeat failed (%s); retrying every %g s", self.worker_id,
                               exc, self.interval)
            self._failing = True
            return False
        if self._failing:
            logger.info("%s: heartbeat recovered", self.worker_id)
        self._failing = False
        return True

    def _run(self) -> None:
        with log_context(worker_id=self.worker_id, role=self.role):
            while not self._stop.wait(self.interval):
                self.beat()


class Worker:
    """Runs one role's handlers until stopped, heartbeating its worker row meanwhile."""

    def __init__(self, role: str, worker_id: str, ledger: Ledger, service: EpisodeService,
                 handlers: Mapping[str, Handler], *, lease_seconds: float = 15.0,
                 poll_seconds: float = 0.5, max_deliveries: int = 5,
                 heartbeat_seconds: float = 5.0) -> None:
        self.role, self.worker_id = role, worker_id
        self.ledger, self.service, self.handlers = ledger, service, handlers
        self.lease_seconds, self.poll_seconds = lease_seconds, poll_seconds
        self.max_deliveries = max_deliveries
        self.heartbeat_seconds = heartbeat_seconds
        self.stop = threading.Event()
        self.completed = 0
        self.current_command_id: str | None = None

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
        publisher = HeartbeatPublisher(self.ledger, self.role, self.worker_id,
                                       self.heartbeat_seconds,
                                       lambda: (self.completed, self.current_command_id))
        with log_context(worker_id=self.worker_id, role=self.role), publisher:
            logger.info("%s: started (%s handlers: %s)", self.worker_id, self.role,
                        ", ".join(sorted(self.handlers)) or "none")
            self._loop(max_commands)
            logger.info("%s: stopped after %d commands", self.worker_id, self.completed)

    def _loop(self, max_commands: int | None) -> None:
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
        self.current_command_id = claimed.command_id
        try:
            with log_context(episode_id=claimed.payload.get("episode_id"),
                             command_id=claimed.command_id, worker_id=self.worker_id,
                             role=self.role):
                return self._execute(claimed)
        finally:
            self.current_command_id = None

    def _execute(self, claimed: ClaimedCommand) -> bool:
        logger.info("%s: claimed %s %s (attempt %d)", self.worker_id, claimed.type,
                    claimed.command_id, claimed.attempt)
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
                               exc_info=not isinstance(exc, DeviceError | DeviceFault))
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
        logger.info("%s: recorded %s for %s", self.worker_id, outcome.type_name(),
                    claimed.command_id)
        return True
