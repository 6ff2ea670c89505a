"""/v1/episodes: state, events and the inspection report of an episode."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Depends, Query

from app.api.auth import READ_EPISODES, READ_LEDGER, require
from app.api.deps import ContainerDep
from app.api.schemas import EpisodePublic, EventPublic
from app.domain.conformance import uncovered
from app.domain.report import build_report
from app.reports.audit import ledger_range
from app.service import Episode

router = APIRouter(prefix="/v1/episodes", tags=["episodes"])
Reader = [Depends(require(*READ_EPISODES))]


def _public(ep: Episode, container: ContainerDep) -> EpisodePublic:
    s = ep.state
    rev = s.order.specification if s.order else None
    missing: list[str] = []
    if rev:
        missing = list(uncovered(container.catalog.index(rev), s.scope, s.evidence))
    return EpisodePublic(
        episode_id=ep.episode_id, order_id=s.order.order_id if s.order else None,
        specification=rev, phase=s.phase, closed=s.closed, outcome=s.outcome,
        unresolved_reason=s.unresolved_reason, configuration=s.configuration,
        scope=list(s.scope), uncovered=missing, admitted=len(s.evidence),
        rejected_attempts=s.rejected_attempts, sorted_to=s.sorted_to, events=len(ep.events))


@router.get("", response_model=list[EpisodePublic], dependencies=Reader)
def list_episodes(container: ContainerDep, limit: int = Query(100, ge=1, le=1000)
                  ) -> list[EpisodePublic]:
    """Episodes, oldest first."""
    ids = container.service.episode_ids()[:limit]
    return [_public(container.service.read(i), container) for i in ids]


@router.get("/{episode_id}", response_model=EpisodePublic, dependencies=Reader)
def get_episode(episode_id: str, container: ContainerDep) -> EpisodePublic:
    """State and outcome of one episode."""
    return _public(container.service.read(episode_id), container)


@router.get("/{episode_id}/events", response_model=list[EventPublic],
            dependencies=[Depends(require(*READ_LEDGER))])
def get_events(episode_id: str, container: ContainerDep,
               after_version: int = Query(0, ge=0)) -> list[EventPublic]:
    """The episode's events in stream order."""
    ep = container.service.read(episode_id)
    return [EventPublic(position=r.position, version=r.version, type=r.type,
                        schema_version=r.schema_version, recorded_at=r.recorded_at.isoformat(),
                        payload=r.payload, hash=r.hash)
            for r in ep.recorded if r.version > after_version]


@router.get("/{episode_id}/report", dependencies=Reader)
def get_report(episode_id: str, container: ContainerDep) -> dict[str, Any]:
    """The inspection report: scope, requirements with evidence provenance, verdict."""
    ep = container.service.read(episode_id)
    return report_for(ep, container)


def report_for(ep: Episode, container: ContainerDep) -> dict[str, Any]:
    """Build the report of an episode read from the ledger."""
    assert ep.state.order is not None
    index = container.catalog.index(ep.state.order.specification)
    return build_report(index, ep.events, ledger_range(ep))
