"""The embedded grounder (second generation): compositional, explained, abstaining.

An instruction is read as a few requests ("the flatness of the face with the bolt holes, and
the depth of the bore"). Each word is accounted for, as one of:

- a concept of S, by its name, alias or id (S's own vocabulary comes first);
- a characteristic ("warpage" -> flatness, "how deep" -> the depths, "dings" -> defect depth);
- a feature reference: a feature word with a number, an ordinal or an id ("hole 3", "hole
  number 3", "the third hole", "H3", "#3"), or without one ("the bore", "the O-ring groove"),
  narrowed by what it is for ("bolt", "mounting", "locating") and where it is ("on end B");
- a region reference: "face A", "the upright", "the gasket end", or by relation, "the face that
  carries the bolt holes" (the region hosting those features);
- a function ("will it bolt on" -> the assembly concepts; "will it leak" -> the sealing ones;
  "everything on the drawing" -> every requirement, as for a function S does not declare);
- a neutral word (check, please, the ...), a value ("0.03 mm"), or a typo of a word it knows.

A request's scope is the intersection of its characteristics with its references (a
characteristic without a reference of its own borrows its neighbour's, else applies to the
whole part); the instruction's scope is the union, and Expand_S adds what S declares. A word
left unexplained, or a characteristic or reference that selects nothing, makes the grounding
abstain, naming the words: a partial scope is never returned. Extra requirements may be; an
omission may not.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from lemminflect import getAllLemmas
from rapidfuzz.distance import OSA

from app.domain.grounding.lexicon import Lexicon
from app.domain.grounding.text import (
    GDT_SYMBOLS,
    Phrase,
    Token,
    forms_of,
    matches_at,
    phrase,
    tokens,
)
from app.domain.spec import Specification, SpecIndex
from app.domain.spec.model import Requirement

NAME = "embedded-v2"
RELATION_CHARACTERISTICS = frozenset({"spacing", "consistency"})
_SEPARATORS = frozenset({".", ",", ";", ":", "!", "?", "and", "also", "plus", "then", "&",
                         "while", "but"})
_ADDITIONS = frozenset({"including", "include", "includes", "as well as", "along with",
                        "together with", "in addition to", "in addition", "besides", "plus",
                        "also"})
_FEATURE_PREPOSITIONS = frozenset({"on", "of", "in", "at", "from", "near", "by", "across"})
_DECIMAL = re.compile(r"^\d+\.\d+$")


@dataclass(frozen=True)
class Span:
    """One explained stretch of the instruction: what it was read as and what it selects."""

    text: str
    start: int
    end: int
    role: str               # concept | characteristic | feature | region | function | relation
    #                         | number | neutral | value | role
    targets: tuple[str, ...] = ()
    note: str = ""

    def as_dict(self) -> dict[str, object]:
        """The JSON form recorded in InstructionGrounded.explanation."""
        out: dict[str, object] = {"span": self.text, "start": self.start, "end": self.end,
                                  "as": self.role}
        if self.targets:
            out["targets"] = list(self.targets)
        if self.note:
            out["note"] = self.note
        return out


@dataclass(frozen=True)
class EmbeddedGrounding:
    """What the embedded grounder made of an instruction."""

    concepts: tuple[str, ...]
    requirements: tuple[str, ...]
    explanation: tuple[Span, ...]
    lexicon: str
    abstained: str | None = None          # why no scope is offered
    unexplained: tuple[str, ...] = ()     # the words it could not account for
    matched: dict[str, str] = field(default_factory=dict)   # concept -> phrase

    @property
    def grounder(self) -> str:
        """The grounder name recorded in InstructionGrounded."""
        return NAME


# ---- mentions -------------------------------------------------------------------------------


@dataclass
class Mention:
    kind: str               # concept | char | ftype | role | region_word | place | function |
    #                         relation | number | ordinal | number_word | feature_id | letter |
    #                         region_id | neutral | sep | value
    start: int              # token positions [start, end)
    end: int
    value: object = None
    name: str = ""


@dataclass
class Reference:
    """A feature or region reference: what it stands for and the tokens that made it."""

    features: set[str]
    regions: set[str]
    concept: str | None
    start: int
    end: int
    label: str
    bare: bool = False      # "the face", "the surface": no letter, place or relation
    from_place: bool = False    # found by a place word ("the flange", "the top")


class _Vocabulary:
    """S's own phrases (concept names, aliases and ids; feature and region ids)."""

    def __init__(self, index: SpecIndex) -> None:
        self.concepts: list[tuple[Phrase, str]] = []
        for c in index.spec.concepts:
            for text in (c.name, c.id.replace("_", " "), *c.aliases):
                p = phrase(text)
                if p.words:
                    self.concepts.append((p, c.id))
        self.region_ids: list[tuple[Phrase, str]] = [(phrase(r.id.replace("_", " ")), r.id)
                                                     for r in index.spec.regions]
        self.feature_ids = {f.id.lower(): f.id for f in index.spec.features}
        self.requirement_ids = [(phrase(r.id.replace("-", " ")), r.id)
                                for r in index.spec.requirements
                                if len(phrase(r.id.replace("-", " ")).words) > 1]
        words: set[str] = set()
        for p, _ in (*self.concepts, *self.region_ids):
            words.update(p.words)
        for r in index.spec.regions:
            words.update(t.text for t in tokens(r.description))
        self.words = {w for w in words if w.isalpha()}
        # the part's own name ("the flange", "the disc", "the manifold"), where no region or
        # concept of S uses the word
        own: set[str] = set()
        for text in (index.spec.id.replace("-", " "), index.spec.title, index.spec.family):
            own.update(t.text for t in tokens(str(text or "")) if t.text.isalpha())
        self.part_words = [phrase(w) for w in sorted(own - self.words) if len(w) > 2]
        self.words |= own
        # the part's own designation ("L2A", "v2"), which has digits in it
        self.part_codes = [phrase(t.text) for text in (index.spec.id.replace("-", " "),
                                                       index.spec.title)
                           for t in tokens(str(text or ""))
                           if t.text.isalnum() and not t.text.isalpha()
                           and not t.text.isdigit()]
        # S's datums ("A-P", "B-C"): a datum reference frame, or, after a face word, the face
        self.datums = [(phrase(d.id.replace("-", " ")), d.id, d.region)
                       for d in index.spec.datums if len(phrase(d.id.replace("-", " ")).words) > 1]


class Grounder:
    """The embedded grounder over one specification and one lexicon revision."""

    def __init__(self, spec: Specification | SpecIndex, lexicon: Lexicon) -> None:
        self.ix = spec if isinstance(spec, SpecIndex) else SpecIndex(spec)
        self.lex = lexicon
        self.vocab = _Vocabulary(self.ix)
        self._known = self.lex.vocabulary() | self.vocab.words
        self._typo_pool = sorted(w for w in self._known if len(w) >= 4)
        neutral = {w for p in self.lex.neutral for w in p.words}
        self._domain_forms = frozenset(f for w in self.lex.vocabulary() - neutral
                                       for f in forms_of(w))
        self._region_forms = {r.id: self._forms_of_region(r.id) for r in self.ix.spec.regions}
        self._reqs = self.ix.spec.requirements
        self._constituent_features = {r.id: self._features_of(r) for r in self._reqs}
        self._constituent_regions = {r.id: self._regions_of(r) for r in self._reqs}

    # ---- the specification's structure ----------------------------------------------------

    def _features_of(self, req: Requirement, depth: int = 0) -> frozenset[str]:
        out = {req.feature} if req.feature else set()
        if depth < 8:
            for rid in req.relates:
                if rid in self.ix.requirements:
                    out |= self._features_of(self.ix.requirements[rid], depth + 1)
        return frozenset(out)

    def _regions_of(self, req: Requirement, depth: int = 0) -> frozenset[str]:
        out = {req.region} if req.region else set()
        if req.feature and req.feature in self.ix.features:
            out.add(self.ix.features[req.feature].region)
        if depth < 8:
            for rid in req.relates:
                if rid in self.ix.requirements:
                    out |= self._regions_of(self.ix.requirements[rid], depth + 1)
        return frozenset(out)

    def _forms_of_region(self, region_id: str) -> frozenset[str]:
        region = self.ix.regions[region_id]
        out: set[str] = set()
        for t in (*tokens(region_id.replace("_", " ")), *tokens(region.description)):
            out |= t.forms
        return frozenset(out)

    def _concept_leaves(self, concept_id: str) -> tuple[set[str], set[str]]:
        """(features, regions) the requirements under a concept belong to."""
        features: set[str] = set()
        regions: set[str] = set()
        for rid in self._expand([concept_id]):
            req = self.ix.requirements[rid]
            if req.feature:
                features.add(req.feature)
            if req.region and not req.feature:
                regions.add(req.region)
        return features, regions

    def _expand(self, concepts: Iterable[str]) -> list[str]:
        from app.domain.scope import expand
        return list(expand(self.ix, concepts))

    # ---- reading ----------------------------------------------------------------------------

    def _correct(self, toks: list[Token]) -> tuple[list[Token], dict[int, str]]:
        """Typos of words it knows, corrected: only words no English dictionary knows
        (lemminflect's), at most one edit (two for long words) from exactly one word the
        lexicon or S knows. A real word is never corrected ("roughness" is not "roundness")."""
        fixed: dict[int, str] = {}
        out = []
        for i, t in enumerate(toks):
            word = t.text
            if (word.isalpha() and len(word) >= 4 and not (t.forms & self._known)
                    and not getAllLemmas(word) and word not in self.vocab.feature_ids):
                limit = 1 if len(word) < 7 else 2
                best = sorted((OSA.distance(word, w), w) for w in self._typo_pool
                              if abs(len(w) - len(word)) <= limit)
                close = [w for d, w in best if d <= limit]
                if close and (len(close) == 1 or best[0][0] < best[1][0]):
                    fixed[i] = close[0]
                    t = Token(t.text, t.start, t.end, forms_of(close[0]) | {t.text})
            out.append(t)
        return out, fixed

    def _mentions(self, toks: list[Token]) -> list[Mention]:
        """Longest-match mentions over the tokens, S's own phrases first on a tie."""
        lex = self.lex
        candidates: list[tuple[int, Phrase, str, object, str]] = []
        candidates += [(0, p, "concept", cid, cid) for p, cid in self.vocab.concepts]
        candidates += [(0, p, "region_id", rid, rid) for p, rid in self.vocab.region_ids]
        # the part's own name, where the word means nothing else to the lexicon (a FAIL
        # specification titled "... dent limit tightened" must not make "dents" neutral)
        candidates += [(4, p, "neutral", None, "") for p in self.vocab.part_words
                       if not (p.forms[0] & self._domain_forms)]
        candidates += [(0, p, "requirement", rid, rid) for p, rid in self.vocab.requirement_ids]
        if "datums" in lex.rules:
            candidates += [(0, p, "datum", region, did) for p, did, region in self.vocab.datums]
            candidates += [(4, p, "neutral", None, "") for p in self.vocab.part_codes]
        for s in lex.characteristics:
            candidates += [(1, p, "char", s.values, s.name) for p in s.phrases]
        for s in lex.features:
            candidates += [(1, p, "ftype", s.values, s.name) for p in s.phrases]
        for s in lex.functions:
            candidates += [(2, p, "function", s.name, s.name) for p in s.phrases]
        for s in lex.roles:
            candidates += [(2, p, "role", s.name, s.name) for p in s.phrases]
        candidates += [(2, p, "region_word", None, "") for p in lex.region_words]
        candidates += [(3, p, "place", p.words, "") for p in lex.places]
        candidates += [(1, p, "outside", None, "") for p in lex.outside]
        candidates += [(4, p, "modifier", None, "") for p in lex.modifiers]
        candidates += [(2, p, "exclusion", None, "") for p in lex.exclusions]
        candidates += [(3, p, "exit", None, "") for p in lex.exits]
        candidates += [(4, p, "neutral", None, "") for p in lex.neutral]
        candidates += [(4, phrase(w), "relation", None, "") for w in sorted(lex.relations)]
        out: list[Mention] = []
        i = 0
        while i < len(toks):
            t = toks[i]
            if t.text in (".", ",", ";", ":", "!", "?", "&"):
                out.append(Mention("sep", i, i + 1))
                i += 1
                continue
            if t.text in self.vocab.feature_ids:
                out.append(Mention("feature_id", i, i + 1, self.vocab.feature_ids[t.text]))
                i += 1
                continue
            if t.text.isdigit():
                out.append(Mention("number", i, i + 1, int(t.text)))
                i += 1
                continue
            if _DECIMAL.match(t.text):
                out.append(Mention("value", i, i + 1))
                i += 1
                continue
            if t.text in lex.ordinals:
                out.append(Mention("ordinal", i, i + 1, lex.ordinals[t.text]))
                i += 1
                continue
            if t.text in lex.numbers:
                out.append(Mention("number", i, i + 1, lex.numbers[t.text]))
                i += 1
                continue
            if t.text in lex.number_words and i + 1 < len(toks) and toks[i + 1].text.isdigit():
                out.append(Mention("number_word", i, i + 1))
                i += 1
                continue
            best: tuple[int, int, Mention] | None = None
            for prio, p, kind, value, name in candidates:
                if matches_at(toks, i, p):
                    key = (len(p.words), -prio)
                    if best is None or key > best[:2]:
                        best = (key[0], key[1], Mention(kind, i, i + len(p.words), value, name))
            if best is not None:
                out.append(best[2])
                i = best[2].end
                continue
            if len(t.text) == 1 and t.text.isalpha():
                if "datums" in lex.rules and t.text in "uvwxyz" and i + 1 < len(toks) and (
                        toks[i + 1].text in ("=", ":") or toks[i + 1].text.isdigit()
                        or _DECIMAL.match(toks[i + 1].text)):
                    out.append(Mention("neutral", i, i + 1))    # a coordinate: "u=32"
                    i += 1
                    continue
                out.append(Mention("letter", i, i + 1, t.text))
                i += 1
                continue
            out.append(Mention("unknown", i, i + 1))
            i += 1
        return out

    # ---- grounding -------------------------------------------------------------------------

    def ground(self, instruction: str) -> EmbeddedGrounding:
        """Ground one instruction (never raises for any text)."""
        symbols = "symbols" in self.lex.rules
        raw = tokens(instruction, symbols=symbols)
        if not any(t.text.isalnum() or t.text in "⌀⌖◎∥" or (symbols and t.text in GDT_SYMBOLS)
                   for t in raw):
            return self._abstain(instruction, (), "the instruction is empty", ())
        toks, fixed = self._correct(raw)
        mentions = self._mentions(toks)
        reader = _Reader(self, instruction, toks, mentions, fixed)
        return reader.read()

    def _abstain(self, instruction: str, spans: Iterable[Span], reason: str,
                 words: Iterable[str]) -> EmbeddedGrounding:
        return EmbeddedGrounding((), (), tuple(spans), self.lex.label, reason, tuple(words))

    def inspectable(self) -> list[str]:
        """What S can inspect, as a refusal lists it (concept names, then requirement ids)."""
        names = [c.name for c in self.ix.spec.concepts]
        return names + [r.id for r in self._reqs]


