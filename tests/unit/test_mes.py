"""MES callbacks: the backoff schedule, Retry-After, the host allow-list, the command, the body."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta
from email.utils import format_datetime
from typing import Any

import pytest

from app.domain.episode import events as ev
from app.mes import (
    CallbackAbandoned,
    CallbackAttemptFailed,
    CallbackDelivered,
    CallbackHistory,
    Delivery,
    RecordedAttempt,
    allowed_hosts,
    callback_body,
    deliver_callback,
    host_allowed,
    next_delay,
    parse_retry_after,
)

T0 = datetime(2026, 3, 2, 8, 0, 0, tzinfo=UTC)


def order(callback_url: str | None = "https://mes.plant.example/cb") -> ev.WorkOrderAccepted:
    return ev.WorkOrderAccepted(
        episode_id="e-1", order_id="WO-7", specification="ab" * 32, specification_id="cube-l1",
        instruction="check it", part_serial="P-7", callback_url=callback_url)


def test_backoff_doubles_from_the_base_until_the_cap() -> None:
    delays = [next_delay(n, 2.0, 300.0) for n in range(1, 11)]
    assert delays == [2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 300.0, 300.0]
    assert next_delay(10_000, 2.0, 300.0) == 300.0, "no overflow on a very long outage"


def test_retry_after_only_lengthens_the_wait_and_stays_under_the_cap() -> None:
    assert next_delay(1, 2.0, 300.0, retry_after_s=30.0) == 30.0
    assert next_delay(5, 2.0, 300.0, retry_after_s=1.0) == 32.0
    assert next_delay(1, 2.0, 300.0, retry_after_s=86400.0) == 300.0


@pytest.mark.parametrize(("attempt", "base", "cap"), [(0, 2.0, 300.0), (1, 0.0, 300.0),
                                                      (1, 10.0, 5.0)])
def test_backoff_rejects_a_meaningless_schedule(attempt: int, base: float, cap: float) -> None:
    with pytest.raises(ValueError):
        next_delay(attempt, base, cap)


def test_retry_after_reads_seconds_and_http_dates() -> None:
    assert parse_retry_after("120", T0) == 120.0
    assert parse_retry_after(format_datetime(T0 + timedelta(seconds=45), usegmt=True), T0) == 45.0
    assert parse_retry_after(format_datetime(T0 - timedelta(hours=1), usegmt=True), T0) == 0.0
    assert parse_retry_after("soon", T0) is None
    assert parse_retry_after("", T0) is None and parse_retry_after(None, T0) is None


def test_the_host_allow_list_matches_exact_hosts_and_wildcard_subdomains() -> None:
    allowed = allowed_hosts(" MES.plant.example , *.cells.example,, ")
    assert allowed == ("mes.plant.example", "*.cells.example")
    assert host_allowed("https://mes.plant.example:8443/cb", allowed)
    assert host_allowed("http://Line-4.Cells.Example/cb", allowed)
    assert not host_allowed("http://cells.example/cb", allowed)
    assert not host_allowed("http://evilcells.example/cb", allowed)
    assert not host_allowed("http://mes.plant.example.evil.test/cb", allowed)
    assert not host_allowed("http://127.0.0.1/cb", allowed)
    assert host_allowed("http://127.0.0.1/cb", allowed_hosts(""))


def test_a_closing_order_with_a_callback_enqueues_one_delivery_for_the_notifier() -> None:
    cmd = deliver_callback(order(), ev.EpisodeClosed(outcome="NO-PASS", sorted_to="reject"),
                           "https://frame.plant.example/")
    assert (cmd.command_id, cmd.stream_id, cmd.role, cmd.type) == (
        "e-1:callback", "callback-e-1", "notifier", "DeliverCallback")
    assert Delivery.model_validate(cmd.payload) == Delivery(
        delivery_id="e-1:callback", episode_id="e-1", order_id="WO-7",
        url="https://mes.plant.example/cb", outcome="NO-PASS", sorted_to="reject",
        report_url="https://frame.plant.example/v1/episodes/e-1/report",
        specification="ab" * 32)
    with pytest.raises(ValueError, match="no callback_url"):
        deliver_callback(order(None), ev.EpisodeClosed(outcome="PASS", sorted_to="accept"), "")


def _delivery(outcome: str = "NO-PASS") -> Delivery:
    cmd = deliver_callback(order(), ev.EpisodeClosed(outcome=outcome, sorted_to="reject"),
                           "http://frame:8000")
    return Delivery.model_validate(cmd.payload)


def test_the_body_carries_the_outcome_verdict_and_report_link() -> None:
    report: dict[str, Any] = {
        "part_serial": "P-7", "unresolved_reason": None,
        "specification": {"id": "cube-l1", "revision": "ab" * 32, "title": "Cube"},
        "verdict": {"verdict": "NO-PASS", "rule": "all requirements conform",
                    "nonconforming": ["H4-DIA"], "authorized_by": "deterministic-evaluator"}}
    closed_at = datetime(2026, 3, 2, 9, 30, tzinfo=UTC) + timedelta(microseconds=5)
    assert callback_body(_delivery(), report, closed_at) == {
        "event": "inspection.completed", "delivery_id": "e-1:callback", "order_id": "WO-7",
        "episode_id": "e-1", "outcome": "NO-PASS", "sorted_to": "reject",
        "verdict": {"verdict": "NO-PASS", "rule": "all requirements conform",
                    "authorized_by": "deterministic-evaluator", "nonconforming": ["H4-DIA"]},
        "unresolved_reason": None, "specification": "ab" * 32, "specification_id": "cube-l1",
        "part_serial": "P-7", "report_url": "http://frame:8000/v1/episodes/e-1/report",
        "completed_at": "2026-03-02T09:30:00.000005+00:00"}


def test_an_unresolved_body_has_no_verdict_but_says_why() -> None:
    report = {"part_serial": "P-7", "unresolved_reason": "look budget exhausted",
              "specification": {"id": "cube-l1"}, "verdict": None}
    body = callback_body(_delivery("UNRESOLVED"), report, T0)
    assert body["verdict"] is None and body["outcome"] == "UNRESOLVED"
    assert body["unresolved_reason"] == "look budget exhausted"


def _failed(n: int, wait: float) -> CallbackAttemptFailed:
    return CallbackAttemptFailed(delivery_id="e-1:callback", attempt=n, url="http://m/",
                                 attempted_at=T0.isoformat(), status_code=503, error="HTTP 503",
                                 next_attempt_in_s=wait)


def test_the_history_tells_the_state_the_count_and_when_to_try_next() -> None:
    empty = CallbackHistory("e-1", 0, ())
    assert (empty.state, empty.made, empty.next_due) == ("pending", 0, None)
    one = CallbackHistory("e-1", 1, (RecordedAttempt(_failed(1, 2.5), 10, T0),))
    assert (one.state, one.made, one.next_due) == ("pending", 1, T0 + timedelta(seconds=2.5))
    done = CallbackDelivered(delivery_id="e-1:callback", attempt=2, url="http://m/",
                             attempted_at=T0.isoformat(), status_code=204)
    delivered = CallbackHistory("e-1", 2, (*one.attempts, RecordedAttempt(done, 11, T0)))
    assert (delivered.state, delivered.made, delivered.next_due) == ("delivered", 2, None)
    gone = CallbackAbandoned(delivery_id="e-1:callback", attempt=2, url="http://m/",
                             attempted_at=T0.isoformat(), status_code=410, error="HTTP 410",
                             reason="the receiver answered 410 Gone")
    abandoned = CallbackHistory("e-1", 2, (*one.attempts, RecordedAttempt(gone, 11, T0)))
    assert (abandoned.state, abandoned.next_due) == ("abandoned", None)
