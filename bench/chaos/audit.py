"""After the faults: what the ledger holds, checked against the fault-free reference runs.

Each episode is reduced to an `EpisodeSummary` (outcome, the admitted evidence by requirement,
the conformance status by requirement) in the same way for the chaos ledger and for the
reference cell, so the two compare field by field. Completions are counted from the ledger
itself: every outcome event names the command it completes, so a command executed twice to
completion would show as two outcome events with one command id, and a `done` command with none
as an outcome lost. `frame ledger verify` runs as its own process, as an auditor would run it.

An interrupted motion is never re-run and still spends the reorient budget (DESIGN.md §4), so an
episode whose reference needed its whole budget can end UNRESOLVED under faults. That outcome is
accepted in place of the reference verdict only when the episode recorded a reason, its history
shows a fault (ReorientInterrupted or ActionFailed), and the evidence it lacks is exactly the
requirements it recorded as uncovered; otherwise it counts as a verdict that differs.
"""

from __future__ import annotations

import subprocess
import sys
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from sqlalchemy import func, select

from app.domain.episode import events as ev
from app.ledger import Ledger
from app.ledger.tables import commands
from app.service import stream_of

_PAGE = 1000


@dataclass(frozen=True)
class EpisodeSummary:
    """What an episode concluded and on which evidence."""

    outcome: str | None
    unresolved_reason: str | None
    evidence: dict[str, list[float]]      # requirement -> value_mm of each EvidenceAdmitted
    conforming: dict[str, bool]           # requirement -> status in ConformanceEvaluated
    commands: int                         # outcome events (commands completed)
    uncovered: list[str]                  # requirements EpisodeUnresolved named uncovered
    faults: int                           # ReorientInterrupted and ActionFailed events


def summarize(events: Iterable[ev.Event]) -> EpisodeSummary:
    """Reduce an episode's events to its summary."""
    outcome = reason = None
    evidence: dict[str, list[float]] = {}
    conforming: dict[str, bool] = {}
    uncovered: list[str] = []
    completed = faults = 0
    for e in events:
        if isinstance(e, ev.EvidenceAdmitted):
            evidence.setdefault(e.requirement, []).append(e.value_mm)
        elif isinstance(e, ev.ConformanceEvaluated):
            conforming = {str(s["requirement"]): bool(s["conforming"]) for s in e.statuses}
        elif isinstance(e, ev.EpisodeUnresolved):
            reason, uncovered = e.reason, list(e.uncovered)
        elif isinstance(e, ev.ReorientInterrupted | ev.ActionFailed):
            faults += 1
        elif isinstance(e, ev.EpisodeClosed):
            outcome = e.outcome
        completed += e.is_input and not isinstance(e, ev.WorkOrderAccepted)
    return EpisodeSummary(outcome, reason, evidence, conforming, completed, uncovered, faults)


@dataclass(frozen=True)
class Completions:
    """Commands and their completions, counted from the whole ledger."""

    by_status: dict[str, int]
    outcome_events: int
    duplicated: dict[str, int]            # command id -> outcome events naming it (> 1)
    done_without_outcome: list[str]
    outcome_without_done: list[str]


def completions(ledger: Ledger) -> Completions:
    """Count outcome events per command id over the global log and hold them against the
    commands table."""
    per_command: Counter[str] = Counter()
    after = 0
    while page := ledger.read_all(after_position=after, limit=_PAGE):
        for r in page:
            cls = ev.EVENT_TYPES.get(r.type)
            if cls is not None and cls.is_input and "command_id" in r.payload:
                per_command[str(r.payload["command_id"])] += 1
        after = page[-1].position
    with ledger.engine.connect() as conn:
        by_status = {str(s): int(n) for s, n in conn.execute(
            select(commands.c.status, func.count()).group_by(commands.c.status))}
        done = {str(c) for c in conn.execute(
            select(commands.c.command_id).where(commands.c.status == "done")).scalars()}
    return Completions(
        by_status=by_status, outcome_events=sum(per_command.values()),
        duplicated={c: n for c, n in per_command.items() if n > 1},
        done_without_outcome=sorted(done - set(per_command)),
        outcome_without_done=sorted(set(per_command) - done))


