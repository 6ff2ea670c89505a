"""Words of an instruction: tokens with their character spans and every lemma they may have.

Lemmas come from lemminflect (rule- and dictionary-based, no model download), so "warping",
"warped" and "warp" meet, "holes" and "hole", "bored" and "bore". A token also keeps its own
form, so a word lemminflect does not know ("warpage", "counterbores") still matches itself,
and a trailing plural "s" is stripped as a last resort. Identifiers such as "H3", "CB2" or
"face_A" split at the underscore; letters followed by digits stay one token.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache

from lemminflect import getAllLemmas

_TOKEN = re.compile(r"[a-z]+\d+[a-z]?|[a-z]+(?:'[a-z]{1,2})?|\d+(?:\.\d+)?|[⌀ø⌖◎∥#\".,;:!?&]")
# GD&T symbols beyond the four r1 knew (flatness, straightness, circularity, cylindricity,
# profiles, angularity, perpendicularity, runouts, symmetry): kept as tokens when a lexicon
# revision reads them (rule `symbols`), so a symbol is read or refused, never dropped
GDT_SYMBOLS = "⏥⏤○⌭⌒⌓∠⟂↗⌰⌯"
_TOKEN_SYMBOLS = re.compile(_TOKEN.pattern[:-2] + GDT_SYMBOLS + "]")
_SYMBOLS = {"⌀": "⌀", "ø": "⌀"}


@dataclass(frozen=True)
class Token:
    """One word of the instruction."""

    text: str                 # lower-cased surface form
    start: int                # character span in the instruction
    end: int
    forms: frozenset[str]     # the text and every lemma


@dataclass(frozen=True)
class Phrase:
    """A lexicon phrase: one set of forms per word."""

    text: str
    words: tuple[str, ...]
    forms: tuple[frozenset[str], ...]


@cache
def forms_of(word: str) -> frozenset[str]:
    """The word and every lemma lemminflect gives it (nouns, verbs, adjectives, adverbs)."""
    word = _SYMBOLS.get(word, word)
    out = {word}
    base, apostrophe, suffix = word.partition("'")
    if apostrophe:
        # a possessive or a contraction: "customer's" is "customer"; "isn't", "it's" stay
        # whole (the lexicon lists them)
        return frozenset(out | (forms_of(base) if suffix == "s" else set()))
    if word.isalpha():
        for lemmas in getAllLemmas(word).values():
            out.update(lemmas)
        if len(out) == 1 and len(word) > 3 and word.endswith("s") and not word.endswith("ss"):
            out.add(word[:-1])        # a plural lemminflect does not know ("counterbores")
            if word.endswith("es"):
                out.add(word[:-2])
    return frozenset(out)


def tokens(text: str, symbols: bool = False) -> list[Token]:
    """The instruction's tokens in order (`symbols`: the GD&T symbols of GDT_SYMBOLS too)."""
    # same-length rewrites, so spans stay the instruction's own: a spaced dash separates
    # like a semicolon ("hole 4 on the collar end - diameter")
    lowered = re.sub(r"(?<=\s)[-–—](?=\s)", ";",
                     text.lower().replace("_", " ").replace("’", "'"))
    pattern = _TOKEN_SYMBOLS if symbols else _TOKEN
    return [Token(m.group(0), m.start(), m.end(), forms_of(m.group(0)))
            for m in pattern.finditer(lowered)]


@cache
def phrase(text: str) -> Phrase:
    """A lexicon phrase, lemmatised as instructions are."""
    words = tuple(t.text for t in tokens(text, symbols=True))
    return Phrase(text, words, tuple(forms_of(w) for w in words))


def matches_at(toks: list[Token], i: int, p: Phrase) -> bool:
    """Whether phrase `p` matches the tokens starting at position i."""
    n = len(p.forms)
    if n == 0 or i + n > len(toks):
        return False
    return all(toks[i + k].forms & p.forms[k] for k in range(n))
