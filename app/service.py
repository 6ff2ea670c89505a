"""The episode service: fold an episode's events, decide on an input, append it all at once.

This is the transactional-outbox step of DESIGN.md §3: the input event, every decision derived
from it and the commands those decisions dispatch are appended in one ledger transaction, so no
event exists without its command or the reverse. A concurrent writer to the same episode makes
the append conflict; the service then re-reads and decides again.
"""

from __future__ import annotations

import uuid
from dataclasses import dataclass
from functools import lru_cache

from app.catalog import Catalog
from app.domain.episode import events as ev
from app.domain.episode.decide import EpisodeContext, decide
from app.domain.episode.state import EpisodeState, fold
from app.domain.metrology.scan import HeightMap, scan_from_bytes
from app.ledger import (
    AppendResult,
    BlobStore,
    ConcurrencyConflict,
    Ledger,
    NewCommand,
    NewEvent,
    RecordedEvent,
)
from app.mes import deliver_callback

EPISODE_PREFIX = "episode-"
_ORDER_NAMESPACE = uuid.UUID("6f1c2b0e-3d55-4c7e-9a51-0c7b6b1f2a90")


class EpisodeNotFound(KeyError):
    """No episode with this id."""


class WorkOrderConflict(ValueError):
    """An order id was reused with different content."""


def episode_id_for(order_id: str) -> str:
    """Episode ids derive from the MES order id, so a repeated order lands on the same stream."""
    return str(uuid.uuid5(_ORDER_NAMESPACE, order_id))


def stream_of(episode_id: str) -> str:
    """The ledger stream of an episode."""
    return EPISODE_PREFIX + episode_id


@dataclass(frozen=True)
class Episode:
    """An episode as read back: its typed events (with ledger positions) and folded state."""

    episode_id: str
    events: tuple[ev.Event, ...]
    positions: tuple[int, ...]
    recorded: tuple[RecordedEvent, ...]
    state: EpisodeState


class EpisodeService:
    """Accepts work orders and outcomes; the only writer of episode streams."""

    def __init__(self, ledger: Ledger, blobs: BlobStore, catalog: Catalog,
                 max_retries: int = 50, public_base_url: str = "http://127.0.0.1:8000") -> None:
        self.ledger, self.blobs, self.catalog = ledger, blobs, catalog
        self.max_retries = max_retries
        self.public_base_url = public_base_url
        self._context = lru_cache(maxsize=64)(self._make_context)
        self._scans: dict[str, HeightMap] = {}

    def _make_context(self, rev: str) -> EpisodeContext:
        return EpisodeContext.of(self.catalog.get(rev).spec)

    def context(self, rev: str) -> EpisodeContext:
        """Decision context of a specification revision (cached)."""
        return self._context(rev)

    def load_scan(self, sha256: str) -> HeightMap:
        """A stored height map by its content hash (the last few decoded are kept: a blob's
        name is its content, so a verified decode stays valid)."""
        hit = self._scans.pop(sha256, None)
        if hit is None:
            hit = scan_from_bytes(self.blobs.get(sha256))[0]
            for array in (hit.height, hit.code, hit.row_time_s, hit.pose_time_s,
                          hit.pose_v_mm, hit.v_axis_mm):
                if array is not None:
                    array.flags.writeable = False    # shared by later decisions: read-only
        self._scans[sha256] = hit
        while len(self._scans) > 4:
            self._scans.pop(next(iter(self._scans)))
        return hit

    def load_scans(self, event: ev.ScanAcquired) -> list[HeightMap]:
        """The height maps of one acquisition: forward sweep, then the reverse one if any."""
        return [self.load_scan(n) for n in event.sweeps]

    def read(self, episode_id: str) -> Episode:
        """Read and fold an episode."""
        recorded = self.ledger.read_stream(stream_of(episode_id))
        if not recorded:
            raise EpisodeNotFound(episode_id)
        events = tuple(ev.from_payload(r.type, r.schema_version, r.payload) for r in recorded)
        return Episode(episode_id, events, tuple(r.position for r in recorded),
                       tuple(recorded), fold(events))

    def accept(self, order: ev.WorkOrderAccepted) -> tuple[str, bool]:
        """Start an episode for a work order; idempotent on the order id. Returns (id, created)."""
        result = self.submit(order.episode_id, order, idempotency_key=f"order:{order.order_id}")
        first = result.events[0]
        if result.already_appended or first.type != "WorkOrderAccepted":
            stored = ev.from_payload(first.type, first.schema_version, first.payload)
            if not isinstance(stored, ev.WorkOrderAccepted) or (
                    stored.model_copy(update={"accepted_by": None})
                    != order.model_copy(update={"accepted_by": None})):
                raise WorkOrderConflict(
                    f"order '{order.order_id}' was already accepted with different content")
            return order.episode_id, False
        return order.episode_id, True

    def submit(self, episode_id: str, incoming: ev.Event, *,
               complete: tuple[str, str] | None = None,
               idempotency_key: str | None = None) -> AppendResult:
        """Append an input with every decision and command it causes, in one transaction."""
        stream = stream_of(episode_id)
        key = idempotency_key or getattr(incoming, "command_id", None)
        for _ in range(self.max_retries):
            recorded = self.ledger.read_stream(stream)
            events = [ev.from_payload(r.type, r.schema_version, r.payload) for r in recorded]
            state = fold(events)
            order = state.order or incoming
            assert isinstance(order, ev.WorkOrderAccepted)
            scans = (self.load_scans(incoming)
                     if isinstance(incoming, ev.ScanAcquired) and not state.closed
                     and incoming.command_id in state.pending else [])
            decision = decide(self.context(order.specification), state, incoming, scans)
            new = [NewEvent(incoming.type_name(), ev.to_payload(incoming),
                            incoming.schema_version, key)]
            new += [NewEvent(e.type_name(), ev.to_payload(e), e.schema_version)
                    for e in decision.events]
            commands = [NewCommand(c.command_id, stream, c.role, c.type, c.payload)
                        for c in decision.commands]
            closed = [e for e in decision.events if isinstance(e, ev.EpisodeClosed)]
            if closed and order.callback_url:
                # The callback rides in the closing transaction: no close without its callback.
                commands.append(deliver_callback(order, closed[0], self.public_base_url))
            try:
                return self.ledger.append(stream, len(recorded), new, commands=commands,
                                          complete=complete)
            except ConcurrencyConflict:
                continue
        raise ConcurrencyConflict(stream, len(recorded), -1)

    def episode_ids(self) -> list[str]:
        """Every episode id, oldest first."""
        return [s[len(EPISODE_PREFIX):] for s in self.ledger.list_streams(EPISODE_PREFIX)]
