"""The FastAPI app factory."""

from __future__ import annotations

from fastapi import FastAPI

from app.api import openapi, problems
from app.api.limits import BodySizeLimit
from app.api.routes import (
    dashboard,
    episodes,
    keys,
    operations,
    qif,
    reports,
    reviews,
    risk,
    specifications,
    work_orders,
)
from app.bootstrap import Container, bootstrap


def create_app(container: Container | None = None) -> FastAPI:
    """Build the API over a composition root (a fresh one from settings if none is given)."""
    app = FastAPI(title="FRAME service", version="0.1.0",
                  description="Task-specified active metrological inspection.")
    app.state.container = container or bootstrap()
    problems.install(app)
    # a body over the limit is refused before any route reads it (413 problem+json)
    app.add_middleware(BodySizeLimit, max_bytes=app.state.container.settings.max_request_bytes)
    for module in (specifications, work_orders, episodes, reports, qif, reviews, risk, keys,
                   operations, dashboard):
        app.include_router(module.router)
    openapi.install(app)

    @app.get("/healthz", tags=["operations"])
    def healthz() -> dict[str, str]:
        """Liveness: the process answers and its ledger is reachable."""
        app.state.container.ledger.stream_version("healthz")
        return {"status": "ok"}

    return app
