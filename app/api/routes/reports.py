"""/v1/episodes/{id}/report.html, report.pdf and plots/{name}.svg|png: the audit report.

The JSON form is `GET /v1/episodes/{id}/report`; these render the same model. Building it
re-measures every admitted scan from its blobs, so the last few models are kept, keyed by the
episode's last ledger position: an episode that moves on gets a fresh report.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from typing import Literal

from fastapi import APIRouter, Depends, Response

from app.api.auth import READ_EPISODES, require
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.reports.audit import AuditReport, audit_report, render_plot

router = APIRouter(prefix="/v1/episodes", tags=["reports"])
Reader = [Depends(require(*READ_EPISODES))]
_KEEP = 8
_cache: OrderedDict[tuple[int, str, int], AuditReport] = OrderedDict()
_lock = threading.Lock()
_MEDIA = {"svg": "image/svg+xml", "png": "image/png"}


def _report(episode_id: str, container: ContainerDep) -> AuditReport:
    ep = container.service.read(episode_id)
    if ep.state.order is None:
        raise Problem(409, "episode-without-order", "Episode has no work order",
                      f"episode {episode_id!r} has events but no accepted work order")
    key = (id(container), episode_id, ep.positions[-1])
    with _lock:
        hit = _cache.get(key)
        if hit is not None:
            _cache.move_to_end(key)
            return hit
    index = container.catalog.index(ep.state.order.specification)
    report = audit_report(index, ep, container.service.load_scans)
    with _lock:
        _cache[key] = report
        while len(_cache) > _KEEP:
            _cache.popitem(last=False)
    return report


@router.get("/{episode_id}/report.html", dependencies=Reader, response_class=Response,
            responses={200: {"content": {"text/html": {}}}})
def get_report_html(episode_id: str, container: ContainerDep) -> Response:
    """The audit report as one self-contained, printable HTML page."""
    from app.reports.html import render_html

    return Response(render_html(_report(episode_id, container)),
                    media_type="text/html; charset=utf-8")


@router.get("/{episode_id}/report.pdf", dependencies=Reader, response_class=Response,
            responses={200: {"content": {"application/pdf": {}}}})
def get_report_pdf(episode_id: str, container: ContainerDep) -> Response:
    """The audit report as a PDF, with the ledger range and chain head on every page."""
    from app.reports.pdf import render_pdf

    return Response(render_pdf(_report(episode_id, container)), media_type="application/pdf",
                    headers={"content-disposition": f'inline; filename="{episode_id}.pdf"'})


@router.get("/{episode_id}/plots/{name}.{fmt}", dependencies=Reader, response_class=Response,
            responses={200: {"content": {"image/svg+xml": {}, "image/png": {}}}})
def get_plot(episode_id: str, name: str, fmt: Literal["svg", "png"],
             container: ContainerDep) -> Response:
    """One plot of the report: `deviations`, or `scan-<n>-<region>` for an admitted scan."""
    report = _report(episode_id, container)
    data = render_plot(report, name, fmt)
    if data is None:
        raise Problem(404, "plot-not-found", "No such plot",
                      f"episode {episode_id!r} has no plot {name!r}; it has "
                      f"{', '.join(report.plot_names())}")
    return Response(data, media_type=_MEDIA[fmt])
