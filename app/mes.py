"""MES callbacks: the delivery command, its attempt history in the ledger, and what is POSTed.

A work order may name a `callback_url`. When its episode closes, the episode service enqueues a
`DeliverCallback` command for the `notifier` role in the same transaction as `EpisodeClosed`
(the ledger's transactional outbox), so a closed episode can never lose its callback. The
notifier records every attempt as an event in the stream `callback-<episode_id>`: that stream is
both the audit trail the API shows and the notifier's memory, so a notifier that dies mid-backoff
is replaced by one that continues the attempt count and the schedule, and never delivers again
once a `CallbackDelivered` is recorded.

Delivery is at least once: the body is identical on every attempt and carries the delivery id,
which is also sent as `Idempotency-Key`, so the MES de-duplicates. The domain knows nothing of
callbacks; this module is the boundary shared by the notifier worker and the API routes.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from email.utils import parsedate_to_datetime
from typing import Any, ClassVar, Literal
from urllib.parse import urlsplit

from pydantic import BaseModel, ConfigDict

from app.domain.episode import events as ev
from app.ledger import Ledger, NewCommand, NewEvent, RecordedEvent

NOTIFIER_ROLE = "notifier"
DELIVER_CALLBACK = "DeliverCallback"
CALLBACK_PREFIX = "callback-"
COMPLETED_EVENT = "inspection.completed"

DeliveryState = Literal["pending", "delivered", "abandoned"]


def callback_stream(episode_id: str) -> str:
    """The ledger stream holding an episode's callback attempts."""
    return CALLBACK_PREFIX + episode_id


def delivery_id_for(episode_id: str) -> str:
    """The delivery (and command) id of an episode's callback: one per episode, deterministic."""
    return f"{episode_id}:callback"


def report_url_for(public_base_url: str, episode_id: str) -> str:
    """The absolute URL of an episode's report, as the MES reaches this API."""
    return f"{public_base_url.rstrip('/')}/v1/episodes/{episode_id}/report"


# ---- the command -------------------------------------------------------------------------------


class Delivery(BaseModel):
    """What a `DeliverCallback` command carries: everything known when the episode closed."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    delivery_id: str
    episode_id: str
    order_id: str
    url: str
    outcome: Literal["PASS", "NO-PASS", "UNRESOLVED"]
    sorted_to: str | None
    report_url: str
    specification: str


def deliver_callback(order: ev.WorkOrderAccepted, closed: ev.EpisodeClosed,
                     public_base_url: str) -> NewCommand:
    """The notifier command that a closing episode with a callback URL enqueues."""
    if not order.callback_url:
        raise ValueError(f"order '{order.order_id}' has no callback_url")
    delivery = Delivery(
        delivery_id=delivery_id_for(order.episode_id), episode_id=order.episode_id,
        order_id=order.order_id, url=order.callback_url, outcome=closed.outcome,
        sorted_to=closed.sorted_to, report_url=report_url_for(public_base_url, order.episode_id),
        specification=order.specification)
    return NewCommand(delivery.delivery_id, callback_stream(order.episode_id), NOTIFIER_ROLE,
                      DELIVER_CALLBACK, delivery.model_dump(mode="json"))


def callback_body(delivery: Delivery, report: dict[str, Any],
                  completed_at: datetime) -> dict[str, Any]:
    """The JSON POSTed to the MES: the same bytes on every attempt of one delivery."""
    verdict = report.get("verdict")
    spec = report.get("specification") or {}
    return {
        "event": COMPLETED_EVENT,
        "delivery_id": delivery.delivery_id,
        "order_id": delivery.order_id,
        "episode_id": delivery.episode_id,
        "outcome": delivery.outcome,
        "sorted_to": delivery.sorted_to,
        "verdict": None if verdict is None else {
            "verdict": verdict["verdict"], "rule": verdict["rule"],
            "authorized_by": verdict["authorized_by"],
            "nonconforming": list(verdict.get("nonconforming", [])),
        },
        "unresolved_reason": report.get("unresolved_reason"),
        "specification": delivery.specification,
        "specification_id": spec.get("id"),
        "part_serial": report.get("part_serial"),
        "report_url": delivery.report_url,
        "completed_at": completed_at.astimezone(UTC).isoformat(),
    }


# ---- attempt events ----------------------------------------------------------------------------


class CallbackEvent(BaseModel):
    """Base of the events in a `callback-<episode>` stream (not episode events: no decisions)."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    schema_version: ClassVar[int] = 1
    delivery_id: str
    attempt: int            # POSTs made so far, this one included
    url: str

    @classmethod
    def type_name(cls) -> str:
        """The stable type name stored in the ledger."""
        return cls.__name__

    def new_event(self, key: str) -> NewEvent:
        """This event ready to append, idempotent on `key` within its stream."""
        return NewEvent(self.type_name(), self.model_dump(mode="json"), self.schema_version, key)


class CallbackAttemptFailed(CallbackEvent):
    """One POST that was not acknowledged; another follows after `next_attempt_in_s`."""

    attempted_at: str
    status_code: int | None
    error: str
    next_attempt_in_s: float


