"""Completion-time models of the full-system experiment (paper Fig. exp1 b).

An autonomous episode's time is read from its ledger: every device and model outcome carries
its modelled duration (LOOK 2 s, region matching 0.8 s per view, REORIENT 12 s, SCAN 3 s plus
the sweep, SORT 8 s, a controller decision 4 s), to which come the task-specific preparation
(grounding, expansion and LOOK compilation) and the analysis of every scan on the cell computer.
An unresolved episode is charged the manifest's common timeout, so that failing early does not
look efficient.

Manual part-and-task-specific inspection is not autonomous; it is an engineered reference: an
operator interprets the request and the drawing, positions the part for every face in scope,
configures the profiler's regions, tools and limits for every required characteristic, runs the
scans and writes the report. Its constants are planning figures for a trained operator with a
Keyence LJ-X setup, stated here so the reference can be argued with.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

PREPARATION_S = {"frame": 1.5, "exhaustive": 1.5, "vlm_direct": 0.0}
ANALYSIS_S_PER_SCAN = 1.5

MANUAL_INTERPRET_S = 180.0        # read the work order and the drawing, find the features
MANUAL_CONFIGURE_S = 45.0         # per required characteristic: region, tool, limits
MANUAL_POSITION_S = 60.0          # per face: fixture, align, verify
MANUAL_SCAN_S = 15.0              # per face: run the sweep, check the profile
MANUAL_REPORT_S = 120.0           # write up the statuses and the verdict


def autonomous_seconds(method: str, events: Iterable[tuple[str, Mapping[str, Any]]],
                       outcome: str | None, timeout_s: float) -> float:
    """Completion time of one recorded episode (the timeout when unresolved or unfinished)."""
    if outcome not in ("PASS", "NO-PASS"):
        return timeout_s
    total = PREPARATION_S.get(method, 0.0)
    for kind, payload in events:
        total += float(payload.get("duration_s") or 0.0)
        if kind == "ScanAcquired":
            total += ANALYSIS_S_PER_SCAN
    return min(total, timeout_s)


def manual_seconds(requirements: int, faces: int) -> float:
    """The manual reference for a unit with this many required characteristics and faces."""
    return (MANUAL_INTERPRET_S + MANUAL_CONFIGURE_S * requirements
            + (MANUAL_POSITION_S + MANUAL_SCAN_S) * faces + MANUAL_REPORT_S)
