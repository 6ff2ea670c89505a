"""A read model of the global log that checks, event by event, that the log reads back whole.

The projection keeps what the ledger itself can answer (each stream's version, the streams in
order of their first event, the chain head) plus, for the benchmark's events, the last sequence
number seen from each writer. Folding an event that does not extend the projection exactly
raises `LogBreach`, so a projection that reaches the head is proof that the reader saw every
event once, in position order, with every writer's events in the order it wrote them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from app.ledger import RecordedEvent
from app.ledger.canonical import GENESIS_HASH


class LogBreach(AssertionError):
    """The log, as read, skipped, repeated or reordered an event."""


@dataclass
class LogProjection:
    """Stream versions, stream order, chain head and per-writer progress, up to `position`."""

    position: int = 0
    head_hash: str = GENESIS_HASH
    versions: dict[str, int] = field(default_factory=dict)
    streams: list[str] = field(default_factory=list)
    writers: dict[int, int] = field(default_factory=dict)

    def apply(self, event: RecordedEvent) -> None:
        """Fold the next event of the log; raise LogBreach unless it is exactly the next one."""
        if event.position != self.position + 1:
            raise LogBreach(f"expected position {self.position + 1}, read {event.position}")
        if event.prev_hash != self.head_hash:
            raise LogBreach(f"position {event.position} does not link to the hash before it")
        version = self.versions.get(event.stream_id, 0)
        if event.version != version + 1:
            raise LogBreach(f"stream {event.stream_id} went from version {version} to "
                            f"{event.version} at position {event.position}")
        writer = event.payload.get("writer")
        if isinstance(writer, int):
            last = self.writers.get(writer, -1)
            if event.payload.get("seq") != last + 1:
                raise LogBreach(f"writer {writer} wrote seq {last + 1} next, the log has "
                                f"{event.payload.get('seq')} at position {event.position}")
            self.writers[writer] = last + 1
        if version == 0:
            self.streams.append(event.stream_id)
        self.versions[event.stream_id] = event.version
        self.position, self.head_hash = event.position, event.hash

    def events_by_writer(self) -> dict[int, int]:
        """How many events of each writer the projection has seen."""
        return {writer: last + 1 for writer, last in self.writers.items()}
