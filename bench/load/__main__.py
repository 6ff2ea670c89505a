"""Command line of the MES load run: prints counts, throughput and latency, then the verdict.

    .venv/bin/python -m bench.load [--clients 100] [--orders 10000] [--retries 0.1]
                                   [--backend postgresql|sqlite] [--seed 1]

Exits 1 if anything was lost, duplicated or failed (each finding is printed).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from bench.databases import scratch_database

from .run import LoadOutcome, run, violations
from .traffic import Latency


def _line(name: str, latency: Latency) -> str:
    return (f"  {name}: n={latency.count}  p50 {latency.p50_ms:.1f} ms  "
            f"p99 {latency.p99_ms:.1f} ms  max {latency.max_ms:.1f} ms")


def _print_figures(backend: str, outcome: LoadOutcome) -> None:
    posts = outcome.posts
    retries = [p for p in posts if p.retry]
    print(f"{backend}: {outcome.clients} MES clients, {len(posts)} posts = "
          f"{len(outcome.orders)} orders + {len(retries)} retries "
          f"({sum(p.in_flight for p in retries)} sent while the original was in flight, "
          f"{sum(bool(p.created) for p in retries)} of those got there first)")
    print(f"  POST /v1/work-orders: {outcome.post_s:.1f} s, {len(posts) / outcome.post_s:,.0f}/s")
    print(_line("POST /v1/work-orders", outcome.post_latency()))
    print(_line("POST, new orders", Latency.of([p.seconds for p in posts if not p.retry])))
    print(_line("POST, retries", Latency.of([p.seconds for p in retries])))
    print(f"  GET /v1/episodes/{{id}}/report (open episodes): {outcome.get_s:.1f} s, "
          f"{len(outcome.reports) / outcome.get_s:,.0f}/s")
    print(_line("GET report", outcome.get_latency()))
    c = outcome.census
    print(f"  ledger: {c.events} events, {c.episode_streams} episode streams, "
          f"{sum(len(s) for s in c.accepted.values())} WorkOrderAccepted for "
          f"{len(c.accepted)} order ids; verify ok: {c.verified}")


def main(argv: list[str] | None = None) -> int:
    """Run the load once; return 1 if anything was lost, duplicated or failed."""
    parser = argparse.ArgumentParser(prog="python -m bench.load",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--clients", type=int, default=100)
    parser.add_argument("--orders", type=int, default=10_000, help="posts, retries included")
    parser.add_argument("--retries", type=float, default=0.1, help="share of posts that retry")
    parser.add_argument("--backend", choices=["postgresql", "sqlite"], default="postgresql")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    if args.orders < 2 or args.clients < 1 or not 0 <= args.retries < 1:
        parser.error("need --orders >= 2, --clients >= 1 and 0 <= --retries < 1")
    with tempfile.TemporaryDirectory() as tmp, scratch_database(args.backend, Path(tmp)) as url:
        outcome = run(url, Path(tmp), args.clients, args.orders, args.retries, args.seed)
    _print_figures(args.backend, outcome)
    found = violations(outcome)
    for problem in found:
        print(f"  VIOLATION: {problem}")
    print("FAIL" if found else "OK: zero lost, zero duplicated, every retry answered with "
          "its order's episode")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
