"""RFC 9457 problem details: every error the API returns, in one place."""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI, Request
from fastapi.encoders import jsonable_encoder
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from sqlalchemy.exc import OperationalError
from starlette.exceptions import HTTPException as StarletteHTTPException

from app.catalog import SpecificationNotFound
from app.domain.spec import SpecificationInvalid
from app.service import EpisodeNotFound, WorkOrderConflict

PROBLEM_BASE = "urn:frame:problem:"


class Problem(Exception):
    """An error to be answered as a problem-details document."""

    def __init__(self, status: int, slug: str, title: str, detail: str,
                 errors: list[dict[str, Any]] | None = None,
                 headers: dict[str, str] | None = None,
                 extensions: dict[str, Any] | None = None) -> None:
        super().__init__(detail)
        self.status, self.slug, self.title, self.detail = status, slug, title, detail
        self.errors, self.headers = errors, headers
        self.extensions = extensions or {}    # RFC 9457 extension members


def problem_response(request: Request, p: Problem) -> JSONResponse:
    """Serialize a Problem as application/problem+json."""
    body: dict[str, Any] = {"type": PROBLEM_BASE + p.slug, "title": p.title, "status": p.status,
                            "detail": p.detail, "instance": str(request.url.path)}
    if p.errors is not None:
        body["errors"] = p.errors
    for key, value in p.extensions.items():
        body.setdefault(key, value)
    return JSONResponse(jsonable_encoder(body), status_code=p.status,
                        media_type="application/problem+json", headers=p.headers)


def _field(loc: tuple[Any, ...]) -> str:
    parts = [str(x) for x in loc if x != "body"]
    return ".".join(parts) or "body"


def install(app: FastAPI) -> None:
    """Register the exception handlers that map errors to problem details."""

    @app.exception_handler(Problem)
    async def _problem(request: Request, exc: Problem) -> JSONResponse:
        return problem_response(request, exc)

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = [{"field": _field(tuple(e.get("loc", ()))), "message": e.get("msg", "")}
                  for e in exc.errors()]
        first = errors[0] if errors else {"field": "body", "message": "invalid"}
        return problem_response(request, Problem(
            422, "validation-error", "Request is not valid",
            f"{first['field']}: {first['message']}", errors))

    @app.exception_handler(SpecificationInvalid)
    async def _spec(request: Request, exc: SpecificationInvalid) -> JSONResponse:
        errors = [{"field": e.path, "message": e.message, "identifier": e.identifier}
                  for e in exc.errors]
        return problem_response(request, Problem(
            422, "specification-invalid", "Specification is not valid", str(exc), errors))

    @app.exception_handler(SpecificationNotFound)
    async def _spec_missing(request: Request, exc: SpecificationNotFound) -> JSONResponse:
        return problem_response(request, Problem(
            404, "specification-not-found", "No such specification",
            f"no specification with revision {exc.args[0]!r}"))

    @app.exception_handler(EpisodeNotFound)
    async def _episode_missing(request: Request, exc: EpisodeNotFound) -> JSONResponse:
        return problem_response(request, Problem(
            404, "episode-not-found", "No such episode", f"no episode {exc.args[0]!r}"))

    @app.exception_handler(WorkOrderConflict)
    async def _conflict(request: Request, exc: WorkOrderConflict) -> JSONResponse:
        return problem_response(request, Problem(
            409, "work-order-conflict", "Order id already used", str(exc)))

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        return problem_response(request, Problem(   # keeping e.g. a 405's Allow header
            exc.status_code, "http-" + str(exc.status_code), str(exc.detail), str(exc.detail),
            headers=dict(exc.headers) if exc.headers else None))

    @app.exception_handler(OperationalError)
    async def _ledger_down(request: Request, exc: OperationalError) -> JSONResponse:
        response = problem_response(request, Problem(
            503, "ledger-unavailable", "Ledger unavailable",
            "the ledger database could not be reached; nothing was stored, retry later"))
        response.headers["Retry-After"] = "5"
        return response

    @app.exception_handler(Exception)
    async def _unexpected(request: Request, exc: Exception) -> JSONResponse:
        return problem_response(request, Problem(
            500, "internal-error", "Internal error",
            f"{type(exc).__name__}; the request was not applied"))
