"""Manual review of UNRESOLVED parts: the reviewer's disposition is itself a ledger event.

The automated cell never turns an UNRESOLVED episode into a verdict; a person does, and that act
must be as traceable as the machine's. Each disposition is one `ReviewDispositionRecorded` event
in its own stream `review-<episode>` (so the episode's stream, and everything replayed from it,
stays exactly what the cell produced), written once at version 0 with the acting key's id.

The queue and the dashboard read an in-memory directory of episode summaries that tails the
global log (`Ledger.read_all`, gap-free), so a page costs the events appended since the last one
rather than a read of every stream.

    ReviewError
     +-- ReviewInvalid        a field of the disposition is not acceptable (`field` names it)
     +-- ReviewNotAllowed     the episode is still open, or closed with a verdict
     +-- ReviewConflict       a different disposition is already recorded
     +-- ReviewNotFound       the episode has no disposition yet
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from typing import Literal, get_args

from app.ledger import ConcurrencyConflict, Ledger, NewEvent, RecordedEvent
from app.service import EPISODE_PREFIX, EpisodeNotFound

REVIEW_PREFIX = "review-"
REVIEW_EVENT = "ReviewDispositionRecorded"
MAX_COMMENT = 4000

Disposition = Literal["ACCEPT", "REJECT", "REWORK", "REINSPECT"]
DISPOSITIONS: tuple[str, ...] = get_args(Disposition)
# What each disposition means on the shop floor; the form and the API docs show these words.
MEANING: dict[str, str] = {
    "ACCEPT": "release as conforming after manual measurement",
    "REJECT": "scrap: the part does not conform (NO-PASS)",
    "REWORK": "send to rework; it returns under a new work order",
    "REINSPECT": "run the automated inspection again under a new work order",
}


class ReviewError(Exception):
    """Base of the errors this module raises on purpose."""


class ReviewInvalid(ReviewError, ValueError):
    """A field of the disposition is not acceptable."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field, self.message = field, message


class ReviewNotAllowed(ReviewError):
    """Only a closed UNRESOLVED episode can be dispositioned."""


class ReviewConflict(ReviewError):
    """The episode already has a different disposition; a disposition is recorded once."""


class ReviewNotFound(ReviewError, KeyError):
    """The episode has no disposition recorded."""


def review_stream(episode_id: str) -> str:
    """The ledger stream holding an episode's disposition."""
    return REVIEW_PREFIX + episode_id


@dataclass(frozen=True)
class Review:
    """A recorded disposition, with where it sits in the ledger."""

    episode_id: str
    disposition: str
    comment: str
    reviewed_by: str | None
    episode_version: int
    position: int
    recorded_at: datetime

    @classmethod
    def of(cls, event: RecordedEvent) -> Review:
        """The disposition an event records."""
        p = event.payload
        return cls(str(p["episode_id"]), str(p["disposition"]), str(p["comment"]),
                   p.get("reviewed_by"), int(p.get("episode_version", 0)), event.position,
                   event.recorded_at)


@dataclass(frozen=True)
class EpisodeSummary:
    """What a list or a queue shows of an episode, taken from its raw events (no fold)."""

    episode_id: str
    order_id: str
    part_serial: str
    specification: str
    specification_id: str
    cell: str
    method: str
    accepted_at: datetime
    events: int = 1
    closed_at: datetime | None = None
    outcome: str | None = None
    unresolved_reason: str | None = None
    uncovered: tuple[str, ...] = ()

    @property
    def closed(self) -> bool:
        """The episode has an EpisodeClosed event."""
        return self.closed_at is not None


@dataclass(frozen=True)
class QueueItem:
    """A closed UNRESOLVED episode waiting for a disposition."""

    episode: EpisodeSummary
    age_seconds: float


def _accepted(episode_id: str, event: RecordedEvent) -> EpisodeSummary:
    p = event.payload
    return EpisodeSummary(episode_id, str(p.get("order_id", "")), str(p.get("part_serial", "")),
                          str(p.get("specification", "")), str(p.get("specification_id", "")),
                          str(p.get("cell", "sim")), str(p.get("method", "frame")),
                          event.recorded_at)


