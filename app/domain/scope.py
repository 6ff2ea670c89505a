"""Task scope: grounding contract and deterministic expansion (eq. 2, 8).

A grounder proposes concept identifiers and leaf requirements: the embedded grounder
(`app.domain.grounding`, embedded-v2, the default), a VLM, or the first-generation vocabulary
matcher here (`ground_by_vocabulary`: what older ledgers were grounded by, and what the
vlm_direct baseline's simulated agent reads instructions with). `validate_proposal` rejects any
identifier absent from S, and `expand` follows only the dependencies S declares, so every leaf
requirement in scope is traceable to what the grounder proposed.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from app.domain.spec import Specification, SpecIndex

_TOKEN = re.compile(r"[a-z0-9]+")


class GroundingRejected(ValueError):
    """A grounder named identifiers that S does not declare, or named nothing."""

    def __init__(self, unknown: Iterable[str], reason: str) -> None:
        self.unknown = tuple(unknown)
        super().__init__(reason)


@dataclass(frozen=True)
class Grounding:
    """Concepts a grounder chose for an instruction, with the phrase that matched each."""

    concepts: tuple[str, ...]
    grounder: str
    matched: Mapping[str, str]


def _tokens(text: str) -> tuple[str, ...]:
    out = []
    for tok in _TOKEN.findall(text.lower()):
        out.append(tok[:-1] if len(tok) > 3 and tok.endswith("s") else tok)
    return tuple(out)


def _contains(haystack: tuple[str, ...], needle: tuple[str, ...]) -> bool:
    n = len(needle)
    return n > 0 and any(haystack[i : i + n] == needle for i in range(len(haystack) - n + 1))


def ground_by_vocabulary(instruction: str, spec: Specification) -> Grounding:
    """Embedded deterministic grounder: match concept names and aliases as whole phrases."""
    words = _tokens(instruction)
    matched: dict[str, str] = {}
    for concept in spec.concepts:
        for phrase in (concept.name, concept.id.replace("_", " "), *concept.aliases):
            if _contains(words, _tokens(phrase)):
                matched[concept.id] = phrase
                break
    return Grounding(tuple(matched), "vocabulary-v1", matched)


def validate_grounding(proposed: Iterable[object], index: SpecIndex) -> tuple[str, ...]:
    """Schema check of a grounder output: a non-empty list of concept ids declared in S."""
    concepts, _ = validate_proposal(proposed, (), index)
    return concepts


def validate_proposal(concepts: Iterable[object], requirements: Iterable[object],
                      index: SpecIndex) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Schema check of a grounder output: concept ids and requirement ids declared in S, at
    least one of either."""
    cs, rs = list(concepts), list(requirements)
    unknown = [str(c) for c in cs if not isinstance(c, str) or c not in index.concepts]
    unknown += [str(r) for r in rs if not isinstance(r, str) or r not in index.requirements]
    if unknown:
        raise GroundingRejected(unknown, f"identifiers not declared in S: {', '.join(unknown)}")
    if not cs and not rs:
        raise GroundingRejected((), "the instruction grounded to no concept of S")
    return (tuple(dict.fromkeys(str(c) for c in cs)),
            tuple(dict.fromkeys(str(r) for r in rs)))


def expand(index: SpecIndex, concepts: Iterable[str],
           requirements: Iterable[str] = ()) -> dict[str, str]:
    """Expand_S: the leaf requirements reached from concepts, each with the concept that brought it.

    `requirements` are leaf requirements a grounder selected directly (a characteristic of a
    feature, say); each brings itself and the constituents it relates. The result is ordered by
    the requirement order in S, so the same proposal always produces the same scope, whatever
    order it was made in.
    """
    via: dict[str, str] = {}
    for rid in requirements:
        via.setdefault(rid, rid)
        for constituent in index.requirements[rid].relates:
            via.setdefault(constituent, rid)
    for root in concepts:
        # depth first in declaration order, as a recursion would go, without recursing (a
        # specification may nest concepts thousands deep)
        seen: set[str] = set()
        stack = [root]
        while stack:
            cid = stack.pop()
            if cid in seen:
                continue
            seen.add(cid)
            concept = index.concepts[cid]
            for rid in concept.requirements:
                via.setdefault(rid, root)
                for constituent in index.requirements[rid].relates:   # declared dependencies
                    via.setdefault(constituent, root)
            stack.extend(reversed(concept.includes))
    order = [r.id for r in index.spec.requirements]
    return {rid: via[rid] for rid in order if rid in via}