def read_summaries(ledger: Ledger, episodes: Mapping[str, str]) -> dict[str, EpisodeSummary]:
    """Summaries, by order id, of the episodes (order id -> episode id) the ledger holds."""
    out = {}
    for order_id, episode_id in episodes.items():
        recorded = ledger.read_stream(stream_of(episode_id))
        out[order_id] = summarize(ev.from_payload(r.type, r.schema_version, r.payload)
                                    for r in recorded)
    return out


@dataclass
class Comparison:
    """Chaos episodes held against their references; every list names offending order ids."""

    verdict_mismatch: list[str] = field(default_factory=list)
    unclosed: list[str] = field(default_factory=list)
    unresolved: dict[str, str] = field(default_factory=dict)   # order id -> recorded reason
    faulted: list[str] = field(default_factory=list)   # episodes with an interrupted action
    duplicated_evidence: dict[str, list[str]] = field(default_factory=dict)
    missing_evidence: dict[str, list[str]] = field(default_factory=dict)
    extra_evidence: dict[str, list[str]] = field(default_factory=dict)
    status_mismatch: dict[str, list[str]] = field(default_factory=dict)
    identical_values: int = 0          # episodes whose evidence values equal the reference's
    max_value_delta_um: float = 0.0    # largest |chaos - reference| over admitted values

    @property
    def holds(self) -> bool:
        """True when no episode differs from its reference in verdict or evidence."""
        return not (self.verdict_mismatch or self.unclosed or self.duplicated_evidence
                    or self.missing_evidence or self.extra_evidence or self.status_mismatch)


def compare(chaos: dict[str, EpisodeSummary], reference: dict[str, EpisodeSummary]
            ) -> Comparison:
    """Compare each order's chaos summary with its reference (both keyed by order id)."""
    c = Comparison()
    for order_id, ref in sorted(reference.items()):
        got = chaos.get(order_id)
        if got is None or got.outcome is None:
            c.unclosed.append(order_id)
            continue
        if got.faults:
            c.faulted.append(order_id)
        missing = set(ref.evidence) - set(got.evidence)
        excused = (got.outcome == "UNRESOLVED" and ref.outcome != "UNRESOLVED"
                   and bool(got.unresolved_reason) and got.faults > 0
                   and missing == set(got.uncovered))
        if got.outcome == "UNRESOLVED":
            c.unresolved[order_id] = got.unresolved_reason or "(no reason recorded)"
        if got.outcome != ref.outcome and not excused:
            c.verdict_mismatch.append(order_id)
        _note(c.duplicated_evidence, order_id, [r for r, v in got.evidence.items() if len(v) > 1])
        _note(c.missing_evidence, order_id, [] if excused else sorted(missing))
        _note(c.extra_evidence, order_id, sorted(set(got.evidence) - set(ref.evidence)))
        if not excused:
            _note(c.status_mismatch, order_id, sorted(
                r for r in set(ref.conforming) | set(got.conforming)
                if ref.conforming.get(r) != got.conforming.get(r)))
        shared = set(got.evidence) & set(ref.evidence)
        deltas = [abs(a - b) * 1000.0 for r in shared
                  for a, b in zip(got.evidence[r], ref.evidence[r], strict=False)]
        c.identical_values += got.evidence == ref.evidence
        c.max_value_delta_um = max([c.max_value_delta_um, *deltas])
    return c


def _note(into: dict[str, list[str]], order_id: str, requirements: Sequence[str]) -> None:
    if requirements:
        into[order_id] = list(requirements)


@dataclass(frozen=True)
class VerifyResult:
    """`frame ledger verify`'s exit code and output."""

    returncode: int
    output: str

    @property
    def passed(self) -> bool:
        """True when the verifier found no problem."""
        return self.returncode == 0


def verify_ledger(data_dir: Path, database_url: str, timeout_s: float = 600) -> VerifyResult:
    """Run `frame ledger verify` on the run's ledger and blob folder as a separate process."""
    done = subprocess.run(
        [sys.executable, "-m", "app", "ledger", "verify", "--data-dir", str(data_dir),
         "--database-url", database_url],
        capture_output=True, text=True, timeout=timeout_s, check=False)
    return VerifyResult(done.returncode, (done.stdout + done.stderr).strip())
