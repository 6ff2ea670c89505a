"""Measurements that say what bounds the ledger's figures, taken beside them in the same run.

An append's time splits roughly into the database's commit (the raw single insert + commit
measures that floor), one round trip per SQL statement it sends (counted with a SQLAlchemy
cursor listener; `SELECT 1` times one round trip), a pool checkout (with `pool_pre_ping` on
PostgreSQL that is one more round trip), the hash chaining and canonical JSON done per event
while the write lock is held, and SQLAlchemy's own statement building. Replay splits into the
raw paged read and decoding each row (JSON payload, timestamp, the record object).
"""

from __future__ import annotations

import json
import statistics
import time
from collections.abc import Callable
from typing import Any

from sqlalchemy import event

from app.ledger import Ledger
from app.ledger.canonical import canonical_json, event_hash, parse_utc_iso, utc_iso
from bench.ledger.workload import Writer, evidence_payload

SAMPLES = 300


def statements_per_append(writer: Writer, appends: int = 50) -> float:
    """Mean SQL statements a one-event append sends, as SQLAlchemy hands them to the driver."""
    count = 0

    def counted(*_args: Any) -> None:
        nonlocal count
        count += 1

    event.listen(writer.ledger.engine, "before_cursor_execute", counted)
    try:
        writer.single(appends)
    finally:
        event.remove(writer.ledger.engine, "before_cursor_execute", counted)
    return count / appends


def checkout_seconds(ledger: Ledger, samples: int = SAMPLES) -> float:
    """Median seconds to take a pooled connection and give it back (pre-ping included)."""
    def once() -> None:
        with ledger.engine.connect():
            pass
    return _median_of(once, samples)


def chaining_seconds(samples: int = SAMPLES) -> float:
    """Median CPU seconds per event of what append does to it: canonical JSON, re-parse, hash."""
    moment = parse_utc_iso("2030-01-01T12:00:00.000000+00:00")
    payloads = [evidence_payload(i) for i in range(samples)]
    seconds = []
    for i, payload in enumerate(payloads):
        start = time.perf_counter()
        body = json.loads(canonical_json(payload))
        event_hash(position=i + 1, stream_id="single-1", version=i + 1, type="EvidenceAdmitted",
                   schema_version=1, payload=body, recorded_at=moment, idempotency_key=None,
                   prev_hash="0" * 64)
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds)


def decoding_seconds(samples: int = SAMPLES) -> float:
    """Median CPU seconds per row of what a read does to it: parse the payload and timestamp."""
    stored = [(canonical_json(evidence_payload(i)),
               utc_iso(parse_utc_iso("2030-01-01T12:00:00.000000+00:00")))
              for i in range(samples)]
    seconds = []
    for payload, recorded_at in stored:
        start = time.perf_counter()
        json.loads(payload)
        parse_utc_iso(recorded_at)
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds)


def _median_of(action: Callable[[], None], samples: int) -> float:
    seconds = []
    for _ in range(samples):
        start = time.perf_counter()
        action()
        seconds.append(time.perf_counter() - start)
    return statistics.median(seconds)
