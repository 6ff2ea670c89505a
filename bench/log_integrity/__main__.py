"""Command line of the log-integrity run: one workload per back-end, figures, then the verdict.

    .venv/bin/python -m bench.log_integrity [--writers 10] [--events 1000] [--shared 3]
                                            [--backend sqlite|postgresql|both]

Exits 1 if any back-end broke an invariant (each one is printed).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from bench.databases import scratch_database

from .workload import Outcome, Workload, run, violations


def _print_figures(backend: str, outcome: Outcome) -> None:
    w = outcome.workload
    appends = sum(r.appends for r in outcome.writers)
    print(f"{backend}: {w.writers} writers x {w.events} events = {w.total} events "
          f"in {appends} appends ({len(outcome.ledger_streams)} streams, {w.shared} shared)")
    print(f"  appended in {outcome.append_s:.2f} s: {w.total / outcome.append_s:,.0f} events/s, "
          f"{appends / outcome.append_s:,.0f} appends/s; "
          f"{outcome.conflicts} version races lost and retried")
    print(f"  live reader: {outcome.live.position} events seen once in position order in "
          f"{outcome.read_s:.2f} s ({outcome.reads_while_writing} pages read while writing); "
          f"{outcome.beyond_head} beyond the head")
    print(f"  catch-up reader: started at position {outcome.late_started_at}, reached "
          f"{outcome.late.position}; equals live: {outcome.late == outcome.live}")
    print(f"  rebuild from 0: {outcome.rebuilt.position} events in {outcome.rebuild_s:.2f} s "
          f"({outcome.rebuilt.position / outcome.rebuild_s:,.0f} events/s); "
          f"equals live: {outcome.rebuilt == outcome.live}")
    print(f"  ledger verify ok: {outcome.verified}; head {outcome.verified_head[0]} "
          f"{outcome.verified_head[1][:16]}…")


def main(argv: list[str] | None = None) -> int:
    """Run the workload on each chosen back-end; return 1 if any invariant broke."""
    parser = argparse.ArgumentParser(prog="python -m bench.log_integrity",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--writers", type=int, default=10)
    parser.add_argument("--events", type=int, default=1000, help="events per writer")
    parser.add_argument("--shared", type=int, default=3, help="streams every writer appends to")
    parser.add_argument("--page", type=int, default=100, help="live reader's page size")
    parser.add_argument("--backend", choices=["sqlite", "postgresql", "both"], default="both")
    args = parser.parse_args(argv)
    workload = Workload(args.writers, args.events, args.shared, args.page)
    backends: list[str] = (["sqlite", "postgresql"] if args.backend == "both"
                               else [args.backend])
    failed = False
    for backend in backends:
        with tempfile.TemporaryDirectory() as tmp, scratch_database(backend, Path(tmp)) as url:
            outcome = run(url, workload)
        _print_figures(backend, outcome)
        for problem in violations(outcome):
            failed = True
            print(f"  VIOLATION: {problem}")
    print("FAIL" if failed else "OK: every event seen exactly once, in position order, "
          "none missing; every projection equal")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
