"""Ground truth in the ledger, and the risk decomposition over the episodes that carry it.

Each episode's ground truth is one `GroundTruthRecorded` event in its own stream `gt-<episode>`
(so listing the `episode-` streams never sees it): written once at version 0, an identical
re-post answers with the stored event, a different one is a conflict. The decomposition reads
each episode's raw stored events, so it reads every method's log and never folds state.

    GroundTruthError
     +-- GroundTruthNotFound    the episode has no ground truth recorded
     +-- GroundTruthConflict    a different document is already recorded for the episode
     +-- GroundTruthRejected    the document names identifiers the episode's S does not declare
     +-- SelectionInvalid       an explicitly selected episode cannot be scored
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime

from app.bootstrap import Container
from app.catalog import Catalog, SpecificationNotFound
from app.domain.risk import EpisodeFacts, GroundTruth, RiskReport, decompose
from app.ledger import ConcurrencyConflict, Ledger, NewEvent, RecordedEvent
from app.service import EpisodeNotFound, stream_of

GROUND_TRUTH_PREFIX = "gt-"
GROUND_TRUTH_EVENT = "GroundTruthRecorded"


class GroundTruthError(Exception):
    """Base of the errors this module raises on purpose."""


class GroundTruthNotFound(GroundTruthError, KeyError):
    """No ground truth is recorded for this episode."""


class GroundTruthConflict(GroundTruthError):
    """A different ground-truth document is already recorded for this episode."""


class GroundTruthRejected(GroundTruthError):
    """The document does not fit the episode's specification; `field` names the bad entry."""

    def __init__(self, field: str, identifier: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field, self.identifier, self.message = field, identifier, message


class SelectionInvalid(GroundTruthError):
    """An explicitly selected episode is unknown, still open, or has no ground truth."""

    def __init__(self, episode_id: str, reason: str) -> None:
        super().__init__(f"episode {episode_id!r} {reason}")
        self.episode_id, self.reason = episode_id, reason


def ground_truth_stream(episode_id: str) -> str:
    """The ledger stream holding an episode's ground truth."""
    return GROUND_TRUTH_PREFIX + episode_id


@dataclass(frozen=True)
class RecordedGroundTruth:
    """A ground-truth document as stored, with where it sits in the ledger."""

    episode_id: str
    ground_truth: GroundTruth
    position: int
    recorded_at: datetime


@dataclass(frozen=True)
class RiskSelection:
    """The episodes a decomposition covers and those it left out (open), with the report."""

    method: str | None
    requested: tuple[str, ...]
    excluded_open: tuple[str, ...]
    report: RiskReport


class RiskService:
    """Records ground truth and decomposes false-accept risk over closed episodes."""

    def __init__(self, ledger: Ledger, catalog: Catalog) -> None:
        self.ledger, self.catalog = ledger, catalog

    def _episode(self, episode_id: str) -> list[RecordedEvent]:
        recorded = self.ledger.read_stream(stream_of(episode_id))
        if not recorded:
            raise EpisodeNotFound(episode_id)
        return recorded

    def record(self, episode_id: str, gt: GroundTruth, recorded_by: str | None = None
               ) -> tuple[RecordedGroundTruth, bool]:
        """Store an episode's ground truth once; returns (stored, created). `recorded_by` is the
        acting key id."""
        self._check_against_spec(self._episode(episode_id), gt)
        event = NewEvent(GROUND_TRUTH_EVENT,
                         {"episode_id": episode_id, "ground_truth": gt.as_document(),
                          "recorded_by": recorded_by},
                         idempotency_key=f"ground-truth:{episode_id}")
        try:
            result = self.ledger.append(ground_truth_stream(episode_id), 0, [event])
            stored, created = result.events[0], not result.already_appended
        except ConcurrencyConflict:
            stored, created = self.ledger.read_stream(ground_truth_stream(episode_id))[0], False
        recorded = _recorded(stored)
        if not created and recorded.ground_truth != gt:
            raise GroundTruthConflict(
                f"episode {episode_id!r} already has a different ground truth "
                f"(ledger position {recorded.position}); ground truth is recorded once")
        return recorded, created

    def ground_truth(self, episode_id: str) -> RecordedGroundTruth:
        """The recorded ground truth of an episode."""
        self._episode(episode_id)
        stored = self.ledger.read_stream(ground_truth_stream(episode_id))
        if not stored:
            raise GroundTruthNotFound(episode_id)
        return _recorded(stored[0])

    def decomposition(self, method: str | None = None,
                      episodes: Sequence[str] = ()) -> RiskSelection:
        """Score and decompose every closed episode with ground truth (or exactly `episodes`),
        keeping those of `method` when one is given."""
        explicit = tuple(dict.fromkeys(episodes))
        ids = explicit or tuple(s[len(GROUND_TRUTH_PREFIX):]
                                for s in self.ledger.list_streams(GROUND_TRUTH_PREFIX))
        pairs, still_open = [], []
        for eid in ids:
            events = self.ledger.read_stream(stream_of(eid))
            truth = self.ledger.read_stream(ground_truth_stream(eid))
            if explicit and not events:
                raise SelectionInvalid(eid, "is unknown")
            if explicit and not truth:
                raise SelectionInvalid(eid, "has no ground truth")
            facts = EpisodeFacts.from_events([(e.type, e.payload) for e in events], eid)
            if not facts.closed:
                if explicit:
                    raise SelectionInvalid(eid, "is not closed")
                still_open.append(eid)
                continue
            if method is None or facts.method == method:
                pairs.append((facts, _recorded(truth[0]).ground_truth))
        report = decompose(pairs, [method] if method else [])
        return RiskSelection(method, explicit, tuple(still_open), report)

    def _check_against_spec(self, events: list[RecordedEvent], gt: GroundTruth) -> None:
        order = next((e.payload for e in events if e.type == "WorkOrderAccepted"), None)
        if order is None:
            return
        try:
            index = self.catalog.index(str(order["specification"]))
        except SpecificationNotFound:
            return
        for i, rid in enumerate(gt.required):
            if rid not in index.requirements:
                raise GroundTruthRejected(f"required[{i}]", rid,
                                          f"requirement {rid!r} is not declared in S")
        for rid, regions in gt.regions.items():
            for j, f in enumerate(regions):
                if f not in index.regions:
                    raise GroundTruthRejected(f"regions.{rid}[{j}]", f,
                                              f"region {f!r} is not declared in S")
        for cmd, f in gt.scanned.items():
            if f not in index.regions:
                raise GroundTruthRejected(f"scanned.{cmd}", f,
                                          f"region {f!r} is not declared in S")


def record_ground_truth(container: Container, episode_id: str, gt: GroundTruth
                        ) -> tuple[RecordedGroundTruth, bool]:
    """Record an episode's ground truth through a composition root; returns (stored, created)."""
    return RiskService(container.ledger, container.catalog).record(episode_id, gt)


def _recorded(event: RecordedEvent) -> RecordedGroundTruth:
    return RecordedGroundTruth(str(event.payload["episode_id"]),
                               GroundTruth.model_validate(event.payload["ground_truth"]),
                               event.position, event.recorded_at)
