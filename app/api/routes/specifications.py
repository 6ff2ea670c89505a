"""/v1/specifications: upload (JSON or YAML) and read specifications."""

from __future__ import annotations

import json
from typing import Annotated, Any

import yaml
from fastapi import APIRouter, Depends, Request, Response

from app.access import Principal
from app.api.auth import ENGINEER, READ_CATALOGUE, require
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.api.schemas import SpecificationPublic

router = APIRouter(prefix="/v1/specifications", tags=["specifications"])
Reader = [Depends(require(*READ_CATALOGUE))]

MAX_DOCUMENT_BYTES = 2_000_000


async def _document(request: Request) -> Any:
    body = await request.body()
    if len(body) > MAX_DOCUMENT_BYTES:
        raise Problem(413, "too-large", "Document too large",
                      f"specification documents are limited to {MAX_DOCUMENT_BYTES} bytes")
    ctype = request.headers.get("content-type", "application/json").split(";")[0].strip()
    try:
        if ctype in ("application/yaml", "application/x-yaml", "text/yaml"):
            return yaml.safe_load(body.decode("utf-8"))
        return json.loads(body)
    except (ValueError, yaml.YAMLError) as exc:
        raise Problem(400, "malformed-document", "Document could not be parsed",
                      f"body is not valid {'YAML' if 'yaml' in ctype else 'JSON'}: {exc}") from None


@router.post("", status_code=201, response_model=SpecificationPublic,
             openapi_extra={"requestBody": {"content": {
                 "application/json": {"schema": {"type": "object"}},
                 "application/yaml": {"schema": {"type": "string"}}}, "required": True}})
async def register_specification(request: Request, response: Response, container: ContainerDep,
                                 caller: Annotated[Principal, Depends(require(*ENGINEER))]
                                 ) -> SpecificationPublic:
    """Validate and store a specification; the same content always gets the same revision."""
    doc = await _document(request)
    stored, created = container.catalog.register(doc, registered_by=caller.key_id)
    if not created:
        response.status_code = 200
    response.headers["Location"] = f"/v1/specifications/{stored.revision}"
    s = stored.spec
    return SpecificationPublic(id=s.id, revision=stored.revision, title=s.title,
                               family=s.family, created=created)


@router.get("", response_model=list[SpecificationPublic], dependencies=Reader)
def list_specifications(container: ContainerDep) -> list[SpecificationPublic]:
    """Every stored specification revision."""
    return [SpecificationPublic(**{k: row[k] for k in ("id", "revision", "title", "family")})
            for row in container.catalog.list()]


@router.get("/{revision}", response_model=SpecificationPublic, dependencies=Reader)
def get_specification(revision: str, container: ContainerDep) -> SpecificationPublic:
    """One specification revision, with its canonical document."""
    stored = container.catalog.get(revision)
    s = stored.spec
    return SpecificationPublic(id=s.id, revision=stored.revision, title=s.title, family=s.family,
                               document=s.model_dump(mode="json", by_alias=True))
