"""The notifier worker: deliver MES callbacks from the outbox, retrying until acknowledged.

The generic Worker records one outcome per command on the episode stream; a callback needs many
attempts over minutes or hours, each one recorded, so the notifier has its own loop. It keeps up
to `concurrency` deliveries in flight, each on a thread holding its command's lease, so one
unreachable MES endpoint does not hold back the callbacks to the others.

Each attempt re-checks the lease (a heartbeat is the fence), POSTs, and records the result in
`callback-<episode>` (app/mes.py); an acknowledgement is recorded together with the command's
completion in one transaction. What an answer means:

    2xx                delivered
    410 Gone           abandoned: the receiver says the order is gone for good
    any other answer   retried: other 4xx, 5xx, 3xx (redirects are not followed), timeouts and
                       transport errors, after base * 2**(n-1) s capped, or the receiver's
                       Retry-After (429/503) when that is longer
    past max age       a failed attempt whose retry would start later than max_age after the
                       episode closed abandons the delivery

On SIGTERM a delivery waiting for its next attempt hands its command back at once; its schedule
lives in the ledger, so whichever notifier claims it next waits out the rest of the backoff.
"""

from __future__ import annotations

import contextlib
import json
import logging
import signal
import threading
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from types import FrameType

import httpx

from app.bootstrap import Settings
from app.domain.report import build_report
from app.ledger import ClaimedCommand, ConcurrencyConflict, LeaseKeeper, LeaseLost, Ledger
from app.mes import (
    COMPLETED_EVENT,
    NOTIFIER_ROLE,
    CallbackAbandoned,
    CallbackAttemptFailed,
    CallbackDelivered,
    CallbackEvent,
    CallbackHistory,
    Delivery,
    allowed_hosts,
    attempt_key,
    callback_body,
    callback_stream,
    host_allowed,
    next_delay,
    parse_retry_after,
    read_history,
)
from app.observability import log_context
from app.service import EpisodeService
from app.workers.runner import HeartbeatPublisher

logger = logging.getLogger(__name__)

Clock = Callable[[], datetime]
_BODY_SNIPPET = 200     # bytes of a refusal's body kept in the ledger (it is stored forever)
_WAIT_SLICE_S = 0.25    # how often a waiting delivery looks at stop and at its lease


@dataclass(frozen=True)
class CallbackPolicy:
    """Timeouts, backoff and limits of callback delivery."""

    timeout_s: float = 10.0
    backoff_base_s: float = 2.0
    backoff_max_s: float = 300.0
    max_age_s: float = 86400.0
    allowed: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.timeout_s <= 0 or self.max_age_s <= 0:
            raise ValueError("callback timeout and max age must be positive")
        next_delay(1, self.backoff_base_s, self.backoff_max_s)   # validates base and cap

    @classmethod
    def from_settings(cls, settings: Settings) -> CallbackPolicy:
        """The policy configured by FRAME_CALLBACK_* settings."""
        return cls(settings.callback_timeout_s, settings.callback_backoff_base_s,
                   settings.callback_backoff_max_s, settings.callback_max_age_s,
                   allowed_hosts(settings.callback_allowed_hosts))


@dataclass(frozen=True)
class _Answer:
    status_code: int | None
    error: str | None
    retry_after_s: float | None


