"""The fault-free reference: each planned episode run alone in an in-process cell.

The reference cell (`app.harness.InProcessCell`) runs the production workers' code one command
at a time on its own SQLite ledger and simulated world, with the same order id, specification,
specimen, start configuration and part seed as the chaos episode, and no sim pacing.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterable
from pathlib import Path

from app.harness import InProcessCell
from bench.chaos.audit import EpisodeSummary, summarize
from bench.chaos.plan import EpisodePlan


def reference_summaries(episodes: Iterable[EpisodePlan]) -> dict[str, EpisodeSummary]:
    """Run every episode without faults; summaries keyed by order id."""
    out = {}
    with tempfile.TemporaryDirectory(prefix="frame-chaos-ref-") as tmp:
        cell = InProcessCell(Path(tmp))
        try:
            for p in episodes:
                episode_id = cell.start(p.order_id, spec=p.spec, specimen=p.specimen,
                                        configuration=p.configuration, seed=p.seed)
                out[p.order_id] = summarize(cell.run(episode_id, max_steps=800).events)
        finally:
            cell.close()
    return out
