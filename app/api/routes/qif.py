"""GET /v1/episodes/{id}/report.qif: an episode's result as a QIF 3.0 Results document.

Quality systems import QIF; this route hands them the same report as /report, in that schema.
Only a closed episode has a result, so an open one is answered 409, never a partial document.
"""

from __future__ import annotations

from fastapi import APIRouter, Depends
from fastapi.responses import Response

from app.api.auth import READ_EPISODES, require
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.api.routes.episodes import report_for
from app.reports.qif import QIF_MEDIA_TYPE, qif_document

router = APIRouter(prefix="/v1/episodes", tags=["episodes"])


@router.get("/{episode_id}/report.qif", dependencies=[Depends(require(*READ_EPISODES))],
            response_class=Response,
            responses={200: {"content": {QIF_MEDIA_TYPE: {}},
                             "description": "QIF 3.0 Results document"}})
def get_report_qif(episode_id: str, container: ContainerDep) -> Response:
    """The closed episode's inspection report as a QIF 3.0 Results document."""
    ep = container.service.read(episode_id)
    if not ep.state.closed or ep.state.order is None:
        raise Problem(409, "episode-open", "Episode is still running",
                      f"episode {episode_id!r} is in phase {ep.state.phase!r}; a QIF Results "
                      "document exists only once it has closed with a verdict")
    index = container.catalog.index(ep.state.order.specification)
    # the closing event's ledger time: the same ledger always exports the same document
    xml = qif_document(report_for(ep, container), index, created=ep.recorded[-1].recorded_at)
    return Response(xml, media_type=QIF_MEDIA_TYPE, headers={
        "content-disposition": f'attachment; filename="{episode_id}.qif"'})
