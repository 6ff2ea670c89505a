"""What the dashboard pages show: list filters, timeline rows and the words for durations.

The pages are for people, so a filter value that cannot be understood is answered with the form
and a message naming the field, never an error trace; everything here is plain data in, plain
data out, and the routes only render it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from datetime import UTC, date, datetime, time, timedelta
from typing import Any

from app.reviews import EpisodeSummary

OUTCOMES = ("PASS", "NO-PASS", "UNRESOLVED", "OPEN")
MAX_ROWS = 500
_MAX_FILTER = 128


class FilterInvalid(ValueError):
    """A filter value of the episode list cannot be understood; `field` names it."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field, self.message = field, message


@dataclass(frozen=True)
class EpisodeFilter:
    """The episode list's filters; an empty field matches everything."""

    cell: str = ""
    outcome: str = ""
    spec: str = ""
    date_from: date | None = None
    date_to: date | None = None

    @classmethod
    def parse(cls, query: Mapping[str, str]) -> EpisodeFilter:
        """Filters from a page's query string, or FilterInvalid naming the bad field."""
        def text(name: str) -> str:
            value = query.get(name, "").strip()
            if len(value) > _MAX_FILTER:
                raise FilterInvalid(name, f"at most {_MAX_FILTER} characters")
            if any(ord(c) < 32 for c in value):
                raise FilterInvalid(name, "contains a control character")
            return value

        outcome = text("outcome").upper()
        if outcome and outcome not in OUTCOMES:
            raise FilterInvalid("outcome", f"{outcome!r} is not one of {', '.join(OUTCOMES)}")
        first, last = _day(query, "from"), _day(query, "to")
        if first and last and first > last:
            raise FilterInvalid("to", f"{last.isoformat()} is before from {first.isoformat()}")
        return cls(text("cell"), outcome, text("spec"), first, last)

    def matches(self, e: EpisodeSummary) -> bool:
        """Whether an episode passes every filter (dates are the UTC day it was accepted)."""
        if self.cell and e.cell != self.cell:
            return False
        if self.outcome and (e.outcome or "OPEN") != self.outcome:
            return False
        if self.spec and self.spec not in (e.specification_id, e.specification) and not (
                len(self.spec) >= 8 and e.specification.startswith(self.spec)):
            return False
        start = datetime.combine(self.date_from, time(), UTC) if self.date_from else None
        end = (datetime.combine(self.date_to, time(), UTC) + timedelta(days=1)
               if self.date_to else None)
        return (start is None or e.accepted_at >= start) and (end is None or e.accepted_at < end)

    def as_query(self) -> dict[str, str]:
        """The filters as the form shows them."""
        return {"cell": self.cell, "outcome": self.outcome, "spec": self.spec,
                "from": self.date_from.isoformat() if self.date_from else "",
                "to": self.date_to.isoformat() if self.date_to else ""}


def _day(query: Mapping[str, str], name: str) -> date | None:
    value = query.get(name, "").strip()
    if not value:
        return None
    try:
        return date.fromisoformat(value)
    except ValueError:
        raise FilterInvalid(name, f"{value[:40]!r} is not a date (YYYY-MM-DD)") from None


def select(episodes: Sequence[EpisodeSummary], flt: EpisodeFilter
           ) -> tuple[list[EpisodeSummary], int]:
    """Matching episodes, newest first, at most MAX_ROWS; with the number that matched."""
    hits = [e for e in episodes if flt.matches(e)]
    hits.reverse()
    return hits[:MAX_ROWS], len(hits)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, list | tuple):
        return ", ".join(str(v) for v in value) or "none"
    return str(value)


def describe(event_type: str, p: Mapping[str, Any]) -> str:
    """A one-line human reading of an episode event for the timeline."""
    if event_type == "WorkOrderAccepted":
        return f"order {p.get('order_id')}, part {p.get('part_serial')}, method {p.get('method')}"
    if event_type == "ActionDispatched":
        inner = p.get("payload") or {}
        target = next((f"{k} {_fmt(inner[k])}" for k in
                       ("region", "view", "expected_configuration", "bin") if k in inner), "")
        return f"{p.get('action')} → {p.get('role')} {target}".strip()
    if event_type == "EvidenceAdmitted":
        value = p.get("value_mm")
        shown = f" = {value:.4f} mm" if isinstance(value, int | float) else ""
        return f"{p.get('requirement')} on {p.get('region')}{shown}"
    if event_type == "EvidenceRejected":
        return f"{p.get('requirement')} on {p.get('region')}: {_fmt(p.get('failures', []))}"
    if event_type == "ConformanceEvaluated":
        statuses = p.get("statuses") or []
        good = sum(1 for s in statuses if s.get("conforming"))
        return f"{good} of {len(statuses)} requirements conform"
    if event_type in ("VerdictAuthorized", "DirectVerdictReleased"):
        bad = p.get("nonconforming") or []
        return f"{p.get('verdict')}" + (f" (nonconforming: {_fmt(bad)})" if bad else "")
    if event_type == "InstructionGrounded" and p.get("explanation"):
        read = [f"“{s.get('span')}” → {_fmt(s.get('targets') or [s.get('as')])}"
                for s in p["explanation"] if s.get("as") not in ("neutral", "value")]
        head = f"abstained: {p['abstained']}; " if p.get("abstained") else ""
        return head + "; ".join(read) + f" (lexicon {p.get('lexicon')})"
    if event_type == "ScopeExpanded":
        reqs = p.get("requirements") or []
        return f"{len(reqs)} requirements: {_fmt(reqs)}"
    keys = {"InstructionGrounded": ("concepts",), "ScopeGrounded": ("concepts",),
            "LookObserved": ("round", "view"), "RegionsMatched": ("round", "view"),
            "CorrespondenceReleased": ("configuration", "margin"),
            "CorrespondenceAbstained": ("reason",), "ScanAcquired": ("region", "duration_s"),
            "ScanDiagnosed": ("region", "diagnosis", "reason"),
            "ReorientCompleted": ("skill", "reported"), "ReorientVerified": ("configuration",),
            "ReorientUnverified": ("reason",), "PartSorted": ("bin",),
            "EpisodeUnresolved": ("reason",), "EpisodeClosed": ("outcome", "sorted_to"),
            "ModelOutputRejected": ("reason",), "GroundingRejected": ("reason",),
            "ActionFailed": ("action", "error")}.get(event_type, ())
    return ", ".join(f"{k} {_fmt(p[k])}" for k in keys if p.get(k) is not None)


def timeline_row(version: int, event_type: str, recorded_at: datetime,
                 payload: Mapping[str, Any]) -> dict[str, Any]:
    """One timeline row as the page and its poller show it."""
    return {"version": version, "type": event_type, "recorded_at": recorded_at.isoformat(),
            "time": recorded_at.strftime("%H:%M:%S.%f")[:-3], "summary": describe(event_type,
                                                                                  payload)}


def age(seconds: float) -> str:
    """A waiting time in words an operator reads at a glance (`3 min`, `2 h 5 min`, `4 d 1 h`)."""
    s = int(max(0.0, seconds))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min"
    if s < 86400:
        return f"{s // 3600} h {s % 3600 // 60} min"
    return f"{s // 86400} d {s % 86400 // 3600} h"
