"""The specification catalogue: validated specifications stored in the ledger by revision."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from app import lexicons
from app.domain.grounding.embedded import Grounder
from app.domain.spec import Specification, SpecIndex, parse_specification, revision
from app.ledger import Ledger, NewEvent

SPEC_STREAM_PREFIX = "spec-"


class SpecificationNotFound(KeyError):
    """No specification with this revision (or id) is stored."""


@dataclass(frozen=True)
class StoredSpecification:
    """A specification with its revision hash and where it sits in the ledger."""

    spec: Specification
    revision: str
    position: int


class Catalog:
    """Register and look up specifications; each revision is its own ledger stream."""

    def __init__(self, ledger: Ledger) -> None:
        self.ledger = ledger
        self._cache: dict[str, StoredSpecification] = {}
        self._grounders: dict[str, Grounder] = {}

    def register(self, document: Mapping[str, Any], registered_by: str | None = None
                 ) -> tuple[StoredSpecification, bool]:
        """Validate and store a document; returns (stored, created). Same content, same revision.

        `registered_by` is the acting key id; a repeat keeps the first registration's."""
        spec = parse_specification(document)
        rev = revision(spec)
        event = NewEvent("SpecificationRegistered", {
            "id": spec.id, "title": spec.title, "family": spec.family, "revision": rev,
            "document": spec.model_dump(mode="json", by_alias=True),
            "registered_by": registered_by,
        }, idempotency_key=f"spec:{rev}")
        result = self.ledger.append(SPEC_STREAM_PREFIX + rev, 0, [event])
        stored = StoredSpecification(spec, rev, result.events[0].position)
        self._cache[rev] = stored
        return stored, not result.already_appended

    def get(self, rev: str) -> StoredSpecification:
        """The specification with this revision hash."""
        hit = self._cache.get(rev)
        if hit is not None:
            return hit
        events = self.ledger.read_stream(SPEC_STREAM_PREFIX + rev) if _is_hex(rev) else []
        if not events:
            raise SpecificationNotFound(rev)
        doc = events[0].payload["document"]
        stored = StoredSpecification(parse_specification(doc), rev, events[0].position)
        self._cache[rev] = stored
        return stored

    def index(self, rev: str) -> SpecIndex:
        """A SpecIndex for a stored revision."""
        return SpecIndex(self.get(rev).spec)

    def grounder(self, rev: str) -> Grounder:
        """The embedded grounder (newest lexicon) of a stored revision, built once: a stored
        revision never changes."""
        hit = self._grounders.get(rev)
        if hit is None:
            hit = self._grounders[rev] = Grounder(self.index(rev), lexicons.load())
        return hit

    def list(self) -> list[dict[str, Any]]:
        """Summary rows of every stored specification, oldest first."""
        rows = []
        for stream in self.ledger.list_streams(SPEC_STREAM_PREFIX):
            first = self.ledger.read_stream(stream)[0]
            rows.append({k: first.payload[k] for k in ("id", "title", "family", "revision")}
                        | {"registered_at": first.recorded_at.isoformat()})
        return rows


def _is_hex(value: str) -> bool:
    return len(value) == 64 and all(c in "0123456789abcdef" for c in value)
