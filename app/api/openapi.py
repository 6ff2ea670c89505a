"""The OpenAPI document as the API really answers: every error is RFC 9457 problem+json.

FastAPI documents only its own 422, as `application/json` with a `detail` array, while every
error this API returns is a problem document (app/api/problems.py), 422 included. So the
generated document is rewritten once: each operation's 422 and a `4XX` range answer
`application/problem+json` with the `ProblemDetails` schema, and so does `503` (the ledger
briefly unreachable), so that a client generated from the document, or a contract test run
against it, expects what the service sends.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from pydantic import BaseModel, Field


class ProblemDetails(BaseModel):
    """An RFC 9457 problem document."""

    type: str = Field(description="a URN naming the kind of problem")
    title: str
    status: int = Field(ge=400, le=599)
    detail: str = Field(description="what is wrong, in words")
    instance: str = Field(description="the request path")
    errors: list[dict[str, Any]] | None = Field(
        default=None, description="one entry per invalid field, where there are several")


_PROBLEM = {"application/problem+json": {"schema": {"$ref": "#/components/schemas/ProblemDetails"}}}
_ANSWERS = {
    "422": "The request is invalid; each invalid field is named",
    "4XX": "The request was refused; the problem document says why",
    "503": "The ledger is briefly unreachable; nothing was stored, retry later",
}


def problem_openapi(app: FastAPI) -> dict[str, Any]:
    """The app's OpenAPI document with problem+json error responses (built once)."""
    if app.openapi_schema:
        return app.openapi_schema
    schema = get_openapi(title=app.title, version=app.version, description=app.description,
                         routes=app.routes)
    components = schema.setdefault("components", {}).setdefault("schemas", {})
    components["ProblemDetails"] = ProblemDetails.model_json_schema()
    for item in schema.get("paths", {}).values():
        for operation in item.values():
            responses = operation.setdefault("responses", {})
            for status, description in _ANSWERS.items():
                if status == "422" and status not in responses:
                    continue          # no body or parameters to validate
                responses[status] = {"description": description, "content": _PROBLEM}
    for unused in ("HTTPValidationError", "ValidationError"):
        components.pop(unused, None)
    app.openapi_schema = schema
    return schema


def install(app: FastAPI) -> None:
    """Serve `problem_openapi` as the app's OpenAPI document."""
    app.openapi = lambda: problem_openapi(app)  # type: ignore[method-assign]
