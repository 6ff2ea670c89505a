"""/v1/keys: API keys (admin). A key's token is in the answer to its POST and nowhere else."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends
from pydantic import BaseModel, ConfigDict, Field

from app.access import AccessService, ApiKey, KeyInvalid, KeyNotFound, Principal, Role
from app.api.auth import ADMIN, access_service, require
from app.api.problems import Problem

router = APIRouter(prefix="/v1/keys", tags=["keys"])
Admin = Annotated[Principal, Depends(require(*ADMIN))]
Access = Annotated[AccessService, Depends(access_service)]


class KeyCreate(BaseModel):
    """A key to issue."""

    model_config = ConfigDict(extra="forbid")
    roles: list[Role] = Field(min_length=1)
    label: str = Field(min_length=1, max_length=200)


class KeyPublic(BaseModel):
    """A key as listed (never its secret)."""

    key_id: str
    roles: list[str]
    label: str
    issued_by: str
    issued_at: str
    active: bool
    revoked_at: str | None = None
    revoked_by: str | None = None


class KeyIssued(KeyPublic):
    """A new key with its token: shown once."""

    token: str


def _public(k: ApiKey) -> KeyPublic:
    return KeyPublic(key_id=k.key_id, roles=list(k.roles), label=k.label, issued_by=k.issued_by,
                     issued_at=k.issued_at.isoformat(), active=k.active,
                     revoked_at=k.revoked_at.isoformat() if k.revoked_at else None,
                     revoked_by=k.revoked_by)


def _missing(key_id: str) -> Problem:
    return Problem(404, "key-not-found", "No such key", f"no API key {key_id!r}")


@router.post("", status_code=201, response_model=KeyIssued)
def issue_key(body: KeyCreate, caller: Admin, access: Access) -> KeyIssued:
    """Issue a key; its token is in this answer only (the ledger keeps its SHA-256)."""
    try:
        key, token = access.issue(list(body.roles), body.label, caller.key_id)
    except KeyInvalid as exc:
        raise Problem(422, "validation-error", "Request is not valid", str(exc)) from None
    return KeyIssued(**_public(key).model_dump(), token=token)


@router.get("", response_model=list[KeyPublic])
def list_keys(caller: Admin, access: Access) -> list[KeyPublic]:
    """Every key ever issued, revoked ones included."""
    return [_public(k) for k in access.list()]


@router.delete("/{key_id}", response_model=KeyPublic)
def revoke_key(key_id: str, caller: Admin, access: Access) -> KeyPublic:
    """Revoke a key: it stops working at once; its record stays."""
    try:
        return _public(access.revoke(key_id, caller.key_id))
    except KeyNotFound:
        raise _missing(key_id) from None
