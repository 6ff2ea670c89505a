"""One load run: start the API on an empty ledger, drive the MES clients, count the ledger.

The API is the real `frame serve` process (`app.processes.start_api`); the benchmark process
issues an MES key and an engineer's key straight into the ledger, registers the cube
specification, then runs the two phases of `traffic`. The census afterwards reads the whole log
by position, independent of the API's answers.
"""

from __future__ import annotations

import asyncio
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import httpx

from app.access import LOCAL_OPERATOR, AccessService
from app.harness import SPECS
from app.ledger import Ledger
from app.processes import service_env, start_api, stop
from app.service import EPISODE_PREFIX, stream_of

from .traffic import Fetched, Latency, OrderBook, Posted, fetch_reports, post_orders

SPECIFICATION = "cube-l1"
CENSUS_PAGE = 5000


@dataclass(frozen=True)
class Census:
    """What the ledger holds after the run."""

    accepted: dict[str, list[str]]
    episode_streams: int
    events: int
    verified: bool


@dataclass(frozen=True)
class LoadOutcome:
    """The posts, the report fetches, their wall times and the ledger's census."""

    clients: int
    posts: list[Posted]
    post_s: float
    reports: list[Fetched]
    get_s: float
    census: Census

    @property
    def orders(self) -> list[str]:
        """Distinct order ids posted, in the order they were first sent."""
        return list(dict.fromkeys(p.order_id for p in self.posts))

    def post_latency(self) -> Latency:
        """Latency of every POST /v1/work-orders that was answered."""
        return Latency.of([p.seconds for p in self.posts if p.status])

    def get_latency(self) -> Latency:
        """Latency of every GET /v1/episodes/{id}/report that was answered."""
        return Latency.of([f.seconds for f in self.reports if f.status])


def census(ledger: Ledger) -> Census:
    """Every WorkOrderAccepted by order id (the streams holding one), read page by page."""
    accepted: dict[str, list[str]] = defaultdict(list)
    position = events = 0
    while page := ledger.read_all(position, CENSUS_PAGE):
        for event in page:
            if event.type == "WorkOrderAccepted":
                accepted[event.payload["order_id"]].append(event.stream_id)
        position, events = page[-1].position, events + len(page)
    return Census(dict(accepted), len(ledger.list_streams(EPISODE_PREFIX)), events,
                  ledger.verify().ok)


def run(url: str, data_dir: Path, clients: int, orders: int, retry_share: float = 0.1,
        seed: int = 1) -> LoadOutcome:
    """`orders` posts by `clients` concurrent MES clients against a fresh API on `url`."""
    ledger = Ledger(url)
    try:
        access = AccessService(ledger)
        mes_token = access.issue(("mes",), "load: MES clients", LOCAL_OPERATOR)[1]
        engineer_token = access.issue(("engineer",), "load: setup", LOCAL_OPERATOR)[1]
        api, base = start_api(service_env(data_dir, url), data_dir / "logs" / "api.log")
        try:
            revision = _register(base, engineer_token)
            book = OrderBook(orders, retry_share, revision, seed)
            posts, post_s = asyncio.run(post_orders(base, mes_token, clients, book))
            episodes = {p.order_id: p.episode_id for p in posts
                        if p.created and p.episode_id is not None}
            reports, get_s = asyncio.run(fetch_reports(base, mes_token, clients, episodes))
        finally:
            stop(api)
        return LoadOutcome(clients, posts, post_s, reports, get_s, census(ledger))
    finally:
        ledger.dispose()


def _register(base: str, token: str) -> str:
    r = httpx.post(f"{base}/v1/specifications", timeout=60,
                   content=(SPECS / f"{SPECIFICATION}.yaml").read_bytes(),
                   headers={"content-type": "application/yaml",
                            "authorization": f"Bearer {token}"})
    r.raise_for_status()
    return str(r.json()["revision"])


def violations(outcome: LoadOutcome) -> list[str]:
    """Every lost or duplicated order, failed request and mismatched answer of the run."""
    found: list[str] = []
    failed = [p for p in outcome.posts if p.status not in (200, 201)]
    if failed:
        statuses = sorted({p.status for p in failed})
        found.append(f"{len(failed)} posts not answered 200/201 (statuses {statuses})")
    by_order: dict[str, list[Posted]] = defaultdict(list)
    for p in outcome.posts:
        by_order[p.order_id].append(p)
    for order_id, posts in by_order.items():
        created = [p for p in posts if p.created]
        others = [p for p in posts if not p.created]
        if len(created) != 1 or created[0].status != 201:
            found.append(f"order {order_id}: {len(created)} posts answered 'created'")
        if any(p.status != 200 for p in others):
            found.append(f"order {order_id}: a repeat was answered {[p.status for p in others]}")
        if len({p.episode_id for p in posts}) != 1:
            found.append(f"order {order_id}: answered with episodes "
                         f"{sorted({str(p.episode_id) for p in posts})}")
    accepted = outcome.census.accepted
    lost = set(by_order) - set(accepted)
    if lost:
        found.append(f"{len(lost)} orders have no episode in the ledger, e.g. {min(lost)}")
    for order_id, streams in accepted.items():
        answered = by_order.get(order_id, [])
        if len(streams) != 1:
            found.append(f"order {order_id}: accepted {len(streams)} times ({streams})")
        elif answered and streams[0] != stream_of(str(answered[0].episode_id)):
            found.append(f"order {order_id}: stored on {streams[0]}, answered with another")
    if outcome.census.episode_streams != len(by_order):
        found.append(f"{outcome.census.episode_streams} episode streams for "
                     f"{len(by_order)} orders")
    bad_reports = [f for f in outcome.reports if f.status != 200 or not f.names_it]
    if bad_reports or len(outcome.reports) != len(by_order):
        found.append(f"{len(outcome.reports)} reports fetched for {len(by_order)} orders, "
                     f"{len(bad_reports)} not 200 or not naming their order")
    if not outcome.census.verified:
        found.append("ledger verify found problems")
    return found