@dataclass
class _Request:
    chars: list[Mention] = field(default_factory=list)
    refs: list[Reference] = field(default_factory=list)
    functions: list[Mention] = field(default_factory=list)
    concepts: list[Mention] = field(default_factory=list)
    excluded: bool = False      # after "except": inspected all the same, never a quantifier
    direct: list[Mention] = field(default_factory=list)     # requirement ids ("B-FLAT")
    ended_by: str = ""          # the separator that closed it
    inner: bool = False         # "the bore of CB2": a counterbore's inner bore is meant


class _Reader:
    """One instruction's reading: mentions grouped into requests, references resolved."""

    def __init__(self, g: Grounder, text: str, toks: list[Token], mentions: list[Mention],
                 fixed: dict[int, str]) -> None:
        self.g, self.text, self.toks, self.mentions, self.fixed = g, text, toks, mentions, fixed
        self.spans: list[Span] = []
        self.unexplained: list[str] = []
        self.outside: list[str] = []        # what no specification inspects
        self.datum_letters: set[int] = set()
        self.last_types: set[str] = set()   # feature types of the last feature reference
        self.last_number: int | None = None  # and the number it ended with
        self.last_features: set[str] = set()
        self.last_regions: set[str] = set()  # the faces of the last face reference
        self.problems: list[str] = []       # what makes the grounding abstain, said so
        self.adding = False                 # "including", "as well as", "plus" seen
        self.used: set[int] = set()         # mention indexes consumed

    def span_text(self, start: int, end: int) -> tuple[str, int, int]:
        a, b = self.toks[start].start, self.toks[end - 1].end
        return self.text[a:b], a, b

    def explain(self, m: Mention, role: str, targets: Iterable[str] = (), note: str = "") -> None:
        text, a, b = self.span_text(m.start, m.end)
        fixes = [f"'{self.toks[i].text}' read as '{self.fixed[i]}'"
                 for i in range(m.start, m.end) if i in self.fixed]
        note = "; ".join(x for x in (note, *fixes) if x)
        self.spans.append(Span(text, a, b, role, tuple(dict.fromkeys(targets)), note))

    # ---- references -------------------------------------------------------------------------

    def _next_content(self, k: int) -> Mention | None:
        for m in self.mentions[k + 1:]:
            if m.kind == "sep":
                return None
            if m.kind != "neutral":
                return m
        return None

    def _regions_by_letter(self, letter: str) -> set[str]:
        return {r for r in self.g.ix.regions
                if r.lower().split("_")[-1] == letter or r.lower() == letter}

    def _regions_by_place(self, words: Iterable[str]) -> set[str]:
        scores: dict[str, int] = {}
        for w in words:
            f = forms_of(w)
            for rid, forms in self.g._region_forms.items():
                if f & forms:
                    scores[rid] = scores.get(rid, 0) + 1
        if not scores:
            return set()
        top = max(scores.values())
        return {r for r, s in scores.items() if s == top}

    def _features_of_types(self, types: frozenset[str], regions: set[str] | None) -> set[str]:
        return {f.id for f in self.g.ix.spec.features
                if f.type in types and (regions is None or f.region in regions)}

    def _with_requirements(self, features: set[str]) -> set[str]:
        have = {r.feature for r in self.g._reqs if r.feature}
        have |= {f for r in self.g._reqs for f in self.g._constituent_features[r.id]}
        return {f for f in features if f in have}

    def _role_features(self, roles: list[Mention], ftype_words: Iterable[str]) -> set[str] | None:
        """Features of S's concepts whose names or aliases carry a word of the roles named
        (None: no concept of S carries one)."""
        role_forms: set[str] = set()
        for m in roles:
            name = m.value if m.kind == "role" else self._as_role(m)
            sense = next((s for s in self.g.lex.roles if s.name == name), None)
            if sense is None:
                continue
            for p in sense.phrases:
                for f in p.forms:
                    role_forms |= f
        out: set[str] = set()
        for c in self.g.ix.spec.concepts:
            if c.kind not in ("feature", "group"):
                continue
            words: set[str] = set()
            for text in (c.name, *c.aliases):
                for t in tokens(text):
                    words |= t.forms
            if words & role_forms:
                out |= self.g._concept_leaves(c.id)[0]
        return out or None

    def _feature_number(self, features: set[str], n: int) -> set[str]:
        return {f for f in features if re.sub(r"\D", "", f) == str(n)}

    def read(self) -> EmbeddedGrounding:
        g = self.g
        ms = self.mentions
        requests: list[_Request] = [_Request()]
        pending_roles: list[int] = []
        pending_places: list[int] = []
        k = 0
        between = False

        def new_request(word: str = "") -> None:
            if requests[-1].chars or requests[-1].refs or requests[-1].functions \
                    or requests[-1].concepts or requests[-1].direct:
                requests[-1].ended_by = word
                requests.append(_Request(excluded=requests[-1].excluded))
            elif "coordination" in g.lex.rules and len(requests) > 1 and word in (
                    "and", "also", "plus", "&") and requests[-2].ended_by == ",":
                # ", and the hole spacings": a new item of a list, not a topic and its
                # characteristics ("seat depth, central counterbore")
                requests[-2].ended_by = ", " + word

        while k < len(ms):
            m = ms[k]
            if m.kind == "sep":
                word = self.toks[m.start].text
                if "sentences" in g.lex.rules and word in (".", "!", "?", ";"):
                    # what a word said of a feature or face to come ends with its sentence:
                    # a function word left waiting is the sentence's function
                    for j in pending_roles + pending_places:
                        if ms[j].kind == "function":
                            requests[-1].functions.append(ms[j])
                            self.used.add(j)
                    pending_roles, pending_places = [], []
                if not (between and word in ("and", "&")):
                    new_request(word)
                between = False
                self.used.add(k)
                k += 1
                continue
            if m.kind == "neutral":
                word = self.toks[m.start].text
                span = self.span_text(m.start, m.end)[0].lower()
                if span in _ADDITIONS:
                    self.adding = True
                if (word in ("and", "also", "plus", "then", "while", "but", "&")
                        or span in _ADDITIONS) and not between:
                    new_request(word)
                between = between or word == "between"
                self.explain(m, "neutral")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "relation":        # a relation word outside a relation
                self.explain(m, "neutral")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "value":
                self.explain(m, "value")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "exclusion":
                new_request()
                requests[-1].excluded = True
                self.explain(m, "exclusion", note="an exclusion is not honoured: what it "
                             "names is inspected as well")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "exit":
                self.explain(m, "neutral")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "outside":
                text, _, _ = self.span_text(m.start, m.end)
                self.outside.append(text)
                self.explain(m, "outside", note="no specification of this system inspects it")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "modifier" or (m.kind == "place" and self._before_feature(k)):
                self.explain(m, "modifier", note="says which one; selects nothing by itself")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "datum":
                self.explain(m, "neutral", note=f"datum {m.name}, a datum reference")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "letter" and "datums" in g.lex.rules and m.start > 0 and any(
                    p.words == (self.toks[m.start - 1].text, self.toks[m.start].text)
                    for p, _, _ in g.vocab.datums):
                # "face A-P": the face's name and its datum's, run together
                self.explain(m, "neutral", note="with the letter before it, a datum of S")
                self.used.add(k)
                k += 1
                continue
            if m.kind == "letter" and self._datum_letter(k):
                self.explain(m, "neutral", note="a datum reference")
                self.datum_letters.add(k)
                self.used.add(k)
                k += 1
                continue
            if m.kind == "char" and self._as_role(m) is not None:
                nxt = self._next_content(k)
                if nxt is not None and nxt.kind == "ftype":
                    # "the locating holes", "the mounting holes": what the holes are for
                    pending_roles.append(k)
                    k += 1
                    continue
            if m.kind == "char" and "anaphora" in g.lex.rules:
                ref = self._same(k)
                if ref is not None:
                    requests[-1].refs.append(ref)
                    k += 2
                    continue
            if m.kind == "char":
                if m.name == "spacing" and self.toks[m.start].text == "between":
                    between = True
                requests[-1].chars.append(m)
                self.used.add(k)
                k += 1
                continue
            if m.kind == "concept":
                feats, regs = g._concept_leaves(str(m.value))
                if regs and not feats:
                    self.last_regions = set(regs)
                if feats:
                    self.last_types = {g.ix.features[f].type for f in feats}
                    last = self.toks[m.end - 1].text
                    self.last_number = int(last) if last.isdigit() else None
                hosted = self._concept_face(k)
                if hosted is not None:
                    requests[-1].refs.append(hosted)
                    k += 2
                    continue
                if "counts" in g.lex.rules and feats and \
                        g.ix.concepts[str(m.value)].kind in ("feature", "group"):
                    # "the six bolt holes" where S has four: not the features S names so
                    before = self._count_before(k)
                    if before is not None and before > len(feats):
                        self._counted(set(feats), before, k, k + 1)     # notes the problem
                if (pending_roles or pending_places) and "concept-roles" in g.lex.rules and \
                        g.ix.concepts[str(m.value)].kind in ("feature", "group", "region"):
                    # "all four bolt holes", "the datum face A": they say which of it
                    for j in pending_roles + pending_places:
                        self.used.add(j)
                        if ms[j].kind == "function":
                            requests[-1].functions.append(ms[j])    # "bolt onto the face"
                        else:
                            self.explain(ms[j], "modifier", note=f"says which of {m.value}")
                    pending_roles, pending_places = [], []
                numbered, k2 = self._concept_number(k)
                if numbered is not None:
                    self.last_features = set(numbered.features)
                    requests[-1].refs.append(numbered)
                    k = k2
                    continue
                requests[-1].concepts.append(m)
                self.used.add(k)
                k += 1
                continue
            if m.kind in ("role", "place", "function"):
                nxt = self._next_content(k)
                if nxt is not None and nxt.kind in ("ftype", "feature_id", "number",
                                                    "ordinal", "role", "concept"):
                    if m.kind == "role" or self._as_role(m) is not None:
                        pending_roles.append(k)
                        k += 1
                        continue
                if nxt is not None and nxt.kind in ("region_word", "place", "region_id"):
                    pending_places.append(k)
                    k += 1
                    continue
            if m.kind == "function":
                requests[-1].functions.append(m)
                self.used.add(k)
                k += 1
                continue
            if m.kind in ("ftype", "feature_id", "ordinal", "number", "number_word"):
                ref, k2 = self._feature_ref(k, pending_roles)
                if ref is not None:
                    self.last_types = {g.ix.features[f].type for f in ref.features}
                    self.last_features = set(ref.features)
                    last = self.toks[ref.end - 1].text
                    self.last_number = int(last) if last.isdigit() else None
                    requests[-1].refs.append(ref)
                    pending_roles = []
                    k = k2
                    continue
                joiner = self.toks[ms[k - 1].start].text if k > 0 else ""
                if m.kind == "number" and self.last_types and joiner in (
                        "and", "or", "&", ",", "through", "to", "thru", "till", "until"):
                    # "holes 3 and 4", "holes 1 through 4": numbered like the feature before
                    n = int(m.value)  # type: ignore[call-overload]
                    wanted = {n}
                    if joiner not in ("and", "or", "&", ",") and self.last_number is not None:
                        wanted = set(range(self.last_number + 1, n + 1))
                    feats = {f.id for f in g.ix.spec.features if f.type in self.last_types
                             and re.sub(r"\D", "", f.id).isdigit()
                             and int(re.sub(r"\D", "", f.id)) in wanted}
                    if feats:
                        text, a, b = self.span_text(m.start, m.end)
                        self.spans.append(Span(text, a, b, "feature", tuple(sorted(feats)),
                                               "numbered like the feature before it"))
                        requests[-1].refs.append(Reference(feats, set(), None, m.start, m.end,
                                                           text))
                        self.used.add(k)
                        k += 1
                        continue
                if m.kind in ("number", "number_word"):
                    self.explain(m, "number", note="a count")
                    self.used.add(k)
                    k += 1
                    continue
                if m.kind == "ordinal" and "anaphora" in g.lex.rules:
                    # "tell me first", "first article": an order, not a feature's number
                    self.explain(m, "neutral", note="numbers no feature")
                    self.used.add(k)
                    k += 1
                    continue
            if m.kind in ("region_word", "place", "region_id", "letter"):
                ref, k2 = self._region_ref(k, pending_places)
                if ref is not None:
                    if not ref.bare:
                        self.last_regions = set(ref.regions)
                    pending_places = []
                    requests[-1].refs.append(ref)
                    k = k2
                    continue
                if m.kind == "place":
                    # a place word that names no face of S ("the front", "the inner one"):
                    # it says which; the reference it belongs to is read without it
                    self.explain(m, "modifier", note="names no face of S; selects nothing")
                    self.used.add(k)
                    k += 1
                    continue
            if m.kind == "requirement":
                requests[-1].direct.append(m)
                self.used.add(k)
                k += 1
                continue
            if m.kind == "role":
                # a role word on its own ("the bolt interface"): the features of that role
                role_feats = self._role_features([m], ())
                if role_feats:
                    feats = role_feats
                    self.used.add(k)
                    text, a, b = self.span_text(m.start, m.end)
                    requests[-1].refs.append(Reference(set(feats), set(), None, m.start, m.end,
                                                       text))
                    k += 1
                    continue
            if m.kind == "unknown" and "landmarks" in g.lex.rules:
                ref, k2 = self._landmark_region(k)
                if ref is not None:
                    requests[-1].refs.append(ref)
                    self.last_regions = set(ref.regions)
                    k = k2
                    continue
            if m.kind in ("unknown", "role") and self._described_landmark(k):
                self.explain(m, "modifier", note="a landmark S describes but does not "
                             "inspect; says which one")
                self.used.add(k)
                k += 1
                continue
            k += 1          # left unexplained
        # modifiers that found nothing to modify
        for k in pending_roles + pending_places:
            m = ms[k]
            if m.kind == "function":
                requests[-1].functions.append(m)
                self.used.add(k)
        for k, m in enumerate(ms):
            if k not in self.used:
                text, _, _ = self.span_text(m.start, m.end)
                self.unexplained.append(text)
        return self._resolve([r for r in requests if r.chars or r.refs or r.functions
                              or r.concepts or r.direct])

    def _landmark_region(self, k: int) -> tuple[Reference | None, int]:
        """"the drain-hole end", "the vent hole face": words S's face descriptions use for a
        feature it does not inspect, then the feature word and a face word: that face."""
        ms = self.mentions
        j = k
        while j < len(ms) and ms[j].kind == "unknown" and \
                self.toks[ms[j].start].forms & self.g.vocab.words:
            j += 1
        f = j
        while f < len(ms) and ms[f].kind == "ftype":
            f += 1
        if j == k or f == j or f >= len(ms) or ms[f].kind != "region_word":
            return None, k
        words = [self.toks[ms[i].start] for i in range(k, f)]
        hosts = {rid for rid, forms in self.g._region_forms.items()
                 if all(t.forms & forms for t in words)}
        if not hosts:
            return None, k
        self.used.update(range(k, f + 1))
        text, a, b = self.span_text(ms[k].start, ms[f].end)
        self.spans.append(Span(text, a, b, "region", tuple(sorted(hosts)),
                               "the face S describes with it (the feature is not inspected)"))
        return Reference(set(), hosts, None, ms[k].start, ms[f].end, text), f + 1

    def _same(self, k: int) -> Reference | None:
        """"the same face", "that same hole": the face or feature named last (anaphora)."""
        ms = self.mentions
        if self.toks[ms[k].start].text != "same" or ms[k].end - ms[k].start != 1 \
                or k + 1 >= len(ms):
            return None
        nxt = ms[k + 1]
        if nxt.kind == "region_word" and self.last_regions:
            targets = set(self.last_regions)
            ref = Reference(set(), targets, None, ms[k].start, nxt.end, "")
        elif nxt.kind == "ftype" and self.last_features:
            targets = set(self.last_features)
            ref = Reference(targets, set(), None, ms[k].start, nxt.end, "")
        else:
            return None
        self.used.update((k, k + 1))
        text, a, b = self.span_text(ms[k].start, nxt.end)
        ref.label = text
        self.spans.append(Span(text, a, b, "region" if ref.regions else "feature",
                               tuple(sorted(targets)), "the one named before"))
        return ref

    def _before_feature(self, k: int) -> bool:
        """A place word right before a feature word ("the big bore", "the top hole") that is
        not also a role: it says which feature, the feature word says what."""
        nxt = self._next_content(k)
        if "relations" in self.g.lex.rules:
            # past the modifiers ("the top big hole"), a feature word; not "the upright dead
            # flat", where the place names the face
            j = k
            while nxt is not None and nxt.kind == "modifier":
                j = self.mentions.index(nxt, j + 1)
                nxt = self._next_content(j)
            return (nxt is not None and nxt.kind == "ftype"
                    and self._as_role(self.mentions[k]) is None)
        return (nxt is not None and nxt.kind in ("ftype", "modifier")
                and self._as_role(self.mentions[k]) is None)

    def _datum_letter(self, k: int) -> bool:
        """A single letter that is a datum reference ("position to A|B|C", "relative to B"):
        a region letter of S, after a datum word, a position symbol or another such letter,
        and not followed by a face word."""
        ms = self.mentions
        if k + 1 < len(ms) and ms[k + 1].kind == "region_word":
            return False
        run = [j for j in (k - 1, k + 1) if 0 <= j < len(ms) and ms[j].kind == "letter"
               and (ms[j].end == ms[k].start or ms[k].end == ms[j].start)]
        if run:
            return True         # "A|B|C", "A-P/A-B": a datum reference frame
        if str(ms[k].value) == "x" and 0 < k < len(ms) - 1 and \
                ms[k - 1].kind in ("number", "value") and ms[k + 1].kind in ("number", "value"):
            return True         # "the 50 x 40 face": a size
        j = k - 1
        while j >= 0 and ms[j].kind == "sep" and self.toks[ms[j].start].text in (",", "&"):
            j -= 1
        if j < 0:
            return False
        prev = self.toks[ms[j].start].text
        if ms[j].kind == "letter":
            return j in self.datum_letters
        return prev in ("datum", "datums", "ref", "wrt", "relative", "to", "⌖", "◎", "∥", "from",
                        "against") or ms[j].kind == "value"

    def _concept_number(self, k: int) -> tuple[Reference | None, int]:
        """A feature concept followed by a number ("bolt hole number 3", "bolt hole #3", "bolt
        holes 1 and 2"): those of its features, not the whole concept."""
        ms = self.mentions
        j = k + 1
        if j < len(ms) and (ms[j].kind == "number_word" or self.toks[ms[j].start].text == "#"):
            j += 1
        if j >= len(ms) or ms[j].kind != "number":
            return None, k
        cid = str(ms[k].value)
        if self.g.ix.concepts[cid].kind not in ("feature", "group"):
            return None, k
        numbers, end = self._number_list(j)
        feats = {f for n in numbers
                 for f in self._feature_number(self.g._concept_leaves(cid)[0], n)}
        if not feats:
            return None, k
        self.used.update(range(k, end))
        text, a, b = self.span_text(ms[k].start, ms[end - 1].end)
        self.spans.append(Span(text, a, b, "feature", tuple(sorted(feats)),
                               f"numbered among {cid}"))
        return Reference(feats, set(), None, ms[k].start, ms[end - 1].end, text), end

    def _concept_face(self, k: int) -> Reference | None:
        """A feature concept followed by a face word ("the bolt pattern face"): the region
        hosting the concept's features."""
        ms = self.mentions
        m = ms[k]
        if k + 1 >= len(ms) or ms[k + 1].kind != "region_word":
            return None
        cid = str(m.value)
        if self.g.ix.concepts[cid].kind not in ("feature", "group"):
            return None
        feats, regs = self.g._concept_leaves(cid)
        hosts = {self.g.ix.features[f].region for f in feats} | regs
        if not hosts:
            return None
        self.used.update((k, k + 1))
        text, a, b = self.span_text(m.start, ms[k + 1].end)
        self.spans.append(Span(text, a, b, "region", tuple(sorted(hosts)),
                               f"the face carrying {cid}"))
        return Reference(set(), hosts, None, m.start, ms[k + 1].end, text)

    def _as_role(self, m: Mention) -> str | None:
        """A function or place word that also names a feature role ("mounting", "seal")."""
        forms = self.toks[m.start].forms
        for s in self.g.lex.roles:
            if any(p.forms and len(p.forms) == 1 and p.forms[0] & forms for p in s.phrases):
                return s.name
        return None

    def _feature_ref(self, k: int, roles: list[int]) -> tuple[Reference | None, int]:
        """A feature reference starting at mention k; (None, k) if there is none."""
        g, ms = self.g, self.mentions
        start = k
        types: frozenset[str] | None = None
        number: int | None = None
        numbers: list[int] = []
        ids: set[str] = set()
        words: list[str] = []
        first = ms[k]
        if first.kind == "ordinal":
            nxt = k + 1
            count = 1
            if nxt < len(ms) and ms[nxt].kind == "number":
                # "the first two holes": holes 1 and 2
                count = int(ms[nxt].value)  # type: ignore[call-overload]
                self.used.add(nxt)
                nxt += 1
            while nxt < len(ms) and ms[nxt].kind in ("neutral", "role", "modifier", "place",
                                                     "function"):
                if ms[nxt].kind == "role" or (ms[nxt].kind in ("place", "function")
                                              and self._as_role(ms[nxt]) is not None):
                    roles = [*roles, nxt]
                elif ms[nxt].kind in ("place", "function"):
                    return None, k
                elif ms[nxt].kind == "modifier":
                    self.used.add(nxt)
                    self.explain(ms[nxt], "modifier", note="says which one")
                nxt += 1
            if nxt < len(ms) and ms[nxt].kind == "ftype":
                number = int(first.value)  # type: ignore[call-overload]
                types = ms[nxt].value  # type: ignore[assignment]
                numbers = list(range(number, number + count))
                words.append(self.toks[ms[nxt].start].text)
                end = nxt + 1
                while end < len(ms) and ms[end].kind == "ftype":
                    later = ms[end].value
                    types = (types & later) or later  # type: ignore[operator, assignment]
                    end += 1
            elif ("anaphora" in self.g.lex.rules and nxt == k + 2 and self.last_types
                  and self.toks[ms[k + 1].start].text in ("one", "ones")):
                # "the first one": of the feature type named last
                number = int(first.value)  # type: ignore[call-overload]
                types = frozenset(self.last_types)
                numbers = list(range(number, number + count))
                end = nxt
            else:
                return None, k
        elif first.kind == "feature_id":
            ids = {str(first.value)}
            end = k + 1
            if "datums" in self.g.lex.rules:
                ids, end = self._id_range(k)
        elif first.kind == "ftype":
            types = first.value  # type: ignore[assignment]
            words.append(self.toks[first.start].text)
            end = k + 1
            while end < len(ms) and ms[end].kind == "ftype":
                # "guide groove", "counterbored seats", "screw seat": one feature, the
                # last word saying what it is
                later = ms[end].value
                types = (types & later) or later  # type: ignore[operator, assignment]
                words.append(self.toks[ms[end].start].text)
                end += 1
            # "hole 3", "hole number 3", "hole #3", "hole no. 3", "H3"
            j = end
            if j < len(ms) and ms[j].kind in ("number_word",):
                j += 1
            elif j < len(ms) and self.toks[ms[j].start].text == "#":
                j += 1
            if j < len(ms) and ms[j].kind == "number":
                numbers, end = self._number_list(j)
                number = numbers[0]
            elif j < len(ms) and ms[j].kind == "feature_id":
                ids = {str(ms[j].value)}
                end = j + 1
        elif first.kind in ("number", "number_word") or self.toks[first.start].text == "#":
            j = k + 1 if first.kind == "number_word" else k
            opening = k > 0 or "datums" in g.lex.rules      # r2: "#1 position" too
            if j < len(ms) and ms[j].kind == "number" and opening and \
                    (self.toks[ms[k].start].text == "#" or first.kind == "number_word"):
                numbers, end = self._number_list(j)
                number = numbers[0]
                types = frozenset({"hole", "counterbore", "groove", "step"})
            else:
                return None, k
        else:
            return None, k
        # "on/of face B": restrict to the region that follows
        region_filter: set[str] | None = None
        region_end = end
        j = end
        if j < len(ms) and ms[j].kind == "neutral" and \
                self.toks[ms[j].start].text in _FEATURE_PREPOSITIONS:
            j2 = j + 1
            while j2 < len(ms) and ms[j2].kind == "neutral" and \
                    self.toks[ms[j2].start].text in ("the", "a", "this", "that"):
                j2 += 1
            if j2 < len(ms) and ms[j2].kind in ("region_word", "place", "region_id"):
                ref, after = self._region_ref(j2, [], probe=True)
                if ref is not None and ref.regions:
                    region_filter, region_end = ref.regions, after
            elif j2 < len(ms) and ms[j2].kind == "concept" and \
                    g.ix.concepts[str(ms[j2].value)].kind == "region":
                # "the counterbore on the sealing face"
                regs = g._concept_leaves(str(ms[j2].value))[1]
                if regs:
                    region_filter, region_end = set(regs), j2 + 1
        # candidates
        if ids:
            feats = ids
        else:
            assert types is not None
            feats = self._features_of_types(types, region_filter)
            role_feats = self._role_features([ms[r] for r in roles], words) if roles else None
            if role_feats is not None:
                feats = (feats & role_feats) or feats
            elif roles:
                # a role S does not carry ("cable hole"): not a feature S inspects
                return None, k
            if number is not None:
                numbered: set[str] = set()
                for n in numbers:
                    numbered |= self._feature_number(feats, n)
                if not numbered and ms[start].kind == "ordinal":
                    ordered = sorted(feats, key=lambda f: (len(f), f))
                    numbered = {ordered[number - 1]} if number <= len(ordered) else set()
                withreq = self._with_requirements(numbered)
                feats = withreq or numbered
                # "hole 1" where S has a hole H1 and a counterbore CB1: the hole
                plain = self._of_type(feats, "hole") if self._word_sense(k, end) == "hole" \
                    else set()
                if plain and len(plain) >= len(numbers):
                    feats = plain
            elif not roles and self._pronoun_before(start) and self.last_features:
                # "its seat", "their depth": the features just named
                own = feats & self.last_features
                feats = own or feats
            before = self._count_before(start)
            if before is not None and len(feats) > before and self._word_sense(k, end) == "hole":
                # "the four bolt holes" where four of them are plain holes
                plain = self._of_type(feats, "hole")
                if len(plain) == before:
                    feats = plain
            if before is not None and "counts" in g.lex.rules and number is None:
                feats = self._counted(feats, before, start, end)
        if not feats:
            return None, k
        for r in roles:
            self.used.add(r)
            self.explain(ms[r], "role", sorted(feats), note=f"narrows to {ms[r].name} features")
        for i in range(start, end):
            self.used.add(i)
        text, a, b = self.span_text(ms[start].start, ms[end - 1].end)
        self.spans.append(Span(text, a, b, "feature", tuple(sorted(feats)),
                               self._fix_note(ms[start].start, ms[end - 1].end)))
        if region_filter is not None:
            for i in range(end, region_end):
                self.used.add(i)
                if ms[i].kind == "neutral":
                    self.explain(ms[i], "neutral")
                else:
                    self.explain(ms[i], "region", sorted(region_filter), note="where the "
                                 "feature is")
            end = region_end
        return Reference(set(feats), set(), None, ms[start].start, ms[end - 1].end, text), end

    def _id_range(self, k: int) -> tuple[set[str], int]:
        """"H1 thru H4", "H1 to H4", "H1-H4": every feature id of S numbered in between (a
        range read where a list was meant is more, never less)."""
        ms, first = self.mentions, str(self.mentions[k].value)
        j = k + 1
        if j < len(ms) and self.toks[ms[j].start].text in ("thru", "through", "to", "till",
                                                          "until", "-"):
            j += 1
        m = re.fullmatch(r"([A-Za-z]+)(\d+)", first)
        if m is None or j >= len(ms) or ms[j].kind != "feature_id":
            return {first}, k + 1
        last = re.fullmatch(r"([A-Za-z]+)(\d+)", str(ms[j].value))
        if last is None or last.group(1) != m.group(1) or int(last.group(2)) <= int(m.group(2)):
            return {first}, k + 1
        wanted = {f"{m.group(1)}{n}" for n in range(int(m.group(2)), int(last.group(2)) + 1)}
        ids = {f for f in self.g.ix.features if f in wanted}
        self.used.update(range(k, j + 1))
        return ids, j + 1

    def _counted(self, feats: set[str], count: int, start: int, end: int) -> set[str]:
        """"the four screw seats": of the features a reference can mean, the one set of
        `count` alike (same face, type and size) if there is exactly one; more asked for than
        there are is a problem the grounding abstains on."""
        m = self.mentions[start]
        j = start - 1
        while j >= 0 and self.mentions[j].kind in ("modifier", "role", "place", "function"):
            j -= 1
        n = self.mentions[j].start
        if (n > 0 and self.toks[n - 1].text in ("⌀", "ø", "m", "r", "#", "x")) or (
                self.toks[m.start].text in ("mm", "millimetre", "millimeter")):
            return feats        # "the ⌀10 counterbore", "M6 holes": a size, not a count
        if len(feats) < count:
            text = self.span_text(self.mentions[start].start, self.mentions[end - 1].end)[0]
            self.problems.append(f"'{self.toks[self.mentions[start].start - 1].text} {text}': "
                                 f"S declares {len(feats)} such features")
            return feats
        if len(feats) == count:
            return feats
        groups: dict[tuple[object, ...], set[str]] = {}
        for f in feats:
            x = self.g.ix.features[f]
            groups.setdefault((x.region, x.type, x.diameter_mm, x.outer_diameter_mm,
                               x.width_mm), set()).add(f)
        fits = [g for g in groups.values() if len(g) == count]
        return fits[0] if len(fits) == 1 else feats

    def _number_list(self, j: int) -> tuple[list[int], int]:
        """Numbers from mention j on: "3 and 4", "1, 2 & 3", "1 through 4", "1-4" (a range:
        adjacent numbers or 'through', 'to', 'thru' between them)."""
        ms = self.mentions
        numbers = [int(ms[j].value)]  # type: ignore[call-overload]
        end = j + 1
        while end < len(ms):
            word = self.toks[ms[end].start].text
            if ms[end].kind == "number":
                b = int(ms[end].value)  # type: ignore[call-overload]
                numbers += list(range(numbers[-1] + 1, b + 1))
                end += 1
                continue
            if end + 1 < len(ms) and ms[end + 1].kind == "number" and \
                    word in ("and", "or", "&", ",", "through", "to", "thru", "till", "until"):
                b = int(ms[end + 1].value)  # type: ignore[call-overload]
                if word in ("and", "or", "&", ","):
                    numbers.append(b)
                else:
                    numbers += list(range(numbers[-1] + 1, b + 1))
                self.used.add(end)
                end += 2
                continue
            break
        return numbers, end

    def _mention_at(self, token: int) -> int:
        """The index of the mention covering token position `token`."""
        return next(i for i, m in enumerate(self.mentions) if m.start <= token < m.end)

    def _word_sense(self, k: int, end: int) -> str | None:
        """The feature sense of the feature word in mentions [k, end)."""
        for m in self.mentions[k:end]:
            if m.kind == "ftype":
                return m.name
        return None

    def _of_type(self, feats: set[str], ftype: str) -> set[str]:
        return {f for f in feats if self.g.ix.features[f].type == ftype}

    def _pronoun_before(self, k: int) -> bool:
        j = self.mentions[k].start - 1
        return j >= 0 and self.toks[j].text in ("its", "their", "it's", "same")

    def _count_before(self, k: int) -> int | None:
        """A count right before a feature reference ("the four bolt holes")."""
        j = k - 1
        while j >= 0 and self.mentions[j].kind in ("modifier", "role", "place", "function"):
            j -= 1
        if j >= 0 and self.mentions[j].kind == "number":
            return int(self.mentions[j].value)  # type: ignore[call-overload]
        return None

    def _fix_note(self, a: int, b: int) -> str:
        return "; ".join(f"'{self.toks[i].text}' read as '{self.fixed[i]}'"
                         for i in range(a, b) if i in self.fixed)

    def _region_ref(self, k: int, places: list[int],
                    probe: bool = False) -> tuple[Reference | None, int]:
        """A region reference starting at mention k (with pending place words before it)."""
        g, ms = self.g, self.mentions
        m = ms[k]
        start = places[0] if places else k
        regions: set[str] = set()
        end = k + 1
        bare = False
        place_words = [self.toks[ms[p].start].text for p in places]
        if m.kind == "region_id":
            regions = {str(m.value)}
            if end < len(ms) and ms[end].kind == "region_word":
                end += 1
        elif m.kind == "letter":
            # "A face", "A-side"
            nxt = k + 1
            if nxt < len(ms) and ms[nxt].kind == "region_word":
                regions = self._regions_by_letter(str(m.value))
                end = nxt + 1
            else:
                return None, k
        elif m.kind == "region_word":
            nxt = k + 1
            if nxt < len(ms) and ms[nxt].kind == "letter":
                regions = self._regions_by_letter(str(ms[nxt].value))
                end = nxt + 1
            elif nxt < len(ms) and ms[nxt].kind == "datum" and ms[nxt].value:
                # "datum face A-P": the face the plane datum is on
                regions = {str(ms[nxt].value)}
                end = nxt + 1
            elif nxt < len(ms) and ms[nxt].kind == "number":
                regions = self._regions_by_letter(str(ms[nxt].value))
                end = nxt + 1 if regions else end
            elif nxt < len(ms) and ms[nxt].kind == "region_word" and not place_words:
                # "the end face", "the side surface": the first word says which
                regions = self._regions_by_place([self.toks[m.start].text])
                end = nxt + 1 if regions else end
            if not regions and place_words:
                regions = self._regions_by_place(place_words)
                if regions and "relations" in g.lex.rules:
                    # "the inner face with the two counterbores": the place and the relation
                    # both say which face (the relation's faces, where they are among the
                    # place's; else both)
                    rel = self._relation(end)
                    if rel is not None:
                        hosted, end = rel
                        regions = (regions & hosted) or (regions | hosted)
            if not regions:
                # by relation: "the face that carries the bolt holes", "the end with the O-ring
                # groove"
                rel = self._relation(end)
                if rel is not None:
                    hosted, rel_end = rel
                    regions = hosted
                    end = rel_end
            if not regions and not place_words:
                # a bare "the face": every region (more than asked, never less), unless the
                # request names something else the face is context for
                regions = set(g.ix.regions)
                bare = True
        elif m.kind == "place":
            words = [*place_words, self.toks[m.start].text]
            nxt = k + 1
            if nxt < len(ms) and ms[nxt].kind == "region_word":
                end = nxt + 1
            regions = self._regions_by_place(words)
        if regions and "relations" in g.lex.rules and any(
                ms[i].kind == "region_word" for i in range(start, end)):
            regions = self._beside_uninspected(regions)
        if not regions:
            return None, k
        if probe:
            return Reference(set(), regions, None, ms[start].start, ms[end - 1].end, ""), end
        for i in range(start, end):
            if i in self.used:
                continue
            self.used.add(i)
        text, a, b = self.span_text(ms[start].start, ms[end - 1].end)
        self.spans.append(Span(text, a, b, "region", tuple(sorted(regions)),
                               self._fix_note(ms[start].start, ms[end - 1].end)))
        return Reference(set(), regions, None, ms[start].start, ms[end - 1].end, text,
                         bare, from_place=bool(place_words) or m.kind == "place"), end

    def _beside_uninspected(self, regions: set[str]) -> set[str]:
        """"the collar end": a band S inspects nothing on, with a face word, is the end its
        description says it is next to (a region id in the description)."""
        inspected = set().union(*self.g._constituent_regions.values())
        if regions & inspected:
            return regions
        beside = {rid for r in regions for rid in self.g.ix.regions
                  if rid not in regions and re.search(rf"\b{re.escape(rid)}\b",
                                                      self.g.ix.regions[r].description)}
        return beside or regions

    def _relation(self, k: int) -> tuple[set[str], int] | None:
        """After a region word: "that carries | with | has ... <feature reference>" -> the
        regions hosting those features."""
        ms = self.mentions
        j = k
        saw_relation = False
        roles: list[int] = []
        landmarks: list[int] = []       # words S's face descriptions use ("the drain hole")
        described = "landmarks" in self.g.lex.rules
        while j < len(ms) and (ms[j].kind in ("neutral", "role", "number", "function",
                                              "relation", "modifier")
                               or (ms[j].kind == "char"
                                   and self.toks[ms[j].start].text in self.g.lex.relations)
                               or (described and saw_relation and ms[j].kind == "unknown"
                                   and bool(self.toks[ms[j].start].forms
                                            & self.g.vocab.words))):
            word = self.toks[ms[j].start].text
            if ms[j].kind == "unknown":
                landmarks.append(j)
            elif ms[j].kind == "relation" or forms_of(word) & self.g.lex.relations:
                saw_relation = True
            elif ms[j].kind == "role" or (ms[j].kind == "function"
                                          and self._as_role(ms[j]) is not None):
                roles.append(j)
            elif ms[j].kind in ("number", "modifier", "char"):
                pass
            elif ms[j].kind != "neutral":
                break
            j += 1
        if not saw_relation or j >= len(ms):
            return None
        if ms[j].kind == "concept":
            cid = str(ms[j].value)
            feats, regs = self.g._concept_leaves(cid)
            hosts = {self.g.ix.features[f].region for f in feats} | regs
            if hosts:
                for i in range(k, j + 1):
                    self.used.add(i)
                self.explain(ms[j], "relation", sorted(hosts), note=f"hosts {cid}")
                return hosts, j + 1
            return None
        negated = [i for i in range(k, j) if self.toks[ms[i].start].text in
                   ("no", "not", "without", "none")]
        if negated:
            # "the face with no holes": a face by what it lacks is not resolved
            for i in negated:
                self.unexplained.append(self.span_text(ms[i].start, ms[i].end)[0])
            return None
        if landmarks and ms[j].kind == "ftype":
            # "the end with the drain hole": a feature S describes on a face but does not
            # inspect; the face is the one whose description names it
            end = j + 1
            while end < len(ms) and ms[end].kind == "ftype":
                end += 1
            words = [self.toks[ms[i].start] for i in (*landmarks, *range(j, end))]
            hosts = {rid for rid, forms in self.g._region_forms.items()
                     if all(t.forms & forms for t in words)}
            if not hosts:
                return None
            for i in range(k, end):
                self.used.add(i)
            text, a, b = self.span_text(ms[landmarks[0]].start, ms[end - 1].end)
            self.spans.append(Span(text, a, b, "relation", tuple(sorted(hosts)),
                                   "the face S describes with it (not itself inspected)"))
            return hosts, end
        if landmarks:
            return None
        if ms[j].kind in ("ftype", "feature_id", "ordinal"):
            saved = len(self.spans)
            ref, end = self._feature_ref(j, roles)
            if ref is None:
                return None
            del self.spans[saved:]
            hosts = {self.g.ix.features[f].region for f in ref.features}
            counts = [int(ms[i].value) for i in range(k, j)  # type: ignore[call-overload]
                      if ms[i].kind == "number"]
            if "counts" in self.g.lex.rules and len(counts) == 1:
                # "the side with only one groove": the faces carrying that many of them
                exact = {h for h in hosts if sum(self.g.ix.features[f].region == h
                                                 for f in ref.features) == counts[0]}
                hosts = exact or hosts
            e = end
            while e < len(ms) and ms[e].kind in ("neutral", "modifier"):
                e += 1
            if e < len(ms) and ms[e].kind == "exit":
                # "the face where the holes come out": not the face they start from
                hosts = set(self.g.ix.regions)
                for i in range(end, e + 1):
                    self.used.add(i)
                    self.explain(ms[i], "neutral" if ms[i].kind != "exit" else "relation",
                                 note="" if ms[i].kind != "exit" else
                                 "where they come out: every face, their exit is not in S")
                end = e + 1
            for i in range(k, end):
                self.used.add(i)
            text, a, b = self.span_text(ms[k].start, ms[end - 1].end)
            self.spans.append(Span(text, a, b, "relation", tuple(sorted(hosts)),
                                   f"the face carrying {', '.join(sorted(ref.features))}"))
            return hosts, end
        return None

    # ---- context ----------------------------------------------------------------------------

    def _after_preposition(self, ref: Reference) -> bool:
        modifiers = {i for m in self.mentions if m.kind == "modifier"
                     for i in range(m.start, m.end)}
        i = ref.start - 1
        while i >= 0 and (self.toks[i].text in ("the", "a", "an", "this", "that", "its", "their",
                                                "our", "your") or i in modifiers):
            i -= 1
        return i >= 0 and self.toks[i].text in _FEATURE_PREPOSITIONS

    def _described_landmark(self, k: int) -> bool:
        """A word of S's own face descriptions after a locating word ("bolt hole 4 next to the
        pilot"): the user points at the part in S's terms."""
        t = self.toks[self.mentions[k].start]
        if not (t.forms & self.g.vocab.words):
            return False
        i = self.mentions[k].start - 1
        while i >= 0 and self.toks[i].text in ("the", "a", "an", "its", "to", "from", "of"):
            i -= 1
        return i >= 0 and self.toks[i].text in (
            "next", "near", "beside", "opposite", "around", "behind", "under", "below", "above",
            "across", "nearest", "closest", "adjacent")

    def _implied(self, m: Mention) -> set[str]:
        """The characteristics the words of a concept's own name evoke ("hole spacing",
        "seat consistency", "flatness of A")."""
        out: set[str] = set()
        toks = self.toks[m.start:m.end]
        for sense in self.g.lex.characteristics:
            if sense.name == "any":
                continue
            if any(matches_at(toks, i, p) for p in sense.phrases for i in range(len(toks))):
                out |= set(sense.values)
        return out

    def _quantifier(self, m: Mention) -> bool:
        """A whole-part word that only quantifies ("all", "every", "the way it's drawn")."""
        if m.end - m.start != 1:
            return False
        forms = self.toks[m.start].forms
        return any(forms & forms_of(q) for q in self.g.lex.quantifiers)

    def _located_by(self, ref: Reference) -> bool:
        """Whether a reference follows a word that locates something else by it ("the groove
        under the counterbores", "the hole opposite H3", "in line with hole 2")."""
        i = ref.start - 1
        while i >= 0 and self.toks[i].text in ("the", "a", "an", "its", "their", "this", "to",
                                               "from", "with", "of"):
            i -= 1
        return i >= 0 and self.toks[i].text in (
            "under", "below", "above", "beneath", "underneath", "over", "near", "nearer",
            "nearest", "next", "beside", "behind", "opposite", "across", "beyond", "past",
            "closest", "furthest", "farthest", "line", "inline", "adjacent", "between",
            "diagonally", "around", "along")

    def _partner(self, ref: Reference) -> bool:
        """Whether a reference follows a comparison word ("with", "to", "against")."""
        i = ref.start - 1
        while i >= 0 and self.toks[i].text in ("the", "a", "an", "its", "their", "this"):
            i -= 1
        return i >= 0 and self.toks[i].text in (
            "with", "to", "against", "relative", "and", "wrt", "versus", "vs", "from", "under",
            "below", "above", "beneath", "over", "near", "nearer", "nearest", "next", "beside",
            "behind", "opposite", "across", "beyond", "past", "inside", "closest", "furthest")

    def _hosts(self, ref: Reference) -> set[str]:
        return {self.g.ix.features[f].region for f in ref.features} | ref.regions

    def _contains(self, outer: Reference, inner: Reference) -> bool:
        """Whether `inner` lies within `outer`: its features are among outer's, or on outer's
        faces."""
        if outer is inner or not (inner.features or inner.regions):
            return False
        if inner.features and outer.features:
            return inner.features <= outer.features and inner.features != outer.features
        if outer.regions and not outer.features:
            return self._hosts(inner) <= outer.regions and (bool(inner.features)
                                                             or inner.regions < outer.regions)
        return False

    def _concept_refs(self, req: _Request) -> list[Reference]:
        out = []
        for m in req.concepts:
            cid = str(m.value)
            if self.g.ix.concepts[cid].kind == "function":
                continue
            feats, regs = self.g._concept_leaves(cid)
            text, _, _ = self.span_text(m.start, m.end)
            out.append(Reference(feats, regs, cid, m.start, m.end, text))
        return out

    def _drop_context(self, req: _Request) -> None:
        """A reference that only says where another one is ("hole 3 on the bolt circle", "the
        groove in the upright", a bare "face" beside a named feature) is context, not a
        target of its own; dropping it narrows to what the request points at."""
        refs = req.refs
        concept_refs = self._concept_refs(req)
        everything = refs + concept_refs
        keep: list[Reference] = []
        for ref in refs:
            others = [o for o in everything if o is not ref]
            part_of = [o for o in others if self._part_of(ref, o)]
            if part_of:
                # "the through hole of CB2", "the bore in counterbore one": the feature word
                # names a part of the feature that follows
                self._as_context(ref, "names a part of what follows")
                if "counts" in self.g.lex.rules and self._word_sense(
                        self._mention_at(ref.start), self._mention_at(ref.end - 1) + 1) == "hole" \
                        and all(self.g.ix.features[f].type == "counterbore"
                                for o in part_of for f in o.features):
                    req.inner = True    # of a counterbore: its inner bore
                continue
            if ref.bare and others:
                self._as_context(ref)
                continue
            if self._located_by(ref) and any(o.start < ref.start for o in others):
                self._as_context(ref, "says which one the reference before it is")
                if "geometry" in self.g.lex.rules:
                    before = [o for o in refs if o is not ref and o.start < ref.start
                              and o.features]
                    if before:
                        self._place_by(max(before, key=lambda o: o.start), ref)
                continue
            if self._after_preposition(ref) and any(
                    self._contains(ref, o) for o in others
                    if not ("geometry" in self.g.lex.rules and self._located_by(o))):
                self._as_context(ref)
                continue
            keep.append(ref)
        drop_concepts = set()
        for cref in concept_refs:
            others = [o for o in keep + concept_refs if o is not cref]
            if self._after_preposition(cref) and any(self._contains(cref, o) for o in others):
                drop_concepts.add(cref.start)
        if drop_concepts:
            for m in [m for m in req.concepts if m.start in drop_concepts]:
                self.explain(m, "context", [str(m.value)], note="says where; not a target")
            req.concepts = [m for m in req.concepts if m.start not in drop_concepts]
        req.refs = keep

    def _place_by(self, target: Reference, anchor: Reference) -> None:
        """Narrow `target` by where its features lie from `anchor`'s, on the anchor's face, from
        S's basic locations: "opposite", "across from" (the farthest, and those in line with
        the anchor unless "diagonally"), "next to" (the nearest, and the nearest in line along
        each edge direction), "in line with" (sharing a coordinate). Only ever narrows to a
        non-empty set; a relation it cannot read leaves the target as it was."""
        i = anchor.start - 1
        while i >= 0 and self.toks[i].text in ("the", "a", "an", "its", "their", "this", "to",
                                               "from", "with", "of"):
            i -= 1
        word = self.toks[i].text if i >= 0 else ""
        diagonal = word in ("diagonal", "diagonally") or (
            i > 0 and self.toks[i - 1].text in ("diagonal", "diagonally"))
        chosen: set[str] = set()
        for a_id in sorted(anchor.features):
            # several anchors ("#2": hole 2 and counterbore 2): what lies so from any of them
            chosen |= self._placed(target, a_id, word, diagonal)
        if not chosen or chosen == target.features:
            return
        target.features = chosen
        for n, sp in enumerate(self.spans):
            if sp.role == "feature" and sp.start == self.toks[target.start].start:
                self.spans[n] = Span(sp.text, sp.start, sp.end, sp.role, tuple(sorted(chosen)),
                                     "; ".join(x for x in (sp.note, f"{word} "
                                               f"{', '.join(sorted(anchor.features))}, from "
                                               "S's basic locations") if x))

    def _placed(self, target: Reference, a_id: str, word: str, diagonal: bool) -> set[str]:
        """The target's features that lie `word` from feature `a_id` on its face."""
        features = self.g.ix.features

        def at(f: str) -> tuple[float, float] | None:
            x = features[f]
            if x.center_u_mm is None or x.center_v_mm is None:
                return None
            return x.center_u_mm, x.center_v_mm

        a = at(a_id)
        if a is None:
            return set()
        cands = {f: at(f) for f in target.features if f != a_id
                 and features[f].region == features[a_id].region and at(f) is not None}
        if not cands:
            return set()

        def dist(f: str) -> float:
            p = cands[f]
            assert p is not None
            return float(((p[0] - a[0]) ** 2 + (p[1] - a[1]) ** 2) ** 0.5)

        def inline(f: str) -> bool:
            p = cands[f]
            assert p is not None
            return abs(p[0] - a[0]) < 0.5 or abs(p[1] - a[1]) < 0.5

        chosen: set[str] = set()
        if word in ("opposite", "across", "diagonal", "diagonally", "furthest", "farthest"):
            far = max(dist(f) for f in cands)
            chosen = {f for f in cands if dist(f) >= far - 0.5}
            if not diagonal and word not in ("furthest", "farthest"):
                chosen |= {f for f in cands if inline(f)}
        elif word in ("next", "beside", "adjacent", "nearest", "closest", "neighbouring",
                      "neighboring"):
            near = min(dist(f) for f in cands)
            chosen = {f for f in cands if dist(f) <= near + 0.5}
            for axis in (0, 1):
                for sign in (-1, 1):
                    row = [f for f in cands if inline(f)
                           and sign * (cands[f][axis] - a[axis]) > 0.5]  # type: ignore[index]
                    if row:
                        chosen.add(min(row, key=dist))
        elif word in ("line", "inline"):
            chosen = {f for f in cands if inline(f)}
        return chosen

    def _as_context(self, ref: Reference, note: str = "says where; not a target") -> None:
        for i, sp in enumerate(self.spans):
            if sp.role in ("region", "feature") and sp.text == ref.label and \
                    sp.start == self.toks[ref.start].start:
                self.spans[i] = Span(sp.text, sp.start, sp.end, "context", sp.targets, note)

    def _part_of(self, generic: Reference, specific: Reference) -> bool:
        """A feature word without a number or id, then 'of' or 'in', then a narrower feature."""
        if not (generic.features and specific.features) or specific.start < generic.end:
            return False
        if any(t.text[-1:].isdigit() for t in self.toks[generic.start:generic.end]):
            return False
        between = [t.text for t in self.toks[generic.end:specific.start]]
        words = [w for w in between if w not in ("the", "a", "an", "its", "this")]
        return (words in (["of"], ["in"], ["inside"], ["within"], ["under"])
                and specific.features < generic.features)

    def _with_context(self, requests: list[_Request]) -> list[_Request]:
        """Requests that only say where ("On the bolt pattern face, the third hole ...", "step
        height, top.") join the neighbour they locate; then context references are dropped."""
        out: list[_Request] = []
        i = 0
        while i < len(requests):
            req = requests[i]
            only_refs = req.refs and not (req.chars or req.functions or req.concepts) \
                and not any(r.bare for r in req.refs)
            if only_refs:
                nxt = requests[i + 1] if i + 1 < len(requests) else None
                prev = out[-1] if out else None
                target = None
                for cand in (nxt, prev):
                    if cand is None or not (cand.refs or cand.concepts):
                        continue
                    inner = cand.refs + self._concept_refs(cand)
                    if all(any(self._contains(r, o) for o in inner) for r in req.refs):
                        target = cand
                        break
                if target is not None:
                    for r in req.refs:
                        self._as_context(r)
                    i += 1
                    continue
            out.append(req)
            i += 1
        out = self._topics(out)
        if "apposition" in self.g.lex.rules:
            out = self._appositions(out)
        for req in out:
            self._drop_context(req)
        return out

    def _narrow_to(self, req: _Request, said: list[Reference]) -> None:
        """An apposition says which of what the request named it means ("the shallow groove
        on the long side, the side with only one groove"): the request's references keep what
        lies in it, where that leaves any."""
        faces = set().union(*(r.regions for r in said if not r.features))
        feats = set().union(*(r.features for r in said))
        for ref in req.refs:
            if ref.features:
                keep = (ref.features & feats) if feats else {
                    f for f in ref.features if self.g.ix.features[f].region in faces}
                if keep and keep != ref.features:
                    ref.features = keep
                    self._retarget(ref, keep, "narrowed by the words after it")
            elif ref.regions and faces and ref.regions & faces:
                ref.regions = ref.regions & faces

    def _retarget(self, ref: Reference, targets: set[str], note: str) -> None:
        for n, sp in enumerate(self.spans):
            if sp.role in ("feature", "region") and sp.start == self.toks[ref.start].start:
                self.spans[n] = Span(sp.text, sp.start, sp.end, sp.role, tuple(sorted(targets)),
                                     "; ".join(x for x in (sp.note, note) if x))

    def _restates(self, ref: Reference, faces: set[str], features: set[str]) -> bool:
        """Whether a reference names only what was named already: features among `features`,
        or faces among `faces` (a face reference, not a feature on one of them)."""
        if ref.features:
            return ref.features <= features
        return bool(ref.regions) and ref.regions <= faces

    def _appositions(self, requests: list[_Request]) -> list[_Request]:
        """"Check the upright for bow, the inner face with the counterbores on it", "Is the base
        warped? I mean the inside face with the holes": references alone, right after a
        request with characteristics, on faces that request already names, say again which
        face is meant; they are not a request of their own (the request keeps its own, wider,
        references, so nothing it named is lost)."""
        out: list[_Request] = []
        for req in requests:
            prev = out[-1] if out else None
            if prev is not None and self._targets_only(req) and prev.chars \
                    and prev.ended_by in (",", ".", "?", "!", ";") \
                    and not prev.functions and not prev.excluded:
                mine = req.refs + self._concept_refs(req)
                theirs = prev.refs + self._concept_refs(prev)
                faces = set().union(*(self._hosts(r) for r in theirs)) if theirs else set()
                feats = set().union(*(r.features for r in theirs)) if theirs else set()
                if theirs and all(self._restates(r, faces, feats) for r in mine):
                    if "counts" in self.g.lex.rules:
                        self._narrow_to(prev, mine)
                    for r in req.refs:
                        self._as_context(r, "says again which face is meant")
                    for m in req.concepts:
                        self.explain(m, "context", [str(m.value)],
                                     note="says again which face is meant")
                    continue
            out.append(req)
        return out

    def _targets_only(self, req: _Request) -> bool:
        return bool(req.refs or req.concepts) and not (req.chars or req.functions or req.direct) \
            and all(self.g.ix.concepts[str(m.value)].kind != "function" for m in req.concepts)

    def _chars_only(self, req: _Request) -> bool:
        return bool(req.chars) and not (req.refs or req.concepts or req.functions or req.direct)

    def _shares(self, listed: _Request, described: _Request) -> bool:
        """Whether the references of `listed` ("CB1 and ...") are features like those of
        `described` ("... CB2 inner diameters") that its characteristics apply to."""
        mine = listed.refs + self._concept_refs(listed)
        theirs = described.refs + self._concept_refs(described)
        if not mine or not all(r.features and not r.regions for r in mine + theirs):
            return False
        chars = self._chars(described.chars)
        return all(self._select(chars, [r]) for r in mine)

    def _topics(self, requests: list[_Request]) -> list[_Request]:
        """Telegraphic requests: "Upright front face: flatness and damage", "seat depth,
        central counterbore": a reference closed by ':' or ',' (or ' - ') next to a request of
        characteristics only is what those characteristics are of, not a request of its own."""
        out: list[_Request] = []
        i = 0
        while i < len(requests):
            req = requests[i]
            nxt = requests[i + 1] if i + 1 < len(requests) else None
            if nxt is not None and req.ended_by in ("and", ",", "&") and self._targets_only(req) \
                    and nxt.chars and (nxt.refs or nxt.concepts) and not nxt.functions and (
                        any(m.name in RELATION_CHARACTERISTICS for m in nxt.chars)
                        or self._shares(req, nxt)):
                # "H1 and H2 24 apart", "CB1 and CB2 seat depths match": what is compared
                merged = _Request(chars=nxt.chars, refs=req.refs + nxt.refs,
                                  concepts=req.concepts + nxt.concepts, ended_by=nxt.ended_by,
                                  excluded=nxt.excluded)
                requests = requests[:i] + [merged] + requests[i + 2:]
                continue
            if nxt is not None and req.ended_by in (":", ",", ";") and not req.excluded \
                    and not nxt.excluded and (
                        (self._targets_only(req) and self._chars_only(nxt))
                        or (self._chars_only(req) and self._targets_only(nxt))):
                merged = _Request(chars=req.chars + nxt.chars, refs=req.refs + nxt.refs,
                                  concepts=req.concepts + nxt.concepts,
                                  ended_by=nxt.ended_by)
                requests = requests[:i] + [merged] + requests[i + 2:]
                continue
            out.append(req)
            i += 1
        return out

    # ---- scope ------------------------------------------------------------------------------

    def _reqs_of_ref(self, ref: Reference) -> list[Requirement]:
        g = self.g
        out = []
        for r in g._reqs:
            cf = g._constituent_features[r.id]
            cr = g._constituent_regions[r.id]
            if ref.features and (r.feature in ref.features
                                 or (r.relates and cf and cf <= ref.features)):
                out.append(r)
            elif ref.regions and cr and cr <= ref.regions and not (ref.features and r.feature):
                # a reference to features and faces (a concept's) selects the faces' own
                # requirements; one to faces alone selects everything on them
                out.append(r)
        return out

    def _chars(self, chars: list[Mention]) -> set[str]:
        specific = [m for m in chars if m.name != "any"]
        use = specific or chars
        if any(m.name == "defect" for m in use):
            # "dent depth", "dings deeper than allowed": the depth of the defect
            use = [m for m in use if m.name not in ("depth", "size")]
        if any(m.name == "consistency" for m in use):
            # "the same size", "equally deep", "match in diameter": the other words say what
            # is compared, and the comparison brings its measurements (Expand_S)
            use = [m for m in use if m.name == "consistency"]
        out: set[str] = set()
        for m in use:
            out |= set(m.value)  # type: ignore[call-overload]
        return out

    def _select(self, chars: set[str], refs: list[Reference]) -> list[str]:
        g = self.g
        picked: list[str] = []
        if not refs:
            return [r.id for r in g._reqs if r.characteristic in chars]
        feats_all = set().union(*(r.features for r in refs))
        for ref in refs:
            for r in self._reqs_of_ref(ref):
                if r.characteristic in chars:
                    picked.append(r.id)
        rel = chars & RELATION_CHARACTERISTICS
        if rel and feats_all:
            # only a relation among the features named: "the spacing between hole 1 and hole
            # 4" where S relates 1 to 2 is not a spacing S inspects
            picked += [r.id for r in g._reqs if r.characteristic in rel
                       and g._constituent_features[r.id]
                       and g._constituent_features[r.id] <= feats_all]
        return list(dict.fromkeys(picked))

    def _resolve(self, requests: list[_Request]) -> EmbeddedGrounding:
        g = self.g
        concepts: list[str] = []
        requirements: list[str] = []
        matched: dict[str, str] = {}
        problems: list[str] = list(self.problems)
        everything = [r.id for r in g._reqs]

        def concept_ref(m: Mention) -> Reference:
            cid = str(m.value)
            feats, regs = g._concept_leaves(cid)
            text, a, b = self.span_text(m.start, m.end)
            return Reference(feats, regs, cid, m.start, m.end, text)

        requests = self._with_context(requests)
        # "everything, including the bolt holes": a whole-part word stays whole beside an
        # addition; otherwise, beside any other target, it only quantifies that target
        targeted = not self.adding and any(r.refs or r.concepts or r.chars for r in requests
                                           if not r.excluded)
        for n, req in enumerate(requests):
            joiners = [m for m in req.chars if self.toks[m.start].text == "between"]
            if joiners and (len(req.chars) > len(joiners) or req.concepts):
                # "consistency between the counterbores": 'between' only joins
                for m in joiners:
                    self.explain(m, "neutral", note="joins what is compared")
                req.chars = [m for m in req.chars if m not in joiners]
            has_chars = bool(req.chars)
            quantified = False
            for m in req.direct:
                requirements.append(str(m.value))
                self.explain(m, "requirement", [str(m.value)], note="S's requirement id")
            # functions
            for m in req.functions:
                text, _, _ = self.span_text(m.start, m.end)
                if m.value == "whole" and self._quantifier(m) and targeted:
                    self.explain(m, "neutral", note="a quantifier of what else is named")
                    quantified = True
                    continue
                if m.value == "whole":
                    # the whole part is every requirement, whatever S's function concepts
                    # call themselves
                    requirements += everything
                    self.explain(m, "function", ["every requirement"], note="the whole part")
                    continue
                chosen = self._function_concepts(str(m.value))
                if chosen:
                    concepts += chosen
                    for c in chosen:
                        matched.setdefault(c, text)
                    self.explain(m, "function", chosen)
                else:
                    requirements += everything
                    self.explain(m, "function", ["every requirement"],
                                 note=f"S declares no {m.value} function: every requirement")
            if quantified:
                # "everything on face B": the face, not only the face's own requirements
                for m in [m for m in req.concepts if g.ix.concepts[str(m.value)].kind == "region"]:
                    regs = g._concept_leaves(str(m.value))[1]
                    if regs:
                        text, _, _ = self.span_text(m.start, m.end)
                        req.refs.append(Reference(set(), set(regs), None, m.start, m.end, text))
                        self.explain(m, "region", sorted(regs), note=f"the face of {m.value}")
                        req.concepts = [c for c in req.concepts if c is not m]
            for m in [m for m in req.concepts
                      if g.ix.concepts[str(m.value)].kind == "function"]:
                # a function S declares is taken whole, whatever else the request says
                concepts.append(str(m.value))
                matched.setdefault(str(m.value), self.span_text(m.start, m.end)[0])
                self.explain(m, "concept", [str(m.value)])
                req.concepts = [c for c in req.concepts if c is not m]
            concept_refs = [concept_ref(m) for m in req.concepts]
            refs = req.refs + concept_refs
            if not has_chars:
                for m, ref in zip(req.concepts, concept_refs, strict=True):
                    cid = str(m.value)
                    kind = g.ix.concepts[cid].kind
                    if kind == "function":
                        concepts.append(cid)
                        matched.setdefault(cid, ref.label)
                        self.explain(m, "concept", [cid])
                    else:
                        concepts.append(cid)
                        matched.setdefault(cid, ref.label)
                        self.explain(m, "concept", [cid])
                for ref in req.refs:
                    got = [r.id for r in self._reqs_of_ref(ref)]
                    if not got and ref.from_place and targeted:
                        # "this flange", "the disc": a place word naming a face S declares
                        # nothing on, beside other targets, is the part itself
                        self._as_context(ref, "names a face S inspects nothing on")
                        continue
                    if not got:
                        problems.append(f"'{ref.label}' names nothing S inspects")
                    requirements += got
                continue
            chars = self._chars(req.chars)
            if req.inner:
                # the inner bore's diameter and depth, not the seat's
                inner = {c for c in chars if c not in ("diameter", "depth", "outer_diameter",
                                                       "seat_depth")}
                inner |= {"inner_diameter" for c in chars if c == "diameter"}
                inner |= {"inner_depth" for c in chars if c == "depth"}
                if inner & {"inner_diameter", "inner_depth"}:
                    chars = inner
            for m in req.concepts:
                # "the diagonal hole spacing against its true positions": a concept named by a
                # characteristic ("spacing") keeps it, whatever else the request asks of it
                chars |= self._implied(m)
            char_text = ", ".join(self.span_text(m.start, m.end)[0] for m in req.chars)
            if not refs:
                # borrow the next request's references, then the previous one's
                order = requests[n + 1:n + 2] + requests[max(0, n - 1):n]
                if "coordination" in g.lex.rules and n > 0 and self._continues(requests[n - 1]):
                    order.reverse()
                for other in order:
                    borrowed = other.refs + [concept_ref(m) for m in other.concepts]
                    got = self._select(chars, borrowed) if borrowed else []
                    if not got and borrowed:
                        regs = set().union(*({g.ix.features[f].region for f in b.features}
                                             | b.regions for b in borrowed))
                        got = self._select(chars, [Reference(set(), regs, None, 0, 0, "")])
                    if got:
                        requirements += got
                        break
                else:
                    got = self._select(chars, [])
                    if not got:
                        problems.append(f"'{char_text}': S inspects no such characteristic")
                    requirements += got
                for m in req.chars:
                    self.explain(m, "characteristic", sorted(set(m.value)))  # type: ignore
                for m in req.concepts:
                    self.explain(m, "concept", [str(m.value)])
                continue
            got_all: list[str] = []
            empty: list[Reference] = []
            for ref in refs:
                got = self._select(chars, [ref])
                if not got and chars & RELATION_CHARACTERISTICS:
                    got = self._select(chars, refs)
                if not got and ref.features:
                    # "the flatness of the side with the grooves", "warping around the bolt
                    # holes": a face characteristic of features is their faces'
                    hosts = {g.ix.features[f].region for f in ref.features}
                    got = [rid for rid in self._select(chars, [Reference(set(), hosts, None, 0,
                                                                         0, "")])
                           if not g.ix.requirements[rid].feature
                           and not g.ix.requirements[rid].relates]
                    if got:
                        self.spans.append(Span(ref.label, self.toks[ref.start].start,
                                               self.toks[ref.end - 1].end, "relation",
                                               tuple(sorted(hosts)),
                                               "the faces carrying them"))
                if not got:
                    empty.append(ref)
                got_all += got
            for ref in empty:
                if got_all and self._partner(ref):
                    # "concentric with its hole", "parallel to its datum": what it is compared
                    # with, not a target
                    self._as_context(ref)
                    continue
                problems.append(f"'{char_text}' of '{ref.label}': S inspects no such "
                                "characteristic there")
            requirements += got_all
            for m in req.chars:
                self.explain(m, "characteristic", sorted(set(m.value)))  # type: ignore
            for m in req.concepts:
                self.explain(m, "concept", [str(m.value)], note="narrowed by characteristic")
        self.spans.sort(key=lambda s: s.start)
        if self.outside:
            words = list(dict.fromkeys(self.outside))
            return g._abstain(self.text, self.spans,
                              "asks for what no specification of this system inspects: "
                              + ", ".join(f"'{w}'" for w in words), words)
        if self.unexplained:
            words = list(dict.fromkeys(self.unexplained))
            return g._abstain(self.text, self.spans,
                              "words that name nothing S inspects: "
                              + ", ".join(f"'{w}'" for w in words), words)
        if problems:
            return g._abstain(self.text, self.spans, "; ".join(problems), ())
        if not concepts and not requirements:
            return g._abstain(self.text, self.spans, "the instruction names nothing S "
                              "inspects", ())
        return EmbeddedGrounding(tuple(dict.fromkeys(concepts)),
                                 tuple(dict.fromkeys(requirements)), tuple(self.spans),
                                 g.lex.label, None, (), matched)

    def _continues(self, prev: _Request) -> bool:
        """Whether a request of characteristics only continues the list the request before it
        ended with ("the four holes for size | and position"): that request named its
        references first and its characteristics last, and ended with 'and' or a comma."""
        refs = prev.refs + self._concept_refs(prev)
        return (prev.ended_by in ("and", ",", "&") and bool(prev.chars) and bool(refs)
                and max(m.start for m in prev.chars) > max(r.start for r in refs))

    def _function_concepts(self, sense: str) -> list[str]:
        """S's function concepts for a function sense (by their names and aliases)."""
        lex = self.g.lex
        s = next(x for x in lex.functions if x.name == sense)
        out = []
        for c in self.g.ix.spec.concepts:
            if c.kind != "function":
                continue
            for text in (c.name, *c.aliases):
                ct = tokens(text)
                if any(any(matches_at(ct, i, p) for i in range(len(ct))) for p in s.phrases):
                    out.append(c.id)
                    break
        return out


