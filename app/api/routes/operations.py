"""Operations: Prometheus metrics (`/metrics`, a key with an operations role) and `/readyz`.

`/readyz` is a probe, so it takes no key and must answer even when nothing else can: 200 when the
database answers, its schema is at this code's migration head and a worker of every required
role is heartbeating; otherwise 503 naming each failed check. (`/healthz`, liveness, lives in the
app factory.)
"""

from __future__ import annotations

import threading
from typing import Any

from fastapi import APIRouter, Depends, Request
from fastapi.responses import JSONResponse, Response
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest
from prometheus_client.registry import CollectorRegistry

from app.api.auth import OPERATIONS, require
from app.api.deps import ContainerDep
from app.api.problems import PROBLEM_BASE
from app.observability import metrics_registry, readiness, readiness_body

router = APIRouter(tags=["operations"])
_registry_lock = threading.Lock()


def _registry(request: Request, container: ContainerDep) -> CollectorRegistry:
    # One registry per app: its collector keeps the ledger tail between scrapes.
    with _registry_lock:
        registry: CollectorRegistry | None = getattr(request.app.state, "metrics", None)
        if registry is None:
            registry = metrics_registry(container)
            request.app.state.metrics = registry
    return registry


@router.get("/metrics", dependencies=[Depends(require(*OPERATIONS))],
            response_class=Response,
            responses={200: {"content": {CONTENT_TYPE_LATEST: {}},
                             "description": "Prometheus text exposition"}})
def metrics(request: Request, container: ContainerDep) -> Response:
    """Episodes by outcome, action durations, queues, lease expiries, workers, ledger head."""
    return Response(generate_latest(_registry(request, container)),
                    media_type=CONTENT_TYPE_LATEST)


@router.get("/readyz", responses={503: {"description": "Not ready; each failed check named"}})
def readyz(request: Request, container: ContainerDep) -> JSONResponse:
    """Readiness: database reachable, migrations current, workers heartbeating."""
    ok, checks = readiness_body(readiness(container))
    if ok:
        return JSONResponse({"status": "ready", "checks": checks})
    failed = [name for name, c in checks.items() if c["status"] != "ok"]
    body: dict[str, Any] = {
        "type": PROBLEM_BASE + "not-ready", "title": "Service not ready", "status": 503,
        "detail": "failed checks: " + ", ".join(failed), "instance": str(request.url.path),
        "checks": checks,
    }
    return JSONResponse(body, status_code=503, media_type="application/problem+json",
                        headers={"Retry-After": "5", "Cache-Control": "no-store"})
