"""Walking the ledger to prove it unaltered: positions, hash chain, stream versions and blobs."""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Iterator, Mapping
from typing import Any

from app.ledger.blobs import BlobStore
from app.ledger.canonical import GENESIS_HASH, event_hash, parse_utc_iso
from app.ledger.errors import BlobCorrupted, BlobNotFound
from app.ledger.records import Problem, VerificationReport

_HEX64 = re.compile(r"[0-9a-fA-F]{64}")


def blob_references(payload: Any) -> Iterator[str]:
    """Hashes a payload cites: values of keys ending in `_sha256` that are 64-hex strings."""
    if isinstance(payload, dict):
        for key, value in payload.items():
            if key.endswith("_sha256") and isinstance(value, str) and _HEX64.fullmatch(value):
                yield value.lower()
            else:
                yield from blob_references(value)
    elif isinstance(payload, list):
        for item in payload:
            yield from blob_references(item)


class ChainWalker:
    """Checks stored event rows one at a time, in position order."""

    def __init__(self) -> None:
        self.problems: list[Problem] = []
        self.events_checked = 0
        self.head_position = 0
        self.head_hash = GENESIS_HASH
        self.blob_refs: dict[str, int] = {}
        self._versions: dict[str, int] = {}

    def check(self, row: Mapping[Any, Any]) -> None:
        """Check one stored row against its predecessor."""
        position = int(row["position"])
        where = (
            f"event at position {position} (stream {row['stream_id']}, version {row['version']})"
        )
        expected = self.head_position + 1
        if position != expected:
            missing = f"{expected}" if position == expected + 1 else f"{expected}..{position - 1}"
            self._add(expected, "position_gap", f"positions {missing} missing before {where}")
        if row["prev_hash"] != self.head_hash:
            self._add(
                position,
                "chain_broken",
                f"{where}: prev_hash does not match the hash of the event before it "
                f"(position {self.head_position}): a row was inserted, deleted or reordered",
            )
        payload = self._check_content(row, position, where)
        last_version = self._versions.get(row["stream_id"], 0)
        if int(row["version"]) != last_version + 1:
            self._add(
                position,
                "version_gap",
                f"{where}: follows version {last_version} of its stream",
            )
        self._versions[row["stream_id"]] = int(row["version"])
        for sha in blob_references(payload):
            self.blob_refs.setdefault(sha, position)
        self.events_checked += 1
        self.head_position = position
        self.head_hash = str(row["hash"])

    def _check_content(self, row: Mapping[Any, Any], position: int, where: str) -> Any:
        try:
            payload = json.loads(row["payload"])
            recomputed = event_hash(
                position=position,
                stream_id=row["stream_id"],
                version=int(row["version"]),
                type=row["type"],
                schema_version=int(row["schema_version"]),
                payload=payload,
                recorded_at=parse_utc_iso(row["recorded_at"]),
                idempotency_key=row["idempotency_key"],
                prev_hash=row["prev_hash"],
            )
        except ValueError as exc:
            self._add(position, "unreadable", f"{where}: stored content cannot be read ({exc})")
            return None
        if recomputed != row["hash"]:
            self._add(position, "hash_mismatch", f"{where}: content hash mismatch")
        return payload

    def _add(self, position: int | None, kind: str, message: str) -> None:
        self.problems.append(Problem(position, kind, message))


def check_blobs(store: BlobStore, refs: Mapping[str, int]) -> tuple[int, list[Problem]]:
    """Re-hash every stored blob and look up every referenced one; return (checked, problems)."""
    problems: list[Problem] = []
    checked = 0
    for sha in sorted(refs, key=refs.__getitem__):
        if not store.exists(sha):
            problems.append(
                Problem(
                    refs[sha],
                    "blob_missing",
                    f"blob {sha} referenced by the event at position {refs[sha]} is missing",
                )
            )
    for sha in _ordered(store.iter_hashes(), refs):
        checked += 1
        try:
            store.get(sha)
        except BlobCorrupted as exc:
            cited = f"referenced by the event at position {refs[sha]}" if sha in refs else "unused"
            problems.append(
                Problem(
                    refs.get(sha),
                    "blob_altered",
                    f"blob {sha} ({cited}) is altered: its content hashes to {exc.actual}",
                )
            )
        except BlobNotFound:
            continue  # removed while we walked; reported above when an event cites it
    return checked, problems


def _ordered(hashes: Iterable[str], refs: Mapping[str, int]) -> list[str]:
    # Blobs cited earliest come first, so the first problem names the first bad position.
    return sorted(hashes, key=lambda sha: (refs.get(sha, float("inf")), sha))


def report(walker: ChainWalker, blob_checks: tuple[int, list[Problem]]) -> VerificationReport:
    """Assemble the report of a finished walk."""
    checked, blob_problems = blob_checks
    return VerificationReport(
        events_checked=walker.events_checked,
        blobs_checked=checked,
        problems=tuple(walker.problems + blob_problems),
        head_position=walker.head_position,
        head_hash=walker.head_hash,
    )
