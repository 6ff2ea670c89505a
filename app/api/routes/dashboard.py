"""/ui: the dashboard, server-rendered pages over the same services and keys as the API.

A page takes the key from the `frame_key` cookie its sign-in form sets and checks it with the
API's own `require(...)`, so the role matrix is one table. What differs is only how a refusal
reads in a browser: no key (or a dead one) redirects to the sign-in form, a key without the role
gets a 403 page, any other problem an HTML page with the same status and words. The cookie is
HttpOnly and SameSite=Strict, so another site can neither read it nor post a form with it; a
form post whose Origin names another host is refused as well.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from datetime import datetime
from pathlib import Path
from typing import Annotated, Any
from urllib.parse import quote, urlsplit

from fastapi import APIRouter, Depends, Form, Query, Request, Response
from fastapi.responses import HTMLResponse, RedirectResponse
from fastapi.routing import APIRoute
from jinja2 import Environment, FileSystemLoader

from app.access import ROLES, Principal
from app.api.auth import COOKIE, DASHBOARD, REVIEWER, access_service, require
from app.api.dashboard_views import (
    OUTCOMES,
    EpisodeFilter,
    FilterInvalid,
    age,
    select,
    timeline_row,
)
from app.api.deps import ContainerDep
from app.api.problems import Problem
from app.api.routes.reviews import ReviewsDep
from app.reviews import (
    MAX_COMMENT,
    MEANING,
    EpisodeSummary,
    ReviewConflict,
    ReviewInvalid,
    ReviewNotAllowed,
    ReviewService,
)
from app.service import stream_of

TEMPLATES = Path(__file__).resolve().parent.parent / "templates" / "dashboard"
_env = Environment(loader=FileSystemLoader(TEMPLATES), autoescape=True, trim_blocks=True,
                   lstrip_blocks=True)
_env.globals["age"] = age
SESSION_SECONDS = 12 * 3600
Viewer = Annotated[Principal, Depends(require(*DASHBOARD))]


def render(name: str, status: int = 200, **context: Any) -> HTMLResponse:
    """A rendered dashboard template; pages are never cached (they show live ledger state)."""
    return HTMLResponse(_env.get_template(name).render(**context), status_code=status,
                        headers={"Cache-Control": "no-store"})


def _login_url(request: Request) -> str:
    target = request.url.path + (f"?{request.url.query}" if request.url.query else "")
    if request.method != "GET":
        target = "/ui/"
    return "/ui/login?next=" + quote(target, safe="/")


class PageRoute(APIRoute):
    """A route answering problems the way a browser user can act on them."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        """Wrap the handler: 401 redirects to the sign-in form, other problems are pages."""
        handler = super().get_route_handler()

        async def page(request: Request) -> Response:
            try:
                return await handler(request)
            except Problem as p:
                if p.status == 401:
                    response = RedirectResponse(_login_url(request), status_code=303)
                    if request.cookies.get(COOKIE) is not None:
                        response.delete_cookie(COOKIE, path="/")
                    return response
                return render("error.html.j2", p.status, code=p.status, title=p.title,
                              detail=p.detail,
                              principal=getattr(request.state, "principal", None))

        return page


router = APIRouter(tags=["dashboard"], include_in_schema=False)
pages = APIRouter(prefix="/ui", route_class=PageRoute)


def _safe_next(target: str) -> str:
    """Only a path on the dashboard itself: never another host (no open redirect)."""
    parts = urlsplit(target)
    if parts.scheme or parts.netloc or not parts.path.startswith("/ui/") or "\\" in target:
        return "/ui/"
    return target


def _same_origin(request: Request) -> None:
    origin = request.headers.get("origin")
    if origin and origin != "null" and urlsplit(origin).netloc != request.headers.get("host"):
        raise Problem(403, "cross-origin", "Cross-site form refused",
                      f"a form posted from {origin} is not accepted here")


@pages.get("/login", response_class=HTMLResponse)
def login_form(next: str = "/ui/") -> HTMLResponse:
    """The sign-in form (the only page without a key)."""
    return render("login.html.j2", next=_safe_next(next), principal=None)


@pages.post("/login", response_class=HTMLResponse)
def login(request: Request, container: ContainerDep, token: Annotated[str, Form()] = "",
          next: Annotated[str, Form()] = "/ui/") -> Response:
    """Check a key and keep it in the HttpOnly session cookie."""
    _same_origin(request)
    principal = access_service(container).authenticate(token) if token.strip() else None
    if principal is None:
        message = ("enter an API key" if not token.strip()
                   else "that key is not accepted: it is malformed, unknown or revoked")
        return render("login.html.j2", 401, next=_safe_next(next), message=message,
                      principal=None)
    response = RedirectResponse(_safe_next(next), status_code=303)
    response.set_cookie(COOKIE, token.strip(), max_age=SESSION_SECONDS, path="/", httponly=True,
                        samesite="strict", secure=request.url.scheme == "https")
    return response


@pages.api_route("/logout", methods=["GET", "POST"], dependencies=[Depends(require(*ROLES))])
def logout() -> Response:
    """Forget the session cookie. Any key may; without a live one the page route already sends
    the browser to the sign-in form and drops the cookie, so signing out always works."""
    response = RedirectResponse("/ui/login", status_code=303)
    response.delete_cookie(COOKIE, path="/")
    return response


@pages.get("/", response_class=HTMLResponse)
def episodes_page(request: Request, principal: Viewer, container: ContainerDep,
                  reviews: ReviewsDep) -> HTMLResponse:
    """Episodes, newest first, filtered by cell, outcome, specification and accepted date."""
    everything = reviews.directory.episodes()
    raw = {k: request.query_params.get(k, "") for k in ("cell", "outcome", "spec", "from", "to")}
    error, status = None, 200
    try:
        flt = EpisodeFilter.parse(raw)
    except FilterInvalid as exc:
        flt, error, status = EpisodeFilter(), str(exc), 422
    shown, matched = select(everything, flt) if error is None else ([], 0)
    specs = sorted({e.specification_id for e in everything}
                   | {str(s["id"]) for s in container.catalog.list()})
    if flt.spec and flt.spec not in specs:
        specs.append(flt.spec)
    return render("episodes.html.j2", status, principal=principal, nav="episodes",
                  error=error, query=raw if error else flt.as_query(), shown=shown,
                  matched=matched, total=len(everything), outcomes=OUTCOMES,
                  cells=sorted({e.cell for e in everything}), specs=specs,
                  reviews={r.episode_id: r for r in reviews.directory.reviews()})


@pages.get("/episodes/{episode_id}", response_class=HTMLResponse)
def episode_page(episode_id: str, principal: Viewer, container: ContainerDep,
                 reviews: ReviewsDep) -> HTMLResponse:
    """One episode: header, live timeline, its report once closed, and its disposition."""
    summary = _known(reviews, episode_id)
    ep = container.service.read(summary.episode_id)
    s = ep.state
    rows = [timeline_row(r.version, r.type, r.recorded_at, r.payload) for r in ep.recorded]
    order = s.order
    return render(
        "episode.html.j2", principal=principal, nav="episodes", episode_id=ep.episode_id,
        order_id=summary.order_id, part_serial=summary.part_serial,
        specification=summary.specification, specification_id=summary.specification_id,
        instruction=order.instruction if order else "", cell=summary.cell,
        method=summary.method, phase=s.phase, closed=s.closed, outcome=s.outcome,
        unresolved_reason=s.unresolved_reason, sorted_to=s.sorted_to, scope=list(s.scope),
        timeline=rows, version=ep.recorded[-1].version, review=reviews.directory.review(
            ep.episode_id))


def _known(reviews: ReviewService, episode_id: str) -> EpisodeSummary:
    # The directory answers from memory, so an unknown or malformed id never reaches SQL.
    try:
        return reviews.directory.episode(episode_id)
    except KeyError:
        raise Problem(404, "episode-not-found", "No such episode",
                      f"no episode {episode_id!r}") from None


@router.get("/ui/episodes/{episode_id}/timeline", dependencies=[Depends(require(*DASHBOARD))])
def episode_timeline(episode_id: str, container: ContainerDep, reviews: ReviewsDep,
                     after_version: int = Query(0, ge=0)) -> dict[str, Any]:
    """The episode page's poll: events after `after_version`, phase and whether it closed."""
    summary = _known(reviews, episode_id)
    if container.ledger.stream_version(stream_of(episode_id)) == after_version:
        return {"episode_id": episode_id, "version": after_version, "events": [],
                "phase": None, "closed": summary.closed, "outcome": summary.outcome,
                "sorted_to": None}
    ep = container.service.read(episode_id)
    rows = [timeline_row(r.version, r.type, r.recorded_at, r.payload)
            for r in ep.recorded if r.version > after_version]
    return {"episode_id": episode_id, "version": ep.recorded[-1].version, "events": rows,
            "phase": ep.state.phase, "closed": ep.state.closed, "outcome": ep.state.outcome,
            "sorted_to": ep.state.sorted_to}


