"""The minimum LOOK set of every benchmark object (eq. 11), and why no smaller one will do.

For each object of `specs/world/`: its family's LOOK library, the subset `compile_look_set`
selects, and an exhaustive check over every strictly smaller subset of the library, each shown
with a witness - two non-equivalent legal configurations that no LOOK of that subset predicts
disjoint appearances for, so the score of eq. 12 could not tell them apart.

    .venv/bin/python -m bench.look_sets.run
"""

from __future__ import annotations

from itertools import combinations

from app.domain.correspondence import compile_look_set, indistinguishable
from app.world import load_world


def main() -> None:
    """Print every object's selection and the exhaustive minimality check."""
    bad = 0
    for w in load_world():
        ix = w.index
        library = tuple(v.id for v in ix.spec.presentation.looks)
        chosen = compile_look_set(ix)
        classes = {ix.equivalence_class(x) for x in ix.configurations}
        print(f"{w.name} ({w.entry.family}, {w.entry.level}): {len(ix.configurations)} legal "
              f"configurations in {len(classes)} classes; library {', '.join(library)}")
        separated = indistinguishable(ix, chosen) is None
        print(f"  selected V* = {{{', '.join(chosen)}}}: "
              f"{'separates every class' if separated else 'DOES NOT SEPARATE'}")
        smaller = [s for k in range(1, len(chosen)) for s in combinations(library, k)]
        for subset in smaller:
            pair = indistinguishable(ix, subset)
            if pair is None:
                bad += 1
                print(f"  {{{', '.join(subset)}}} is smaller and separates: NOT MINIMAL")
            else:
                print(f"  {{{', '.join(subset)}}} cannot tell {pair[0]} from {pair[1]}")
        if not smaller:
            print("  (one LOOK: no smaller non-empty subset exists)")
        bad += not separated
    print(f"{bad} problem(s)")
    raise SystemExit(1 if bad else 0)


if __name__ == "__main__":
    main()