def ground(instruction: str, spec: Specification | SpecIndex,
           lexicon: Lexicon) -> EmbeddedGrounding:
    """Ground an instruction with the embedded grounder and one lexicon revision."""
    return Grounder(spec, lexicon).ground(instruction)


def uncovered(reading: EmbeddedGrounding, index: SpecIndex,
              concepts: Iterable[str]) -> list[str]:
    """The requirements the embedded reading selects that another grounder's concepts do not
    reach (in S's order): what that grounding would silently leave out."""
    from app.domain.scope import expand
    wanted = expand(index, reading.concepts, reading.requirements)
    got = set(expand(index, concepts))
    return [rid for rid in wanted if rid not in got]


def words_selecting(reading: EmbeddedGrounding, index: SpecIndex,
                    missing: Iterable[str]) -> list[str]:
    """The instruction's words whose reading selects one of `missing`: its characteristic,
    its feature or face, or a concept that reaches it (every content word if none does)."""
    from app.domain.scope import expand
    missing = set(missing)
    out: list[str] = []
    for span in reading.explanation:
        if span.role in ("neutral", "value", "modifier", "context"):
            continue
        targets = set(span.targets)
        for rid in missing:
            req = index.requirements[rid]
            region = req.region or (index.features[req.feature].region if req.feature else None)
            if targets & ({req.characteristic, req.feature, region, rid} - {None}) or any(
                    t in index.concepts and rid in expand(index, [t]) for t in targets):
                out.append(span.text)
                break
    return list(dict.fromkeys(out)) or [s.text for s in reading.explanation
                                        if s.role not in ("neutral", "value")]


