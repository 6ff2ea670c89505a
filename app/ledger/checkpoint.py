"""Signed ledger checkpoints: an auditor's Ed25519-signed copy of the chain head, kept off the box.

The hash chain alone proves only that the rows agree with one another. Whoever can write the
database can rewrite an event and recompute every later hash, or delete the newest events, and
`Ledger.verify` will still pass. A checkpoint closes both gaps: it is the head of a verified chain
(position, hash, the head event's recorded time), the time it was taken and the signer's key id,
signed with a private key that never enters the database. Verifying against it with the public
key proves that

- the checkpoint is the one the key holder signed (the signature covers the canonical JSON of
  every field but the signature, schema name included),
- the ledger was not truncated below the checkpoint's position,
- the event at that position still carries the signed hash, and
- the chain from genesis to that position verifies, so by the hash chain every earlier event is
  byte for byte what it was: a rewrite with recomputed hashes reaches a different hash there.

A checkpoint says nothing about events after it (take a new one to cover them), and it cannot
say which earlier position was rewritten, only that one was: the mismatch is reported at the
checkpoint's position. Keeping several checkpoints narrows that down.

The file is a small JSON document ("frame-checkpoint/1") whose timestamps are `canonical.utc_iso`
strings; the key files are PEM (PKCS8 private, SubjectPublicKeyInfo public) and a key id is the
first 16 hex digits of the sha256 of the 32-byte raw public key.

LedgerError
 +-- CheckpointError   a checkpoint or key file is unusable, or a head cannot be signed
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import json
import os
import re
from dataclasses import dataclass, replace
from datetime import datetime
from pathlib import Path
from typing import Any

from cryptography.exceptions import InvalidSignature
from cryptography.hazmat.primitives import serialization
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey, Ed25519PublicKey

from app.ledger.blobs import BlobStore
from app.ledger.canonical import canonical_json, parse_utc_iso, utc_iso
from app.ledger.errors import LedgerError
from app.ledger.records import Problem, VerificationReport
from app.ledger.store import Ledger

SCHEMA = "frame-checkpoint/1"
_FIELDS = ("schema", "position", "hash", "recorded_at", "taken_at", "key_id", "signature")
_HASH = re.compile(r"[0-9a-f]{64}")
_KEY_ID = re.compile(r"[0-9a-f]{16}")


class CheckpointError(LedgerError):
    """A checkpoint or key file cannot be used, or the ledger's head cannot be signed."""


@dataclass(frozen=True)
class Checkpoint:
    """A signed chain head: the event at `position` had `hash` when `key_id` signed it."""

    position: int
    hash: str
    recorded_at: datetime
    taken_at: datetime
    key_id: str
    signature: bytes

    def signed_fields(self) -> dict[str, Any]:
        """Every field the signature covers, in their stored (JSON) form."""
        return {
            "schema": SCHEMA,
            "position": self.position,
            "hash": self.hash,
            "recorded_at": utc_iso(self.recorded_at),
            "taken_at": utc_iso(self.taken_at),
            "key_id": self.key_id,
        }

    def signed_bytes(self) -> bytes:
        """The exact bytes signed: the canonical JSON of `signed_fields`."""
        return canonical_json(self.signed_fields()).encode("utf-8")

    def describe(self) -> str:
        """One line naming the head and the signer, for reports."""
        return (
            f"position {self.position} hash {self.hash} (recorded {utc_iso(self.recorded_at)}), "
            f"taken {utc_iso(self.taken_at)} with key {self.key_id}"
        )


# --- keys -----------------------------------------------------------------------------------


def key_id(public_key: Ed25519PublicKey) -> str:
    """The short id of a public key: the first 16 hex digits of the sha256 of its raw bytes."""
    raw = public_key.public_bytes(serialization.Encoding.Raw, serialization.PublicFormat.Raw)
    return hashlib.sha256(raw).hexdigest()[:16]


def generate_key_pair(private_path: Path, public_path: Path) -> str:
    """Write a new Ed25519 key pair (private file mode 0600); refuse to overwrite; return its id."""
    for path in (private_path, public_path):
        if path.exists():
            raise CheckpointError(f"{path} already exists; refusing to overwrite a key file")
    private_key = Ed25519PrivateKey.generate()
    private_pem = private_key.private_bytes(
        serialization.Encoding.PEM,
        serialization.PrivateFormat.PKCS8,
        serialization.NoEncryption(),
    )
    public_pem = private_key.public_key().public_bytes(
        serialization.Encoding.PEM, serialization.PublicFormat.SubjectPublicKeyInfo
    )
    # O_EXCL: a file created between the check above and here is not overwritten either.
    fd = os.open(private_path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "wb") as out:
        out.write(private_pem)
    with public_path.open("xb") as out:
        out.write(public_pem)
    return key_id(private_key.public_key())


