"""Grounding on instructions in users' words: exact, over-inclusive, abstained, omitted.

The corpus (`corpus/<workpiece>.yaml`) was written by people who saw only each workpiece's
drawing sheet (`bench.grounding.drawing`: faces, features, requirements and functional notes,
without any concept's aliases), in operators' and engineers' words: synonyms, indirect
function, references by number, ordinal and geometry, typos, several sentences, politeness,
and refusals (what no requirement covers). Each groundable instruction carries its minimum
required scope.

A fixed 30 % of the corpus, chosen by a hash of workpiece and text, is held out: the lexicon
and the grounder are never tuned against it, and it is reported separately (`--show` prints
the outcome of single instructions of the tuning split only).

Per instruction, with S the scope (Expand_S of what the grounder proposed) and R the minimum
(Expand_S of the required requirements: a consistency check brings the measurements it
compares): exact (S = R), over-inclusive (R within S, with the extra requirements, reported as
a share of R), abstained (no scope),
omitted (a scope missing part of R: the dangerous case); for a refusal case, inspected (any
scope at all) or refused.

    .venv/bin/python -m bench.grounding.paraphrase [--grounder embedded-v2|vocabulary-v1]
                                                  [--show abstained|omitted|over|inspected]
"""

from __future__ import annotations

import argparse
import hashlib
from collections import defaultdict
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import yaml

from app import lexicons
from app.domain.grounding.embedded import Grounder
from app.domain.scope import expand, ground_by_vocabulary
from app.domain.spec import SpecIndex
from bench.grounding.drawing import load

CORPUS = Path(__file__).resolve().parent / "corpus"
HELD_OUT_PERCENT = 30
OUTCOMES = ("exact", "over", "abstained", "omitted")


@dataclass(frozen=True)
class Case:
    """One corpus instruction."""

    workpiece: str
    family: str
    text: str
    required: frozenset[str] | None      # None: must be refused
    style: str

    @property
    def held_out(self) -> bool:
        """In the held-out split (a fixed hash of workpiece and text)."""
        digest = hashlib.sha256(f"{self.workpiece}\n{self.text}".encode()).hexdigest()
        return int(digest, 16) % 100 < HELD_OUT_PERCENT


def corpus() -> list[Case]:
    """Every instruction of the corpus, checked against its specification."""
    cases = []
    for path in sorted(CORPUS.glob("*.yaml")):
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
        spec = load(document["workpiece"])
        known = {r.id for r in spec.requirements}
        for item in document["instructions"]:
            required = None if item.get("refuse") else frozenset(item["required"])
            if required is not None and not required <= known:
                raise ValueError(f"{path.name}: {item['text']!r} requires unknown "
                                 f"{sorted(required - known)}")
            cases.append(Case(document["workpiece"], spec.family, str(item["text"]), required,
                              str(item.get("style", ""))))
    return cases


def scope_of(case: Case, grounder: str, cache: dict[str, object]) -> tuple[set[str] | None, str]:
    """The grounded scope (None: abstained or refused) and the grounder's reason."""
    key = case.workpiece
    if key not in cache:
        index = SpecIndex(load(case.workpiece))
        cache[key] = (index, Grounder(index, lexicons.load()))
    index, embedded = cache[key]  # type: ignore[misc]
    if grounder == "vocabulary-v1":
        concepts = ground_by_vocabulary(case.text, index.spec).concepts
        return (set(expand(index, concepts)) or None), ""
    g = embedded.ground(case.text)
    if g.abstained:
        return None, g.abstained
    return set(expand(index, g.concepts, g.requirements)), ""


def minimum_scope(case: Case) -> frozenset[str]:
    """The required requirements with what S declares they need (Expand_S: a consistency or
    spacing check brings the measurements it compares), the least a correct scope holds."""
    if not case.required:
        return frozenset()
    return frozenset(expand(_index(case.workpiece), (), case.required))


@cache
def _index(workpiece: str) -> SpecIndex:
    return SpecIndex(load(workpiece))


def classify(case: Case, scope: set[str] | None) -> str:
    """exact | over | abstained | omitted for a groundable case; refused | inspected else."""
    if case.required is None:
        return "refused" if not scope else "inspected"
    if not scope:
        return "abstained"
    if not case.required <= scope:
        return "omitted"
    return "exact" if scope == minimum_scope(case) else "over"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grounder", default="embedded-v2",
                        choices=("embedded-v2", "vocabulary-v1"))
    parser.add_argument("--show", choices=("abstained", "omitted", "over", "inspected",
                                           "refused", "exact"), action="append", default=[])
    args = parser.parse_args(argv)
    cache: dict[str, object] = {}
    rows: dict[tuple[str, str], dict[str, int]] = defaultdict(lambda: defaultdict(int))
    extra: dict[tuple[str, str], list[float]] = defaultdict(list)
    for case in corpus():
        split = "held-out" if case.held_out else "tuning"
        scope, reason = scope_of(case, args.grounder, cache)
        outcome = classify(case, scope)
        for key in ((split, case.workpiece), (split, f"family {case.family}"), (split, "ALL")):
            rows[key][outcome] += 1
            if outcome == "over" and case.required:
                least = minimum_scope(case)
                extra[key].append(len((scope or set()) - least) / len(least))
            elif outcome == "exact":
                extra[key].append(0.0)
        if split == "tuning" and outcome in args.show:
            missing = sorted((case.required or set()) - (scope or set()))
            surplus = sorted((scope or set()) - minimum_scope(case))
            print(f"[{outcome}] {case.workpiece}: {case.text!r}"
                  + (f"\n    reason: {reason}" if reason else "")
                  + (f"\n    missing: {missing}" if outcome == "omitted" else "")
                  + (f"\n    extra: {surplus}" if outcome in ("over", "inspected") else ""))
    header = (f"{'split':9} {'workpiece / family':22} {'n':>4} {'exact':>6} {'over':>5} "
              f"{'abst':>5} {'omit':>5} {'abst%':>6} {'extra%':>7} {'refusals':>9} "
              f"{'inspected':>9}")
    print(f"grounder {args.grounder}; corpus {len(corpus())} instructions, "
          f"{HELD_OUT_PERCENT} % held out")
    print(header)
    for split in ("tuning", "held-out"):
        for key in sorted(k for k in rows if k[0] == split):
            r = rows[key]
            n = sum(r[o] for o in OUTCOMES)
            refusals = r["refused"] + r["inspected"]
            ex = extra[key]
            print(f"{split:9} {key[1]:22} {n:4d} {r['exact']:6d} {r['over']:5d} "
                  f"{r['abstained']:5d} {r['omitted']:5d} "
                  f"{100 * r['abstained'] / max(n, 1):6.1f} "
                  f"{100 * sum(ex) / max(len(ex), 1):7.1f} {refusals:9d} {r['inspected']:9d}")


if __name__ == "__main__":
    main()