def _queue_page(principal: Principal, reviews: ReviewService, status: int = 200,
                error: str | None = None, form: dict[str, dict[str, str]] | None = None,
                recorded: str = "") -> HTMLResponse:
    recent = reviews.directory.reviews()
    done = next((r for r in recent if r.episode_id == recorded), None) if recorded else None
    return render("reviews.html.j2", status, principal=principal, nav="reviews",
                  items=reviews.queue(), can_review=principal.has_any(REVIEWER),
                  meanings=MEANING, max_comment=MAX_COMMENT, error=error, form=form or {},
                  recorded=done, recent=recent[:20])


@pages.get("/reviews", response_class=HTMLResponse)
def reviews_page(principal: Viewer, reviews: ReviewsDep,
                 recorded: str = "") -> HTMLResponse:
    """The manual-review queue, with a disposition form per part for reviewers."""
    return _queue_page(principal, reviews, recorded=recorded)


@pages.post("/reviews/{episode_id}", response_class=HTMLResponse)
def record_review(episode_id: str, request: Request, reviews: ReviewsDep,
                  caller: Annotated[Principal, Depends(require(*REVIEWER))],
                  disposition: Annotated[str, Form()] = "",
                  comment: Annotated[str, Form()] = ""
                  ) -> Response:
    """Record a disposition from the queue's form, then go back to the queue (303)."""
    _same_origin(request)
    summary = _known(reviews, episode_id)
    try:
        stored, _ = reviews.record(summary.episode_id, disposition, comment, caller.key_id)
    except (ReviewInvalid, ReviewNotAllowed, ReviewConflict) as exc:
        status = 422 if isinstance(exc, ReviewInvalid) else 409
        return _queue_page(caller, reviews, status, str(exc),
                           {episode_id: {"disposition": disposition, "comment": comment}})
    return RedirectResponse(f"/ui/reviews?recorded={quote(stored.episode_id)}", status_code=303)


@pages.get("/specifications", response_class=HTMLResponse)
def specifications_page(principal: Viewer, container: ContainerDep,
                        reviews: ReviewsDep) -> HTMLResponse:
    """The specification catalogue: every stored revision and how many episodes cite it."""
    counts: dict[str, int] = {}
    for e in reviews.directory.episodes():
        counts[e.specification] = counts.get(e.specification, 0) + 1
    specs = [row | {"registered": datetime.fromisoformat(row["registered_at"])}
             for row in container.catalog.list()]
    return render("specifications.html.j2", principal=principal, nav="specifications",
                  specs=specs, counts=counts)


router.include_router(pages)
