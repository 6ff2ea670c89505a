"""The shipped lexicon revisions of the embedded grounder, and loading one by its label.

Each revision is a file `r<N>.yaml` here (schema frame-lexicon/1) that is never edited once
shipped: `SHIPPED` holds each revision's content hash and a test holds the files to it. An
InstructionGrounded event records `r<N>:<hash>`; replay loads exactly that revision (and says
so when this installation does not ship it, or ships it altered). The newest revision grounds
new work orders. Change the words by adding a revision.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import yaml

from app.domain.grounding.lexicon import Lexicon, build

FOLDER = Path(__file__).resolve().parent
# revision -> content hash (sha256 of the canonical JSON, 12 hex digits); frozen once shipped
SHIPPED: dict[int, str] = {1: "9b7d46d32028", 2: "f2e8cbfa1266"}


class LexiconUnavailable(LookupError):
    """A recorded lexicon revision that this installation does not ship (or ships altered)."""


def shipped_revisions() -> list[int]:
    """The revisions this installation ships, oldest first."""
    return sorted(int(p.stem[1:]) for p in FOLDER.glob("r*.yaml") if p.stem[1:].isdigit())


def load(revision: int | None = None) -> Lexicon:
    """A shipped revision (default: the newest), read once."""
    return _load(revision if revision is not None else shipped_revisions()[-1])


@cache
def _load(chosen: int) -> Lexicon:
    path = FOLDER / f"r{chosen}.yaml"
    if not path.is_file():
        raise LexiconUnavailable(f"lexicon revision r{chosen} is not shipped with this "
                                 f"installation (shipped: "
                                 f"{', '.join(f'r{r}' for r in shipped_revisions())})")
    return build(yaml.safe_load(path.read_text(encoding="utf-8")))


def load_label(label: str) -> Lexicon:
    """The revision an event recorded as `r<N>:<hash>`; LexiconUnavailable if it is not shipped
    or its content no longer has that hash."""
    head, _, digest = label.partition(":")
    if not head.startswith("r") or not head[1:].isdigit():
        raise LexiconUnavailable(f"'{label}' is not a lexicon revision label (r<N>:<hash>)")
    lexicon = load(int(head[1:]))
    if digest and lexicon.digest != digest:
        raise LexiconUnavailable(f"lexicon revision {head} ships with content {lexicon.digest}, "
                                 f"not the {digest} recorded")
    return lexicon
