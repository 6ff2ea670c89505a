"""/v1/episodes/{id}/ground-truth and /v1/risk: ground truth in, scores and eq. 5-8 out."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query, Response
from pydantic import BaseModel

from app.access import Principal
from app.api.auth import ENGINEER, READ_LEDGER, require
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.domain.risk import METHODS, GroundTruth
from app.risk_service import (
    GroundTruthConflict,
    GroundTruthNotFound,
    GroundTruthRejected,
    RecordedGroundTruth,
    RiskService,
    SelectionInvalid,
)

router = APIRouter(tags=["risk"])
Reader = [Depends(require(*READ_LEDGER))]


def get_risk(container: ContainerDep) -> RiskService:
    """The risk service over the process's ledger and catalogue."""
    return RiskService(container.ledger, container.catalog)


RiskDep = Annotated[RiskService, Depends(get_risk)]


class GroundTruthPublic(BaseModel):
    """A recorded ground-truth document."""

    episode_id: str
    ground_truth: dict[str, Any]
    position: int
    recorded_at: str
    created: bool | None = None


def _public(recorded: RecordedGroundTruth, created: bool | None = None) -> GroundTruthPublic:
    return GroundTruthPublic(episode_id=recorded.episode_id,
                             ground_truth=recorded.ground_truth.as_document(),
                             position=recorded.position,
                             recorded_at=recorded.recorded_at.isoformat(), created=created)


@router.put("/v1/episodes/{episode_id}/ground-truth", response_model=GroundTruthPublic,
            status_code=201, responses={200: {"description": "Identical document already stored"}})
def put_ground_truth(episode_id: str, body: GroundTruth, risk: RiskDep, response: Response,
                     caller: Annotated[Principal, Depends(require(*ENGINEER))]
                     ) -> GroundTruthPublic:
    """Record an episode's ground truth (once; an identical repeat answers 200)."""
    try:
        recorded, created = risk.record(episode_id, body, caller.key_id)
    except GroundTruthRejected as exc:
        raise Problem(422, "ground-truth-invalid", "Ground truth does not fit the specification",
                      str(exc), [{"field": exc.field, "message": exc.message,
                                  "identifier": exc.identifier}]) from exc
    except GroundTruthConflict as exc:
        raise Problem(409, "ground-truth-conflict", "Ground truth already recorded",
                      str(exc)) from exc
    response.status_code = 201 if created else 200
    return _public(recorded, created)


@router.get("/v1/episodes/{episode_id}/ground-truth", response_model=GroundTruthPublic,
            dependencies=Reader)
def get_ground_truth(episode_id: str, risk: RiskDep) -> GroundTruthPublic:
    """The recorded ground truth of an episode."""
    try:
        return _public(risk.ground_truth(episode_id))
    except GroundTruthNotFound as exc:
        raise Problem(404, "ground-truth-not-found", "No ground truth",
                      f"episode {episode_id!r} has no ground truth recorded") from exc


@router.get("/v1/risk", dependencies=Reader)
def get_risk_decomposition(
        risk: RiskDep,
        method: Annotated[str | None, Query(description=f"one of {', '.join(METHODS)}")] = None,
        episode: Annotated[list[str] | None, Query(description="episode ids (repeatable)")]
        = None) -> dict[str, Any]:
    """Scores and the false-accept decomposition (eq. 5-8) per method over closed episodes
    with ground truth; `episode` restricts it to exactly those episodes."""
    if method is not None and method not in METHODS:
        raise Problem(422, "validation-error", "Request is not valid",
                      f"method: must be one of {', '.join(METHODS)}",
                      [{"field": "method", "message": f"unknown method {method!r}"}])
    try:
        selection = risk.decomposition(method, episode or ())
    except SelectionInvalid as exc:
        raise Problem(422, "risk-selection-invalid", "Episode cannot be scored", str(exc),
                      [{"field": "episode", "message": exc.reason,
                        "identifier": exc.episode_id}]) from exc
    return {"selection": {"method": selection.method,
                          "episodes": list(selection.requested) or None,
                          "excluded_open": list(selection.excluded_open),
                          "scored": len(selection.report.scores)},
            **selection.report.as_dict()}
