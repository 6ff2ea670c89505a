"""The embedded grounder's domain lexicon: one revision's words and phrases, lemmatised.

A revision is a versioned data document (schema frame-lexicon/1) shipped with the service
(`app/lexicons/r<N>.yaml`, loaded by `app.lexicons`); `build` turns one into a Lexicon. An
InstructionGrounded event records the revision's label `r<N>:<hash>`, the hash being the
document's content (`digest_of`), so replay re-reads with exactly the words it was read with.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

from app.domain.grounding.text import Phrase, phrase

SCHEMA = "frame-lexicon/1"
# the reading rules a revision may turn on (app.domain.grounding.embedded reads them)
RULES = frozenset({"landmarks", "sentences", "coordination", "anaphora", "datums",
                   "concept-roles", "geometry", "apposition", "counts",
                   "symbols", "relations"})


@dataclass(frozen=True)
class Sense:
    """A lexicon entry: the phrases that evoke it and what it stands for."""

    name: str
    phrases: tuple[Phrase, ...]
    values: frozenset[str]      # characteristics selected, or feature types named


@dataclass(frozen=True)
class Lexicon:
    """One revision, its phrases lemmatised."""

    revision: int
    digest: str
    characteristics: tuple[Sense, ...]
    features: tuple[Sense, ...]
    roles: tuple[Sense, ...]
    region_words: tuple[Phrase, ...]
    places: tuple[Phrase, ...]
    functions: tuple[Sense, ...]
    relations: frozenset[str]
    ordinals: dict[str, int]
    numbers: dict[str, int]
    number_words: frozenset[str]
    neutral: tuple[Phrase, ...]
    quantifiers: frozenset[str]
    modifiers: tuple[Phrase, ...]
    outside: tuple[Phrase, ...]
    exclusions: tuple[Phrase, ...]
    exits: tuple[Phrase, ...]
    # reading rules a revision turns on (none in r1, so r1 reads as it always did)
    rules: frozenset[str] = frozenset()

    @property
    def label(self) -> str:
        """What an event records: `r<N>:<hash>`."""
        return f"r{self.revision}:{self.digest}"

    def vocabulary(self) -> set[str]:
        """Every single word the lexicon knows (for typo correction)."""
        words: set[str] = set()
        for group in (self.characteristics, self.features, self.roles, self.functions):
            for sense in group:
                for p in sense.phrases:
                    words.update(p.words)
        for p in (*self.region_words, *self.places, *self.neutral, *self.modifiers,
                  *self.outside, *self.exclusions, *self.exits):
            words.update(p.words)
        words.update(self.relations, self.ordinals, self.numbers, self.number_words)
        return {w for w in words if w.isalpha()}


def digest_of(document: Any) -> str:
    """The content hash of a lexicon document (canonical JSON, sha256, 12 hex digits)."""
    canonical = json.dumps(document, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()[:12]


def _senses(section: dict[str, Any], key: str) -> tuple[Sense, ...]:
    out = []
    for name, entry in section.items():
        values = frozenset(v for v in entry.get(key, ()) if v)
        out.append(Sense(name, tuple(phrase(str(p)) for p in entry["phrases"]), values))
    return tuple(out)


def build(document: dict[str, Any]) -> Lexicon:
    """A Lexicon from a frame-lexicon/1 document (ValueError if it is not one)."""
    if document.get("schema") != SCHEMA:
        raise ValueError(f"not a {SCHEMA} document")
    unknown = sorted(set(map(str, document.get("rules", ()))) - RULES)
    if unknown:
        raise ValueError(f"lexicon revision {document.get('revision')}: unknown reading rules "
                         f"{', '.join(unknown)} (known: {', '.join(sorted(RULES))})")
    roles = tuple(Sense(name, tuple(phrase(str(p)) for p in words), frozenset())
                  for name, words in document["roles"].items())
    return Lexicon(
        revision=int(document["revision"]), digest=digest_of(document),
        characteristics=_senses(document["characteristics"], "selects"),
        features=_senses(document["features"], "types"), roles=roles,
        region_words=tuple(phrase(str(p)) for p in document["regions"]["words"]),
        places=tuple(phrase(str(p)) for p in document["regions"]["places"]),
        functions=_senses(document["functions"], "selects"),
        relations=frozenset(w for p in document["relations"] for w in phrase(str(p)).words),
        ordinals={str(k): int(v) for k, v in document["ordinals"].items()},
        numbers={str(k): int(v) for k, v in document["numbers"].items()},
        number_words=frozenset(str(w) for w in document["number_words"]),
        neutral=tuple(phrase(str(p)) for p in document["neutral"]),
        quantifiers=frozenset(str(w) for w in document["quantifiers"]),
        modifiers=tuple(phrase(str(p)) for p in document["modifiers"]),
        outside=tuple(phrase(str(p)) for p in document["outside"]),
        exclusions=tuple(phrase(str(p)) for p in document["exclusions"]),
        exits=tuple(phrase(str(p)) for p in document["exits"]),
        rules=frozenset(str(r) for r in document.get("rules", ())),
    )