class CallbackDelivered(CallbackEvent):
    """The MES acknowledged the delivery with a 2xx; nothing is sent after this."""

    attempted_at: str
    status_code: int


class CallbackAbandoned(CallbackEvent):
    """The delivery is given up: the receiver answered 410 Gone, the callback outlived its
    maximum age, or its host is no longer allowed. `attempt` counts the POSTs made."""

    attempted_at: str | None
    status_code: int | None
    error: str | None
    reason: str


CALLBACK_EVENTS: dict[str, type[CallbackEvent]] = {
    c.type_name(): c for c in (CallbackAttemptFailed, CallbackDelivered, CallbackAbandoned)}


def attempt_key(delivery_id: str, attempt: int) -> str:
    """Idempotency key of an attempt's event: two notifiers cannot both record attempt n."""
    return f"{delivery_id}:attempt:{attempt}"


@dataclass(frozen=True)
class RecordedAttempt:
    """A callback event as stored, with where and when."""

    event: CallbackEvent
    position: int
    recorded_at: datetime


@dataclass(frozen=True)
class CallbackHistory:
    """The attempts of one delivery read back from the ledger."""

    episode_id: str
    version: int
    attempts: tuple[RecordedAttempt, ...]

    @property
    def state(self) -> DeliveryState:
        """pending until a CallbackDelivered or CallbackAbandoned is recorded."""
        last = self.attempts[-1].event if self.attempts else None
        if isinstance(last, CallbackDelivered):
            return "delivered"
        if isinstance(last, CallbackAbandoned):
            return "abandoned"
        return "pending"

    @property
    def made(self) -> int:
        """POSTs made so far."""
        return self.attempts[-1].event.attempt if self.attempts else 0

    @property
    def next_due(self) -> datetime | None:
        """When the next attempt may start (None: at once, or never if finished)."""
        if not self.attempts or not isinstance(self.attempts[-1].event, CallbackAttemptFailed):
            return None
        last = self.attempts[-1]
        assert isinstance(last.event, CallbackAttemptFailed)
        return last.recorded_at + timedelta(seconds=last.event.next_attempt_in_s)


def parse_callback_event(recorded: RecordedEvent) -> CallbackEvent:
    """A typed callback event from its stored form."""
    cls = CALLBACK_EVENTS.get(recorded.type)
    if cls is None or recorded.schema_version > cls.schema_version:
        raise ValueError(f"stream {recorded.stream_id} holds an unknown event "
                         f"'{recorded.type}' v{recorded.schema_version}")
    return cls.model_validate(recorded.payload)


def read_history(ledger: Ledger, episode_id: str) -> CallbackHistory:
    """The callback attempts of an episode, oldest first."""
    recorded = ledger.read_stream(callback_stream(episode_id))
    attempts = tuple(RecordedAttempt(parse_callback_event(r), r.position, r.recorded_at)
                     for r in recorded)
    return CallbackHistory(episode_id, recorded[-1].version if recorded else 0, attempts)


# ---- schedule and policy -----------------------------------------------------------------------


def next_delay(attempt: int, base_s: float, cap_s: float,
               retry_after_s: float | None = None) -> float:
    """Seconds to wait after failed attempt `attempt` (1-based): base * 2**(attempt-1), capped.

    A receiver's Retry-After only lengthens the wait (never retry before it asks), and the cap
    bounds both, so a hostile or confused header cannot park a delivery for days.
    """
    if attempt < 1:
        raise ValueError(f"attempt must be >= 1, got {attempt}")
    if base_s <= 0 or cap_s < base_s:
        raise ValueError(f"backoff needs 0 < base ({base_s}) <= cap ({cap_s})")
    exponent = min(attempt - 1, 62)    # 2**62 * base is past any cap; avoids float overflow
    delay = min(base_s * 2.0 ** exponent, cap_s)
    if retry_after_s is not None and retry_after_s > delay:
        delay = min(retry_after_s, cap_s)
    return delay


def parse_retry_after(value: str | None, now: datetime) -> float | None:
    """Seconds a Retry-After header asks for (delta-seconds or an HTTP date); None if absent
    or unreadable."""
    if not value:
        return None
    value = value.strip()
    if value.isdigit():
        return float(value)
    try:
        when = parsedate_to_datetime(value)
    except (TypeError, ValueError, IndexError):
        return None
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    return max(0.0, (when - now).total_seconds())


def allowed_hosts(setting: str) -> tuple[str, ...]:
    """The callback host allow-list from its comma-separated setting (empty: any host)."""
    return tuple(h.strip().lower().rstrip(".") for h in setting.split(",") if h.strip())


def host_allowed(url: str, allowed: tuple[str, ...]) -> bool:
    """True when the URL's host is on the allow-list (`*.example.com` allows its subdomains)."""
    if not allowed:
        return True
    host = (urlsplit(url).hostname or "").lower().rstrip(".")
    for entry in allowed:
        if entry.startswith("*."):
            if host.endswith(entry[1:]) and len(host) > len(entry) - 1:
                return True
        elif host == entry:
            return True
    return False