# the roles of the embedded reading that a VLM grounding must cite a span over: a
# characteristic, or a feature or face (by a reference, or by the name of S's concept for it);
# function words, relations and context are held by requirement coverage alone
CITED_ROLES = frozenset({"characteristic", "feature", "region", "concept"})


def locate(instruction: str, span: str) -> tuple[int, int] | None:
    """Where `span` occurs in the instruction, case and runs of white space aside (character
    offsets into the instruction); None if it does not occur, or is empty."""
    words = span.split()
    if not words:
        return None
    pattern = r"\s+".join(re.escape(w) for w in words)
    found = re.search(pattern, instruction, re.IGNORECASE)
    return (found.start(), found.end()) if found else None


def uncited(reading: EmbeddedGrounding, instruction: str,
            cited: Iterable[str | None]) -> tuple[list[str], list[str]]:
    """Hold a VLM's per-concept spans to the embedded reading.

    Returns (fabricated, unexplained): the cited spans that do not occur in the instruction (a
    concept justified by words the user did not write), and the instruction's characteristic,
    feature and face spans, as the embedded reading found them (CITED_ROLES), that no cited
    span overlaps (what the VLM's grounding leaves unexplained)."""
    fabricated: list[str] = []
    where: list[tuple[int, int]] = []
    for text in cited:
        if not text or not text.strip():
            continue                # a concept cited by no words: it explains none
        found = locate(instruction, text)
        if found is None:
            fabricated.append(text)
        else:
            where.append(found)
    unexplained = [s.text for s in reading.explanation if s.role in CITED_ROLES
                   and not any(a < s.end and s.start < b for a, b in where)]
    return list(dict.fromkeys(fabricated)), list(dict.fromkeys(unexplained))