class Notifier:
    """Claims `notifier` commands and delivers each callback until acknowledged or given up."""

    role = NOTIFIER_ROLE

    def __init__(self, worker_id: str, ledger: Ledger, service: EpisodeService,
                 policy: CallbackPolicy, *, lease_seconds: float = 15.0,
                 poll_seconds: float = 0.5, concurrency: int = 8,
                 transport: httpx.BaseTransport | None = None,
                 clock: Clock | None = None, heartbeat_seconds: float = 5.0) -> None:
        if concurrency < 1:
            raise ValueError("concurrency must be at least 1")
        self.worker_id, self.ledger, self.service, self.policy = (
            worker_id, ledger, service, policy)
        self.lease_seconds, self.poll_seconds = lease_seconds, poll_seconds
        self.concurrency, self.heartbeat_seconds = concurrency, heartbeat_seconds
        self.stop = threading.Event()
        self.completed = 0
        self._clock: Clock = clock or (lambda: datetime.now(UTC))
        self._lock = threading.Lock()
        self._flights: dict[str, threading.Thread] = {}
        self._client = httpx.Client(transport=transport, timeout=policy.timeout_s,
                                    follow_redirects=False,
                                    headers={"user-agent": "frame-notifier/1"})

    def close(self) -> None:
        """Release the HTTP connection pool."""
        self._client.close()

    def install_signal_handlers(self) -> None:
        """Hand waiting deliveries back and exit on SIGTERM or SIGINT."""
        def _stop(signum: int, frame: FrameType | None) -> None:
            logger.info("%s: signal %d, stopping", self.worker_id, signum)
            self.stop.set()
        signal.signal(signal.SIGTERM, _stop)
        signal.signal(signal.SIGINT, _stop)

    # ---- loops --------------------------------------------------------------------------------

    def run(self) -> None:
        """Claim deliveries and run up to `concurrency` of them at once until `stop` is set,
        heartbeating the worker row so /readyz and /metrics see the notifier."""
        with HeartbeatPublisher(self.ledger, self.role, self.worker_id, self.heartbeat_seconds,
                                lambda: (self.completed, None)):
            self._run()

    def _run(self) -> None:
        while not self.stop.is_set():
            with self._lock:
                for token in [t for t, th in self._flights.items() if not th.is_alive()]:
                    del self._flights[token]
                busy = len(self._flights) >= self.concurrency
            if busy:
                self.stop.wait(self.poll_seconds)
                continue
            try:
                claimed = self.ledger.claim(self.role, self.worker_id, self.lease_seconds)
                if claimed is None:
                    self.ledger.wait_for_commands(self.role, self.poll_seconds)
                    continue
            except Exception:
                logger.exception("%s: claiming failed; retrying", self.worker_id)
                self.stop.wait(self.poll_seconds)
                continue
            thread = threading.Thread(target=self.deliver, args=(claimed,), daemon=True,
                                      name=f"deliver-{claimed.command_id}")
            with self._lock:
                self._flights[claimed.lease_token] = thread
            thread.start()
        with self._lock:
            threads = list(self._flights.values())
        for thread in threads:
            thread.join()

    def run_once(self) -> bool:
        """Claim one delivery and carry it through to its end here; False when there was none."""
        if not self.ledger.has_claimable(self.role):   # a read, so an idle step takes no lock
            return False
        claimed = self.ledger.claim(self.role, self.worker_id, self.lease_seconds)
        if claimed is None:
            return False
        self.deliver(claimed)
        return True

    def deliver(self, claimed: ClaimedCommand) -> str:
        """Deliver one claimed callback; returns delivered, abandoned, released or lost."""
        with log_context(episode_id=claimed.payload.get("episode_id"),
                         command_id=claimed.command_id, worker_id=self.worker_id,
                         role=self.role), LeaseKeeper(self.ledger, claimed,
                                                      self.lease_seconds) as keeper:
            try:
                result = self._deliver(claimed, Delivery.model_validate(claimed.payload), keeper)
            except LeaseLost:
                logger.warning("%s: %s was taken over", self.worker_id, claimed.command_id)
                return "lost"
            except Exception as exc:
                # Ledger unreachable, episode unreadable: hand the command back after a pause
                # (its lease would expire anyway) so this or another notifier tries again.
                logger.exception("%s: delivering %s failed", self.worker_id, claimed.command_id)
                self.stop.wait(self.poll_seconds)
                return self._release(claimed, keeper, f"{type(exc).__name__}: {exc}")
        if result in ("delivered", "abandoned"):
            with self._lock:
                self.completed += 1
        return result

    # ---- one delivery -------------------------------------------------------------------------

    def _deliver(self, claimed: ClaimedCommand, delivery: Delivery, keeper: LeaseKeeper) -> str:
        episode = self.service.read(delivery.episode_id)
        closed_at = next((r.recorded_at for r in episode.recorded if r.type == "EpisodeClosed"),
                         None)
        if closed_at is None:
            raise ValueError(f"episode {delivery.episode_id} has a callback but is not closed")
        report = build_report(self.service.catalog.index(delivery.specification),
                              episode.events, {})
        content = json.dumps(callback_body(delivery, report, closed_at), sort_keys=True,
                             separators=(",", ":")).encode()
        deadline = closed_at + timedelta(seconds=self.policy.max_age_s)
        while True:
            history = read_history(self.ledger, delivery.episode_id)
            if history.state != "pending":
                # Finished by an earlier holder whose completion did not land: just complete.
                with contextlib.suppress(LeaseLost):     # or it did land: done either way
                    self.ledger.append(callback_stream(delivery.episode_id), history.version,
                                       [], complete=(claimed.command_id, claimed.lease_token))
                return history.state
            due = history.next_due
            if due is not None and not self._wait_until(due, keeper):
                return self._release(claimed, keeper, "notifier stopped during backoff")
            if self.stop.is_set():
                return self._release(claimed, keeper, "notifier stopped")
            attempt = history.made + 1
            if not host_allowed(delivery.url, self.policy.allowed):
                refused = CallbackAbandoned(
                    delivery_id=delivery.delivery_id, attempt=history.made, url=delivery.url,
                    attempted_at=None, status_code=None, error=None,
                    reason="the callback host is not in callback_allowed_hosts")
                if self._record(claimed, history, refused, final=True):
                    return "abandoned"
                continue
            # The fence: never POST on a lease another notifier may already hold.
            self.ledger.heartbeat(claimed.command_id, claimed.lease_token, self.lease_seconds)
            started = self._clock()
            answer = self._post(delivery, content, attempt)
            done = self._outcome(delivery, attempt, started, answer, deadline)
            logger.info("%s: %s attempt %d: %s", self.worker_id, delivery.delivery_id, attempt,
                        done.type_name())
            if isinstance(done, CallbackDelivered):
                self._record_delivered(claimed, history, done)
                return "delivered"
            final = isinstance(done, CallbackAbandoned)
            if self._record(claimed, history, done, final=final) and final:
                return "abandoned"

    def _outcome(self, delivery: Delivery, attempt: int, started: datetime, answer: _Answer,
                 deadline: datetime) -> CallbackEvent:
        did, url, at = delivery.delivery_id, delivery.url, started.isoformat()
        code = answer.status_code
        if code is not None and 200 <= code < 300:
            return CallbackDelivered(delivery_id=did, attempt=attempt, url=url, attempted_at=at,
                                     status_code=code)
        error = answer.error or f"HTTP {code}"
        reason = None
        if code == 410:
            reason = "the receiver answered 410 Gone"
        delay = next_delay(attempt, self.policy.backoff_base_s, self.policy.backoff_max_s,
                           answer.retry_after_s)
        if reason is None and self._clock() + timedelta(seconds=delay) > deadline:
            reason = (f"not acknowledged within {self.policy.max_age_s:g} s of the episode "
                      "closing")
        if reason is not None:
            return CallbackAbandoned(delivery_id=did, attempt=attempt, url=url, attempted_at=at,
                                     status_code=code, error=error, reason=reason)
        return CallbackAttemptFailed(delivery_id=did, attempt=attempt, url=url, attempted_at=at,
                                     status_code=code, error=error, next_attempt_in_s=delay)

    def _post(self, delivery: Delivery, content: bytes, attempt: int) -> _Answer:
        headers = {"content-type": "application/json", "idempotency-key": delivery.delivery_id,
                   "x-frame-delivery": str(attempt), "x-frame-event": COMPLETED_EVENT}
        try:
            with self._client.stream("POST", delivery.url, content=content,
                                     headers=headers) as response:
                code = response.status_code
                if 200 <= code < 300:
                    return _Answer(code, None, None)
                snippet = b""
                for chunk in response.iter_bytes():
                    snippet += chunk
                    if len(snippet) >= _BODY_SNIPPET:
                        break
                location = response.headers.get("location")
                retry_after = (parse_retry_after(response.headers.get("retry-after"),
                                                 self._clock())
                               if code in (429, 503) else None)
        except Exception as exc:  # any failure to get an answer is a failed attempt
            return _Answer(None, f"{type(exc).__name__}: {exc}"[:500], None)
        error = f"HTTP {code} {response.reason_phrase}".strip()
        if location and 300 <= code < 400:
            error += f"; redirect to {location[:200]} not followed"
        text = snippet[:_BODY_SNIPPET].decode("utf-8", "replace").strip()
        if text:
            error += f": {text}"
        return _Answer(code, error, retry_after)

    def _record(self, claimed: ClaimedCommand, history: CallbackHistory, event: CallbackEvent,
                *, final: bool) -> bool:
        """Append an attempt (completing the command if `final`); False if another writer
        got there first."""
        if isinstance(event, CallbackAbandoned) and event.attempted_at is None:
            key = f"{event.delivery_id}:abandoned"     # given up without a POST of its own
        else:
            key = attempt_key(event.delivery_id, event.attempt)
        try:
            result = self.ledger.append(
                callback_stream(history.episode_id), history.version, [event.new_event(key)],
                complete=(claimed.command_id, claimed.lease_token) if final else None)
        except ConcurrencyConflict:
            # Someone else wrote this stream: the next turn re-reads it and the fence decides.
            logger.warning("%s: %s: concurrent attempt recorded", self.worker_id,
                           event.delivery_id)
            return False
        return not result.already_appended

    def _record_delivered(self, claimed: ClaimedCommand, history: CallbackHistory,
                          event: CallbackDelivered) -> None:
        stream = callback_stream(history.episode_id)
        key = attempt_key(event.delivery_id, event.attempt)
        try:
            self.ledger.append(stream, history.version, [event.new_event(key)],
                               complete=(claimed.command_id, claimed.lease_token))
        except LeaseLost:
            # The MES has it, but our lease ran out: record the fact anyway, so the notifier
            # now holding the command sees it and completes instead of delivering again.
            logger.warning("%s: %s delivered after losing the lease", self.worker_id, key)
            try:
                self.ledger.append(stream, history.version, [event.new_event(key)])
            except Exception:
                logger.exception("%s: could not record %s", self.worker_id, key)
            raise

    def _wait_until(self, due: datetime, keeper: LeaseKeeper) -> bool:
        """Sleep until `due` unless stopped or the lease is lost; True when it is time."""
        while not (self.stop.is_set() or keeper.lost.is_set()):
            remaining = (due - self._clock()).total_seconds()
            if remaining <= 0:
                return True
            self.stop.wait(min(remaining, _WAIT_SLICE_S))
        return False

    def _release(self, claimed: ClaimedCommand, keeper: LeaseKeeper, why: str) -> str:
        if keeper.lost.is_set():
            return "lost"
        try:
            self.ledger.fail(claimed.command_id, claimed.lease_token, why)
        except LeaseLost:
            return "lost"
        except Exception:
            logger.exception("%s: could not hand %s back; its lease will expire",
                             self.worker_id, claimed.command_id)
        return "released"
