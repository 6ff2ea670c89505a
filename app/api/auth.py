"""Bearer API keys on every endpoint: who may call what.

A route declares the roles that may call it with `require(...)`; the dependency answers 401 (no
key, or one that is malformed, unknown or revoked) or 403 (a valid key without any of the roles)
as problem details. Browsers on the dashboard send the same key in the `frame_key` cookie set by
its sign-in form (HttpOnly, SameSite=Strict), so pages and the API share one check.

The only routes without a key are the probes (/healthz, /readyz), the dashboard's sign-in page
and the OpenAPI document; `tests/e2e/test_role_matrix.py` holds every route to its row below.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated

from fastapi import Depends, Request

from app.access import AccessService, Principal
from app.api.deps import ContainerDep
from app.api.problems import Problem

COOKIE = "frame_key"

# Who may call what. Routes name one of these rows, so the matrix lives in one place.
MES = ("mes",)
ENGINEER = ("engineer",)
REVIEWER = ("reviewer",)
ADMIN = ("admin",)
READ_EPISODES = ("mes", "engineer", "reviewer")   # an episode's state and reports
READ_CATALOGUE = ("mes", "engineer", "reviewer")  # specifications (the MES needs revisions)
READ_LEDGER = ("engineer",)                       # raw events, risk, ground truth
REVIEW_QUEUE = ("engineer", "reviewer")
DASHBOARD = ("engineer", "reviewer")
OPERATIONS = ("engineer", "admin")                # /metrics


def access_service(container: ContainerDep) -> AccessService:
    """The process's key service (one per container, so its cache is shared)."""
    svc: AccessService | None = getattr(container, "_access", None)
    if svc is None:
        svc = AccessService(container.ledger)
        container._access = svc  # type: ignore[attr-defined]
    return svc


def _token(request: Request) -> str | None:
    header = request.headers.get("authorization")
    if header:
        scheme, _, value = header.partition(" ")
        return value.strip() if scheme.lower() == "bearer" and value.strip() else ""
    return request.cookies.get(COOKIE)


def authenticate(request: Request, container: ContainerDep) -> Principal:
    """The caller's principal, or a 401 problem."""
    token = _token(request)
    if token is None:
        raise Problem(401, "unauthenticated", "API key required",
                      "send an API key as 'Authorization: Bearer <key>'",
                      headers={"WWW-Authenticate": 'Bearer realm="frame"'})
    principal = access_service(container).authenticate(token)
    if principal is None:
        raise Problem(401, "unauthenticated", "API key not accepted",
                      "the API key is malformed, unknown or revoked",
                      headers={"WWW-Authenticate": 'Bearer realm="frame", error="invalid_token"'})
    request.state.principal = principal
    return principal


def require(*roles: str) -> Callable[..., Principal]:
    """A dependency admitting a key that carries any of `roles`."""
    allowed = tuple(roles)

    def dependency(principal: Annotated[Principal, Depends(authenticate)]) -> Principal:
        if not principal.has_any(allowed):
            raise Problem(403, "forbidden", "Role not permitted",
                          f"this needs a key with role {' or '.join(allowed)}; "
                          f"key {principal.key_id} has {', '.join(principal.roles)}")
        return principal

    dependency.__name__ = "require_" + "_or_".join(allowed)
    dependency.allowed_roles = allowed  # type: ignore[attr-defined]
    return dependency


def Caller(*roles: str) -> object:  # noqa: N802 - reads as a type in signatures
    """`principal: Annotated[Principal, Caller(...)]` shorthand for Depends(require(...))."""
    return Depends(require(*roles))
