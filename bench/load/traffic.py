"""The MES side of the load run: which order each post sends, the clients, and latencies.

All clients run in one asyncio event loop, so the order book needs no lock: between two
awaits a client alone takes the next slot, picks an earlier order to retry, or marks one
answered. Latency is the wall time of one request as the client sees it (connection reused).
"""

from __future__ import annotations

import asyncio
import math
import random
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import httpx

ORDER_PREFIX = "WO-LOAD"


@dataclass(frozen=True)
class Posted:
    """One POST /v1/work-orders as the client saw it (status 0: no HTTP answer at all)."""

    order_id: str
    retry: bool
    in_flight: bool
    status: int
    episode_id: str | None
    created: bool | None
    seconds: float


@dataclass(frozen=True)
class Fetched:
    """One GET of an order's report; `names_it` when the report is of that order and episode."""

    order_id: str
    status: int
    names_it: bool
    seconds: float


@dataclass(frozen=True)
class Latency:
    """Nearest-rank percentiles of a set of request times, in milliseconds."""

    count: int
    p50_ms: float
    p99_ms: float
    max_ms: float

    @classmethod
    def of(cls, seconds: list[float]) -> Latency:
        """Percentiles of `seconds` (must not be empty)."""
        ranked = sorted(seconds)

        def rank(q: float) -> float:
            return 1000 * ranked[max(0, math.ceil(q * len(ranked)) - 1)]

        return cls(len(ranked), rank(0.50), rank(0.99), 1000 * ranked[-1])


class OrderBook:
    """The N posts of a run: exactly round(N * retry_share) of them retries of earlier orders.

    Which slots are retries is fixed by the seed; which order a retry repeats is drawn when a
    client takes the slot, among the orders already sent, answered or not.
    """

    def __init__(self, posts: int, retry_share: float, specification: str, seed: int) -> None:
        self._rng = random.Random(seed)
        retries = round(posts * retry_share)
        self._retry_slots = set(self._rng.sample(range(1, posts), retries)) if posts > 1 else set()
        self._posts, self._next = posts, 0
        self._specification = specification
        self.sent: list[str] = []
        self._answered: set[str] = set()

    def take(self) -> tuple[dict[str, Any], bool, bool] | None:
        """The next post's body, whether it is a retry, and whether its original is in flight."""
        if self._next >= self._posts:
            return None
        slot = self._next
        self._next += 1
        if slot in self._retry_slots:
            order_id = self._rng.choice(self.sent)
            return self.body(order_id), True, order_id not in self._answered
        order_id = f"{ORDER_PREFIX}-{len(self.sent):06d}"
        self.sent.append(order_id)
        return self.body(order_id), False, False

    def body(self, order_id: str) -> dict[str, Any]:
        """The work order an MES posts for `order_id`; identical on every retry."""
        return {"order_id": order_id, "specification": self._specification,
                "instruction": "check every feature of the cube",
                "part_serial": "P-" + order_id.rsplit("-", 1)[-1]}

    def answered(self, order_id: str) -> None:
        """Note that some post of `order_id` has had its reply."""
        self._answered.add(order_id)


def _clients(base: str, token: str, count: int) -> list[httpx.AsyncClient]:
    headers = {"authorization": f"Bearer {token}"}
    limits = httpx.Limits(max_connections=1, max_keepalive_connections=1)
    return [httpx.AsyncClient(base_url=base, headers=headers, timeout=60, limits=limits)
            for _ in range(count)]


async def _post(http: httpx.AsyncClient, book: OrderBook, out: list[Posted]) -> None:
    while (slot := book.take()) is not None:
        body, retry, in_flight = slot
        began = time.perf_counter()
        try:
            r = await http.post("/v1/work-orders", json=body)
        except httpx.HTTPError:
            out.append(Posted(body["order_id"], retry, in_flight, 0, None, None,
                              time.perf_counter() - began))
            continue
        seconds = time.perf_counter() - began
        book.answered(body["order_id"])
        answer = r.json() if r.status_code in (200, 201) else {}
        out.append(Posted(body["order_id"], retry, in_flight, r.status_code,
                          answer.get("episode_id"), answer.get("created"), seconds))


async def post_orders(base: str, token: str, clients: int, book: OrderBook
                      ) -> tuple[list[Posted], float]:
    """Every post of `book`, shared by `clients` concurrent clients; and the wall time."""
    out: list[Posted] = []
    pool = _clients(base, token, clients)
    try:
        began = time.perf_counter()
        await asyncio.gather(*(_post(http, book, out) for http in pool))
        return out, time.perf_counter() - began
    finally:
        await asyncio.gather(*(http.aclose() for http in pool))


async def _fetch(http: httpx.AsyncClient, todo: Iterator[tuple[str, str]],
                 out: list[Fetched]) -> None:
    for order_id, episode_id in todo:
        began = time.perf_counter()
        try:
            r = await http.get(f"/v1/episodes/{episode_id}/report")
        except httpx.HTTPError:
            out.append(Fetched(order_id, 0, False, time.perf_counter() - began))
            continue
        seconds = time.perf_counter() - began
        report = r.json() if r.status_code == 200 else {}
        names_it = (report.get("order_id"), report.get("episode_id")) == (order_id, episode_id)
        out.append(Fetched(order_id, r.status_code, names_it, seconds))


async def fetch_reports(base: str, token: str, clients: int, episodes: dict[str, str]
                        ) -> tuple[list[Fetched], float]:
    """GET the report of every (order id -> episode id), by `clients` concurrent clients."""
    out: list[Fetched] = []
    todo = iter(episodes.items())   # shared: each client takes the next pair
    pool = _clients(base, token, clients)
    try:
        began = time.perf_counter()
        await asyncio.gather(*(_fetch(http, todo, out) for http in pool))
        return out, time.perf_counter() - began
    finally:
        await asyncio.gather(*(http.aclose() for http in pool))
