"""/v1/reviews and /v1/episodes/{id}/review: the manual-review queue and reviewers' dispositions.

A disposition is recorded once per UNRESOLVED episode, by a key with the reviewer role, as an
event in the stream `review-<episode>` (app/reviews.py); an identical repeat answers 200 with the
stored one, so a reviewer's client may retry a post whose answer it lost.
"""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, Response
from pydantic import BaseModel, ConfigDict, Field, StringConstraints

from app.access import Principal
from app.api.auth import READ_EPISODES, REVIEW_QUEUE, REVIEWER, require
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.reviews import (
    MAX_COMMENT,
    MEANING,
    Disposition,
    EpisodeDirectory,
    QueueItem,
    Review,
    ReviewConflict,
    ReviewInvalid,
    ReviewNotAllowed,
    ReviewNotFound,
    ReviewService,
)

router = APIRouter(tags=["reviews"])


def review_service(container: ContainerDep) -> ReviewService:
    """The process's review service (one per container, so its episode directory is shared)."""
    svc: ReviewService | None = getattr(container, "_reviews", None)
    if svc is None:
        svc = ReviewService(container.ledger, EpisodeDirectory(container.ledger))
        container._reviews = svc  # type: ignore[attr-defined]
    return svc


ReviewsDep = Annotated[ReviewService, Depends(review_service)]
_MEANINGS = "; ".join(f"{k} = {v}" for k, v in MEANING.items())


class ReviewCreate(BaseModel):
    """A reviewer's disposition of an UNRESOLVED part."""

    model_config = ConfigDict(extra="forbid")
    disposition: Disposition = Field(description=_MEANINGS)
    comment: Annotated[str, StringConstraints(strip_whitespace=True, min_length=1,
                                              max_length=MAX_COMMENT)] = Field(
        description="what was checked by hand and why this disposition (required)")


class ReviewPublic(BaseModel):
    """A recorded disposition."""

    episode_id: str
    disposition: str
    meaning: str
    comment: str
    reviewed_by: str | None
    episode_version: int
    position: int
    recorded_at: str
    created: bool | None = None


class ReviewQueueItemPublic(BaseModel):
    """A closed UNRESOLVED episode waiting for its disposition."""

    episode_id: str
    order_id: str
    part_serial: str
    specification: str
    specification_id: str
    cell: str
    unresolved_reason: str | None
    uncovered: list[str]
    closed_at: str
    age_seconds: float
    episode_url: str
    review_url: str


def review_public(review: Review, created: bool | None = None) -> ReviewPublic:
    """The API form of a recorded disposition."""
    return ReviewPublic(episode_id=review.episode_id, disposition=review.disposition,
                        meaning=MEANING.get(review.disposition, ""), comment=review.comment,
                        reviewed_by=review.reviewed_by, episode_version=review.episode_version,
                        position=review.position, recorded_at=review.recorded_at.isoformat(),
                        created=created)


def _item(item: QueueItem) -> ReviewQueueItemPublic:
    e = item.episode
    return ReviewQueueItemPublic(
        episode_id=e.episode_id, order_id=e.order_id, part_serial=e.part_serial,
        specification=e.specification, specification_id=e.specification_id, cell=e.cell,
        unresolved_reason=e.unresolved_reason, uncovered=list(e.uncovered),
        closed_at=e.closed_at.isoformat() if e.closed_at else "",
        age_seconds=round(item.age_seconds, 3), episode_url=f"/v1/episodes/{e.episode_id}",
        review_url=f"/v1/episodes/{e.episode_id}/review")


def review_problem(exc: ReviewInvalid | ReviewNotAllowed | ReviewConflict) -> Problem:
    """The problem document answering a refused disposition."""
    if isinstance(exc, ReviewInvalid):
        return Problem(422, "validation-error", "Request is not valid", str(exc),
                       [{"field": exc.field, "message": exc.message}])
    if isinstance(exc, ReviewNotAllowed):
        return Problem(409, "review-not-allowed", "Episode is not awaiting review", str(exc))
    return Problem(409, "review-conflict", "Disposition already recorded", str(exc))


@router.get("/v1/reviews", response_model=list[ReviewQueueItemPublic],
            dependencies=[Depends(require(*REVIEW_QUEUE))])
def get_review_queue(reviews: ReviewsDep) -> list[ReviewQueueItemPublic]:
    """The manual-review queue: closed UNRESOLVED episodes without a disposition, the longest
    waiting first."""
    return [_item(i) for i in reviews.queue()]


@router.get("/v1/episodes/{episode_id}/review", response_model=ReviewPublic,
            dependencies=[Depends(require(*READ_EPISODES))])
def get_review(episode_id: str, reviews: ReviewsDep) -> ReviewPublic:
    """The disposition recorded for an episode."""
    try:
        return review_public(reviews.review(episode_id))
    except ReviewNotFound:
        raise Problem(404, "review-not-found", "No disposition recorded",
                      f"episode {episode_id!r} has no disposition recorded") from None


@router.post("/v1/episodes/{episode_id}/review", response_model=ReviewPublic, status_code=201,
             responses={200: {"description": "Identical disposition already recorded"}})
def post_review(episode_id: str, body: ReviewCreate, reviews: ReviewsDep, response: Response,
                caller: Annotated[Principal, Depends(require(*REVIEWER))]) -> ReviewPublic:
    """Record the reviewer's disposition of a closed UNRESOLVED episode (once)."""
    try:
        stored, created = reviews.record(episode_id, body.disposition, body.comment,
                                         caller.key_id)
    except (ReviewInvalid, ReviewNotAllowed, ReviewConflict) as exc:
        raise review_problem(exc) from exc
    response.status_code = 201 if created else 200
    response.headers["Location"] = f"/v1/episodes/{episode_id}/review"
    return review_public(stored, created)