class EpisodeDirectory:
    """Episode summaries and dispositions, kept current by tailing the global log."""

    def __init__(self, ledger: Ledger, batch: int = 1000) -> None:
        self.ledger, self.batch = ledger, batch
        self._lock = threading.Lock()
        self._position = 0
        self._episodes: dict[str, EpisodeSummary] = {}
        self._reviews: dict[str, Review] = {}

    def refresh(self) -> None:
        """Apply every event appended since the last refresh."""
        with self._lock:
            while True:
                batch = self.ledger.read_all(self._position, self.batch)
                for event in batch:
                    self._apply(event)
                    self._position = event.position
                if len(batch) < self.batch:
                    return

    def _apply(self, event: RecordedEvent) -> None:
        stream = event.stream_id
        if stream.startswith(REVIEW_PREFIX) and event.type == REVIEW_EVENT:
            self._reviews[stream[len(REVIEW_PREFIX):]] = Review.of(event)
            return
        if not stream.startswith(EPISODE_PREFIX):
            return
        eid = stream[len(EPISODE_PREFIX):]
        known = self._episodes.get(eid)
        if known is None:
            if event.type == "WorkOrderAccepted":
                self._episodes[eid] = _accepted(eid, event)
            return
        p = event.payload
        changes: dict[str, object] = {"events": known.events + 1}
        if event.type == "EpisodeUnresolved":
            changes |= {"unresolved_reason": str(p.get("reason", "")),
                        "uncovered": tuple(str(r) for r in p.get("uncovered", ()))}
        elif event.type == "EpisodeClosed" and known.closed_at is None:
            changes |= {"closed_at": event.recorded_at, "outcome": str(p.get("outcome"))}
        self._episodes[eid] = replace(known, **changes)  # type: ignore[arg-type]

    def episodes(self) -> list[EpisodeSummary]:
        """Every episode, oldest first."""
        self.refresh()
        return sorted(self._episodes.values(), key=lambda e: (e.accepted_at, e.episode_id))

    def episode(self, episode_id: str) -> EpisodeSummary:
        """One episode's summary."""
        self.refresh()
        try:
            return self._episodes[episode_id]
        except KeyError:
            raise EpisodeNotFound(episode_id) from None

    def review(self, episode_id: str) -> Review | None:
        """The episode's disposition, if one is recorded (as of the last refresh)."""
        return self._reviews.get(episode_id)

    def reviews(self) -> list[Review]:
        """Every recorded disposition, the latest first."""
        self.refresh()
        return sorted(self._reviews.values(), key=lambda r: -r.position)


class ReviewService:
    """Records dispositions of UNRESOLVED episodes and lists those still waiting for one."""

    def __init__(self, ledger: Ledger, directory: EpisodeDirectory | None = None,
                 clock: Callable[[], datetime] | None = None) -> None:
        self.ledger = ledger
        self.directory = directory or EpisodeDirectory(ledger)
        self._clock = clock or (lambda: datetime.now(UTC))

    def record(self, episode_id: str, disposition: str, comment: str,
               reviewed_by: str | None) -> tuple[Review, bool]:
        """Store an episode's disposition once; returns (stored, created). An identical repeat
        by the same key answers with the stored one."""
        disposition, comment = check_disposition(disposition, comment)
        episode = self.directory.episode(episode_id)
        if not episode.closed:
            raise ReviewNotAllowed(f"episode {episode_id!r} is still open (no verdict yet); "
                                   "only a closed UNRESOLVED episode can be dispositioned")
        if episode.outcome != "UNRESOLVED":
            raise ReviewNotAllowed(f"episode {episode_id!r} closed {episode.outcome}, not "
                                   "UNRESOLVED; only UNRESOLVED parts go to manual review")
        event = NewEvent(REVIEW_EVENT, {
            "episode_id": episode_id, "disposition": disposition, "comment": comment,
            "reviewed_by": reviewed_by, "outcome_reviewed": episode.outcome,
            "unresolved_reason": episode.unresolved_reason,
            "episode_version": episode.events}, idempotency_key=f"review:{episode_id}")
        try:
            result = self.ledger.append(review_stream(episode_id), 0, [event])
            stored, created = Review.of(result.events[0]), not result.already_appended
        except ConcurrencyConflict:
            first = self.ledger.read_stream(review_stream(episode_id))[0]
            stored, created = Review.of(first), False
        self.directory.refresh()
        if not created and (stored.disposition, stored.comment, stored.reviewed_by) != (
                disposition, comment, reviewed_by):
            raise ReviewConflict(
                f"episode {episode_id!r} was already dispositioned {stored.disposition} by key "
                f"{stored.reviewed_by} at {stored.recorded_at.isoformat()} (ledger position "
                f"{stored.position}); a disposition is recorded once")
        return stored, created

    def review(self, episode_id: str) -> Review:
        """The recorded disposition of an episode."""
        self.directory.episode(episode_id)
        found = self.directory.review(episode_id)
        if found is None:
            raise ReviewNotFound(episode_id)
        return found

    def queue(self) -> list[QueueItem]:
        """Closed UNRESOLVED episodes without a disposition, the longest waiting first."""
        now = self._clock()
        waiting = [e for e in self.directory.episodes()
                   if e.outcome == "UNRESOLVED" and self.directory.review(e.episode_id) is None]
        waiting.sort(key=lambda e: (e.closed_at or now, e.episode_id))
        return [QueueItem(e, max(0.0, (now - (e.closed_at or now)).total_seconds()))
                for e in waiting]


def check_disposition(disposition: str, comment: str) -> tuple[str, str]:
    """The disposition in its canonical form and the trimmed comment, or ReviewInvalid."""
    value = disposition.strip()
    if value not in DISPOSITIONS:
        raise ReviewInvalid("disposition", f"{disposition!r} is not one of "
                                           f"{', '.join(DISPOSITIONS)}")
    text = comment.strip()
    if not text:
        raise ReviewInvalid("comment", "a comment is required: say what was checked and why")
    if len(text) > MAX_COMMENT:
        raise ReviewInvalid("comment", f"{len(text)} characters; at most {MAX_COMMENT}")
    bad = next((c for c in text if (ord(c) < 32 and c not in "\n\r\t")
                or 0xD800 <= ord(c) <= 0xDFFF), None)
    if bad is not None:
        raise ReviewInvalid("comment", f"contains the control character U+{ord(bad):04X}")
    return value, text
