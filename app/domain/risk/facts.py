"""What an episode's recorded events say it did: scope, statuses, verdict, bin and evidence.

Read from the stored (type, payload) pairs rather than typed events, so that the scorer reads
every method's log (FRAME, exhaustive, vlm_direct) and any schema version that kept these fields.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

# Methods whose logs the scorer can read: FRAME's gated log (exhaustive inspection writes the
# same events), and the direct-VLM baseline's readings and released verdict.
METHODS = ("frame", "exhaustive", "vlm_direct")

StoredEvent = tuple[str, Mapping[str, Any]]


@dataclass(frozen=True)
class EvidenceRecord:
    """One measurement a status rests on: the scan it came from and the region it claims."""

    requirement: str
    scan_command_id: str
    region: str
    admissible: bool


@dataclass(frozen=True)
class EpisodeFacts:
    """An episode's claims. `evidence` maps a leaf requirement to the record its status rests on;
    `relations` maps a relation to the constituents it was formed from; `admitted` is every record
    the episode admitted (FRAME) or based its verdict on (vlm_direct): the records D_f looks at."""

    episode_id: str
    method: str
    outcome: str | None
    sorted_to: str | None
    scope: tuple[str, ...]
    statuses: Mapping[str, bool]
    evidence: Mapping[str, EvidenceRecord] = field(default_factory=dict)
    relations: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    admitted: tuple[EvidenceRecord, ...] = ()
    scan_truth: Mapping[str, str] = field(default_factory=dict)

    @property
    def closed(self) -> bool:
        """True once EpisodeClosed is recorded."""
        return self.outcome is not None

    def as_dict(self) -> dict[str, Any]:
        """JSON form (`from_dict` reads it back)."""
        return {"episode_id": self.episode_id, "method": self.method, "outcome": self.outcome,
                "sorted_to": self.sorted_to, "scope": list(self.scope),
                "statuses": dict(self.statuses),
                "evidence": {r: _record_dict(e) for r, e in self.evidence.items()},
                "relations": {r: list(qs) for r, qs in self.relations.items()},
                "admitted": [_record_dict(e) for e in self.admitted],
                "scan_truth": dict(self.scan_truth)}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> EpisodeFacts:
        """The facts from their JSON form."""
        return cls(str(d["episode_id"]), str(d["method"]), d["outcome"], d["sorted_to"],
                   tuple(d["scope"]), {str(r): bool(v) for r, v in d["statuses"].items()},
                   {str(r): _record(r, e) for r, e in d["evidence"].items()},
                   {str(r): tuple(qs) for r, qs in d["relations"].items()},
                   tuple(_record(e["requirement"], e) for e in d["admitted"]),
                   {str(c): str(f) for c, f in d["scan_truth"].items()})

    @classmethod
    def from_events(cls, events: Iterable[StoredEvent],
                    episode_id: str | None = None) -> EpisodeFacts:
        """Fold an episode's stored events (type name, payload) into its facts."""
        log = _Log()
        for type_name, payload in events:
            log.read(type_name, payload)
        eid = episode_id or log.episode_id
        if not eid:
            raise ValueError("no episode id: the log has no WorkOrderAccepted and none was given")
        if log.method == "vlm_direct":
            return log.direct(eid)
        return log.gated(eid)


def _record_dict(e: EvidenceRecord) -> dict[str, Any]:
    return {"requirement": e.requirement, "scan_command_id": e.scan_command_id,
            "region": e.region, "admissible": e.admissible}


def _record(rid: str, d: Mapping[str, Any]) -> EvidenceRecord:
    return EvidenceRecord(str(d.get("requirement", rid)), str(d["scan_command_id"]),
                          str(d["region"]), bool(d["admissible"]))


class _Log:
    """The fields of the events the scorer reads, as they are met."""

    def __init__(self) -> None:
        self.episode_id = ""
        self.method = "frame"
        self.outcome: str | None = None
        self.sorted_to: str | None = None
        self.scope: tuple[str, ...] = ()
        self.statuses: dict[str, bool] = {}
        self.status_scan: dict[str, str] = {}
        self.admitted: list[EvidenceRecord] = []
        self.relations: dict[str, tuple[str, ...]] = {}
        self.truth: dict[str, str] = {}
        self.readings: dict[str, dict[str, EvidenceRecord]] = {}
        self.released: Mapping[str, Any] | None = None

    def read(self, type_name: str, p: Mapping[str, Any]) -> None:
        if type_name == "WorkOrderAccepted":
            self.episode_id = str(p.get("episode_id", ""))
            self.method = str(p.get("method") or "frame")
        elif type_name == "ScopeExpanded":
            self.scope = tuple(p.get("report") or p.get("requirements") or ())
        elif type_name == "ScanAcquired":
            physical = (p.get("provenance") or {}).get("sim_physical_region")
            if physical:
                self.truth[str(p["command_id"])] = str(physical)
        elif type_name == "EvidenceAdmitted":
            self.admitted.append(EvidenceRecord(p["requirement"], p["scan_command_id"],
                                                p["region"], True))
        elif type_name == "RelationEvaluated":
            # A relation with failures (or no value) is recorded as failed: no evidence.
            if p.get("value_mm") is not None and not p.get("failures"):
                self.relations.setdefault(p["requirement"], tuple(p["constituents"]))
        elif type_name == "ConformanceEvaluated":
            self.statuses = {row["requirement"]: bool(row["conforming"]) for row in p["statuses"]}
            self.status_scan = {row["requirement"]: row["scan_command_id"]
                                for row in p["statuses"] if row.get("scan_command_id")}
        elif type_name == "ReadingsTaken":
            taken = self.readings.setdefault(p["scan_command_id"], {})
            for row in p.get("readings", ()):
                taken.setdefault(row["requirement"], EvidenceRecord(
                    row["requirement"], p["scan_command_id"], p["region"],
                    bool(row.get("admissible")) and row.get("value_mm") is not None))
        elif type_name == "DirectVerdictReleased":
            self.released = p
        elif type_name == "EpisodeClosed":
            self.outcome, self.sorted_to = p["outcome"], p.get("sorted_to")

    def gated(self, eid: str) -> EpisodeFacts:
        """FRAME-style log: a status rests on the admitted record the evaluator cited."""
        evidence: dict[str, EvidenceRecord] = {}
        for rec in self.admitted:
            cited = self.status_scan.get(rec.requirement)
            held = evidence.get(rec.requirement)
            if held is None or (cited == rec.scan_command_id != held.scan_command_id):
                evidence[rec.requirement] = rec
        return EpisodeFacts(eid, self.method, self.outcome, self.sorted_to, self.scope,
                            dict(self.statuses), evidence, dict(self.relations),
                            tuple(self.admitted), dict(self.truth))

    def direct(self, eid: str) -> EpisodeFacts:
        """vlm_direct log: a status rests on the reading of r in the scan the VLM cited."""
        p = self.released or {}
        evidence: dict[str, EvidenceRecord] = {}
        for rid, cmd in (p.get("based_on") or {}).items():
            rec = self.readings.get(cmd, {}).get(rid) if cmd else None
            if rec is not None:
                evidence[rid] = rec
        relations = {r: tuple(qs) for r, qs in (p.get("constituents") or {}).items() if qs}
        used = tuple(dict.fromkeys(evidence.values()))
        return EpisodeFacts(eid, self.method, self.outcome, self.sorted_to,
                            tuple(p.get("scope") or ()),
                            {str(r): bool(v) for r, v in (p.get("statuses") or {}).items()},
                            evidence, relations, used, dict(self.truth))
