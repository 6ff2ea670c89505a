"""API keys with roles, kept as events in the ledger stream `access`.

A key is shown once, when it is issued: `frame_<key id>_<secret>`. The ledger keeps only the
SHA-256 of the secret, as `secret_digest` (a `*_sha256` field would name a blob to the ledger
verifier). The secret is 256 random bits, so a plain digest cannot be searched and a slow
password hash buys nothing here. The event also holds the key's roles, label and the key id
that issued it.
Revoking a key is another event; nothing is ever deleted, so an auditor sees who could act when.

Roles (a key may carry several):
    mes        post work orders and read them (episode state, reports, the catalogue)
    engineer   read everything, manage specifications and ground truth
    reviewer   read episodes and record the disposition of UNRESOLVED parts
    admin      issue, list and revoke keys (and read operational metrics)
"""

from __future__ import annotations

import hashlib
import hmac
import re
import secrets
import threading
from dataclasses import dataclass
from datetime import datetime
from typing import Literal, get_args

from app.ledger import ConcurrencyConflict, Ledger, NewEvent

Role = Literal["mes", "engineer", "reviewer", "admin"]
ROLES: tuple[str, ...] = get_args(Role)
ACCESS_STREAM = "access"
ISSUED, REVOKED = "ApiKeyIssued", "ApiKeyRevoked"
_TOKEN = re.compile(r"frame_([0-9a-f]{16})_([A-Za-z0-9_\-]{43})")
# The id the CLI records for what an operator does with direct access to the ledger's host.
LOCAL_OPERATOR = "local-operator"


class AccessError(Exception):
    """Base of this module's errors."""


class KeyNotFound(AccessError, KeyError):
    """No key with this id."""


class KeyInvalid(AccessError, ValueError):
    """A key request names no role, an unknown role, or a bad label."""


@dataclass(frozen=True)
class ApiKey:
    """A key as the ledger records it (never its secret)."""

    key_id: str
    roles: tuple[str, ...]
    label: str
    issued_by: str
    issued_at: datetime
    revoked_at: datetime | None = None
    revoked_by: str | None = None

    @property
    def active(self) -> bool:
        """Not revoked."""
        return self.revoked_at is None


@dataclass(frozen=True)
class Principal:
    """Who is calling: an active key's id and roles."""

    key_id: str
    roles: tuple[str, ...]
    label: str

    def has_any(self, roles: tuple[str, ...]) -> bool:
        """Whether the key carries at least one of these roles."""
        return any(r in self.roles for r in roles)


def _digest(secret: str) -> str:
    return hashlib.sha256(secret.encode("ascii")).hexdigest()


def check_roles(roles: list[str] | tuple[str, ...]) -> tuple[str, ...]:
    """Validated, de-duplicated roles in the canonical order."""
    unknown = [r for r in roles if r not in ROLES]
    if unknown:
        raise KeyInvalid(f"unknown role '{unknown[0]}': expected {', '.join(ROLES)}")
    if not roles:
        raise KeyInvalid("a key needs at least one role")
    return tuple(r for r in ROLES if r in roles)


class AccessService:
    """Issue, revoke and authenticate keys. Reads re-fold the stream only when it has grown."""

    def __init__(self, ledger: Ledger) -> None:
        self.ledger = ledger
        self._lock = threading.Lock()
        self._version = -1
        self._keys: dict[str, ApiKey] = {}
        self._digests: dict[str, str] = {}

    def _refresh(self) -> None:
        version = self.ledger.stream_version(ACCESS_STREAM)
        with self._lock:
            if version == self._version:
                return
            for r in self.ledger.read_stream(ACCESS_STREAM, after_version=max(self._version, 0)):
                p = r.payload
                if r.type == ISSUED:
                    self._keys[p["key_id"]] = ApiKey(p["key_id"], tuple(p["roles"]), p["label"],
                                                     p["issued_by"], r.recorded_at)
                    self._digests[p["key_id"]] = p["secret_digest"]
                elif r.type == REVOKED and p["key_id"] in self._keys:
                    k = self._keys[p["key_id"]]
                    self._keys[k.key_id] = ApiKey(k.key_id, k.roles, k.label, k.issued_by,
                                                  k.issued_at, r.recorded_at, p["revoked_by"])
            self._version = version

    def _append(self, event: NewEvent) -> None:
        for _ in range(20):
            version = self.ledger.stream_version(ACCESS_STREAM)
            try:
                self.ledger.append(ACCESS_STREAM, version, [event])
                return
            except ConcurrencyConflict:
                continue
        raise ConcurrencyConflict(ACCESS_STREAM, -1, -1)

    def issue(self, roles: list[str] | tuple[str, ...], label: str, issued_by: str
              ) -> tuple[ApiKey, str]:
        """A new key; returns it with its token, which is shown this once and never stored."""
        checked = check_roles(roles)
        label = label.strip()
        if not 1 <= len(label) <= 200:
            raise KeyInvalid("label must be 1 to 200 characters")
        key_id, secret = secrets.token_hex(8), secrets.token_urlsafe(32)
        self._append(NewEvent(ISSUED, {"key_id": key_id, "roles": list(checked), "label": label,
                                       "secret_digest": _digest(secret),
                                       "issued_by": issued_by}))
        return self.get(key_id), f"frame_{key_id}_{secret}"

    def revoke(self, key_id: str, revoked_by: str) -> ApiKey:
        """Revoke a key; revoking a revoked key changes nothing."""
        key = self.get(key_id)
        if key.active:
            self._append(NewEvent(REVOKED, {"key_id": key_id, "revoked_by": revoked_by}))
        return self.get(key_id)

    def get(self, key_id: str) -> ApiKey:
        """One key by id."""
        self._refresh()
        try:
            return self._keys[key_id]
        except KeyError:
            raise KeyNotFound(key_id) from None

    def list(self) -> list[ApiKey]:
        """Every key ever issued, oldest first."""
        self._refresh()
        return sorted(self._keys.values(), key=lambda k: k.issued_at)

    def authenticate(self, token: str) -> Principal | None:
        """The principal of an active key, or None for a malformed, unknown or revoked one."""
        m = _TOKEN.fullmatch(token.strip())
        if m is None:
            return None
        key_id, secret = m.groups()
        self._refresh()
        key, digest = self._keys.get(key_id), self._digests.get(key_id)
        if key is None or digest is None or not key.active:
            return None
        if not hmac.compare_digest(digest, _digest(secret)):
            return None
        return Principal(key.key_id, key.roles, key.label)