def load_private_key(path: Path) -> Ed25519PrivateKey:
    """Read an unencrypted PKCS8 PEM Ed25519 private key."""
    try:
        key = serialization.load_pem_private_key(_read(path), password=None)
    except (ValueError, TypeError) as exc:
        raise CheckpointError(f"{path}: not an unencrypted PEM private key ({exc})") from None
    if not isinstance(key, Ed25519PrivateKey):
        raise CheckpointError(f"{path}: a {type(key).__name__}, not an Ed25519 private key")
    return key


def load_public_key(path: Path) -> Ed25519PublicKey:
    """Read a SubjectPublicKeyInfo PEM Ed25519 public key."""
    try:
        key = serialization.load_pem_public_key(_read(path))
    except (ValueError, TypeError) as exc:
        raise CheckpointError(f"{path}: not a PEM public key ({exc})") from None
    if not isinstance(key, Ed25519PublicKey):
        raise CheckpointError(f"{path}: a {type(key).__name__}, not an Ed25519 public key")
    return key


def _read(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except OSError as exc:
        raise CheckpointError(f"{path}: {exc.strerror}") from None


# --- taking, writing and reading checkpoints -------------------------------------------------


def take_checkpoint(ledger: Ledger, private_key: Ed25519PrivateKey) -> Checkpoint:
    """Verify the chain and sign its head, timed by the ledger's clock."""
    report = ledger.verify()
    if not report.ok:
        raise CheckpointError(
            f"the ledger does not verify ({report.problems[0].message}); "
            "refusing to sign its head"
        )
    if report.head_position == 0:
        raise CheckpointError("the ledger has no events: there is no head to sign")
    head = ledger.read_all(report.head_position - 1, limit=1)[0]
    # The walk and this read are two transactions: sign only the head the walk verified.
    if head.position != report.head_position or head.hash != report.head_hash:
        raise CheckpointError(
            f"the event at position {report.head_position} changed while it was verified"
        )
    unsigned = Checkpoint(
        position=head.position,
        hash=head.hash,
        recorded_at=head.recorded_at,
        taken_at=ledger.now(),
        key_id=key_id(private_key.public_key()),
        signature=b"",
    )
    return replace(unsigned, signature=private_key.sign(unsigned.signed_bytes()))


def write_checkpoint(checkpoint: Checkpoint, path: Path) -> None:
    """Write the checkpoint file, replacing any earlier one at `path` atomically."""
    document = {
        **checkpoint.signed_fields(),
        "signature": base64.b64encode(checkpoint.signature).decode("ascii"),
    }
    partial = path.with_name(path.name + ".partial")
    partial.write_text(json.dumps(document, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    os.replace(partial, path)


def read_checkpoint(path: Path) -> Checkpoint:
    """Parse a checkpoint file; raise CheckpointError naming the file and what is wrong."""
    try:
        document = json.loads(_read(path))
    except (ValueError, UnicodeDecodeError) as exc:
        raise CheckpointError(f"{path}: not a JSON document ({exc})") from None
    try:
        return _parse(document)
    except ValueError as exc:
        raise CheckpointError(f"{path}: not a {SCHEMA} checkpoint: {exc}") from None


def _parse(document: Any) -> Checkpoint:
    if not isinstance(document, dict):
        raise ValueError("the document is not a JSON object")
    if document.get("schema") != SCHEMA:
        raise ValueError(f"schema is {document.get('schema')!r}, expected {SCHEMA!r}")
    if set(document) != set(_FIELDS):
        missing = sorted(set(_FIELDS) - set(document))
        extra = sorted(set(document) - set(_FIELDS))
        raise ValueError(f"missing fields {missing}, unexpected fields {extra}")
    position = document["position"]
    if not isinstance(position, int) or isinstance(position, bool) or position < 1:
        raise ValueError(f"position must be a positive integer, got {position!r}")
    return Checkpoint(
        position=position,
        hash=_matching(document, "hash", _HASH, "64 lowercase hex digits"),
        recorded_at=_timestamp(document, "recorded_at"),
        taken_at=_timestamp(document, "taken_at"),
        key_id=_matching(document, "key_id", _KEY_ID, "16 lowercase hex digits"),
        signature=_signature(document["signature"]),
    )


def _matching(document: dict[str, Any], field: str, pattern: re.Pattern[str], what: str) -> str:
    value = document[field]
    if not isinstance(value, str) or not pattern.fullmatch(value):
        raise ValueError(f"{field} must be {what}, got {value!r}")
    return value


def _timestamp(document: dict[str, Any], field: str) -> datetime:
    value = document[field]
    # Only the canonical form: any other spelling would not be the bytes that were signed.
    try:
        moment = parse_utc_iso(value) if isinstance(value, str) else None
    except ValueError:
        moment = None
    if moment is None or utc_iso(moment) != value:
        raise ValueError(
            f"{field} must be a UTC timestamp like '2024-05-01T12:00:00.000000+00:00', "
            f"got {value!r}"
        )
    return moment


def _signature(value: Any) -> bytes:
    try:
        raw = base64.b64decode(value, validate=True) if isinstance(value, str) else b""
    except binascii.Error:
        raw = b""
    if len(raw) != 64:
        raise ValueError("signature must be the base64 of a 64-byte Ed25519 signature")
    return raw


# --- verifying a ledger against a checkpoint -------------------------------------------------


def check_signature(checkpoint: Checkpoint, public_key: Ed25519PublicKey) -> list[Problem]:
    """Problems with the checkpoint itself: another signer's key, or a signature that fails."""
    given = key_id(public_key)
    if checkpoint.key_id != given:
        return [
            Problem(
                None,
                "checkpoint_key",
                f"the checkpoint names signing key {checkpoint.key_id}, but the public key "
                f"given is {given}: it was signed by another key, or its key id was edited",
            )
        ]
    try:
        public_key.verify(checkpoint.signature, checkpoint.signed_bytes())
    except InvalidSignature:
        return [
            Problem(
                None,
                "checkpoint_signature",
                f"the checkpoint's signature does not verify with key {given}: the file was "
                "edited after signing, or the signature is forged",
            )
        ]
    return []


def check_extension(
    ledger: Ledger, checkpoint: Checkpoint, report: VerificationReport
) -> list[Problem]:
    """Problems showing the ledger verified in `report` no longer extends a trusted checkpoint."""
    position = checkpoint.position
    if report.head_position < position:
        return [
            Problem(
                report.head_position + 1,
                "truncated",
                f"the ledger was truncated at position {report.head_position + 1}: it ends at "
                f"position {report.head_position}, but the checkpoint taken "
                f"{utc_iso(checkpoint.taken_at)} signed position {position}",
            )
        ]
    found = ledger.read_all(position - 1, limit=1)
    if not found or found[0].position != position:
        return [
            Problem(
                position,
                "checkpoint_missing",
                f"there is no event at position {position}, which the checkpoint signed",
            )
        ]
    event = found[0]
    if event.hash != checkpoint.hash:
        return [
            Problem(
                position,
                "checkpoint_mismatch",
                f"event at position {position} (stream {event.stream_id}, version "
                f"{event.version}) has hash {event.hash}, but the checkpoint taken "
                f"{utc_iso(checkpoint.taken_at)} signed {checkpoint.hash}: the history up to "
                f"position {position} was rewritten",
            )
        ]
    return []


def verify_checkpoint(
    ledger: Ledger,
    checkpoint: Checkpoint,
    public_key: Ed25519PublicKey,
    blobs: BlobStore | None = None,
) -> VerificationReport:
    """`Ledger.verify` plus the proof that the ledger still extends `checkpoint`, in one report.

    Problems with the checkpoint itself come first; when there are any, its head is not trusted
    and not compared. The rest are in position order, so the first names the first bad position.
    """
    report = ledger.verify(blobs)
    untrusted = check_signature(checkpoint, public_key)
    extension = [] if untrusted else check_extension(ledger, checkpoint, report)
    ordered = sorted(
        [*report.problems, *extension],
        key=lambda p: float("inf") if p.position is None else p.position,
    )
    return VerificationReport(
        events_checked=report.events_checked,
        blobs_checked=report.blobs_checked,
        problems=tuple(untrusted + ordered),
        head_position=report.head_position,
        head_hash=report.head_hash,
    )
