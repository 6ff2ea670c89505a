"""Canonical JSON, timestamps and the event hash: the byte-exact forms the hash chain covers.

An event's hash is the hex sha256 of the UTF-8 canonical JSON of the array
`[position, stream_id, version, type, schema_version, payload, recorded_at, idempotency_key,
prev_hash]`, where `recorded_at` is the UTC ISO-8601 string with microseconds
("2024-05-01T12:00:00.000001+00:00"). An auditor can recompute it with any JSON library that
sorts keys and writes no whitespace.
"""

from __future__ import annotations

import hashlib
import json
import math
from datetime import UTC, datetime
from typing import Any

GENESIS_HASH = "0" * 64


def canonical_json(value: Any) -> str:
    """Serialize a JSON-safe value canonically; raise ValueError naming what is not JSON-safe."""
    _check_json_safe(value, "payload")
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def _check_json_safe(value: Any, path: str) -> None:
    # json.dumps would accept tuples, int keys and NaN and then read back something else,
    # which would make a stored payload differ from what was hashed or returned.
    if value is None or isinstance(value, bool | int):
        return
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"{path} is {value!r}: JSON has no NaN or infinity")
        return
    if isinstance(value, str):
        _check_text(value, path)
        return
    if isinstance(value, list | tuple):
        for index, item in enumerate(value):
            _check_json_safe(item, f"{path}[{index}]")
        return
    if isinstance(value, dict):
        for key, item in value.items():
            if not isinstance(key, str):
                raise ValueError(f"{path} has a non-string key {key!r}")
            _check_text(key, f"{path} key {key!r}")
            _check_json_safe(item, f"{path}[{key!r}]")
        return
    raise ValueError(f"{path} is a {type(value).__name__}, which is not JSON-safe")


def _check_text(text: str, path: str) -> None:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise ValueError(f"{path} is not valid Unicode text: {exc.reason}") from None


def utc_iso(moment: datetime) -> str:
    """Format a tz-aware datetime as fixed-width UTC ISO-8601 with microseconds."""
    if moment.tzinfo is None or moment.utcoffset() is None:
        raise ValueError(f"timestamp {moment!r} is naive; the ledger needs tz-aware UTC")
    return moment.astimezone(UTC).isoformat(timespec="microseconds")


def parse_utc_iso(text: str) -> datetime:
    """Parse a timestamp written by `utc_iso` back into a tz-aware UTC datetime."""
    moment = datetime.fromisoformat(text)
    if moment.tzinfo is None:
        raise ValueError(f"stored timestamp {text!r} has no time zone")
    return moment.astimezone(UTC)


def event_hash(
    *,
    position: int,
    stream_id: str,
    version: int,
    type: str,
    schema_version: int,
    payload: Any,
    recorded_at: datetime,
    idempotency_key: str | None,
    prev_hash: str,
) -> str:
    """Return the hex sha256 that chains an event to its predecessor (see module docstring)."""
    body = canonical_json(
        [
            position,
            stream_id,
            version,
            type,
            schema_version,
            payload,
            utc_iso(recorded_at),
            idempotency_key,
            prev_hash,
        ]
    )
    return hashlib.sha256(body.encode("utf-8")).hexdigest()
