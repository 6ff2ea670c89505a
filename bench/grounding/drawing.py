"""A specification as its drawing sheet: what a user sees, without the grounder's vocabulary.

The paraphrase corpus (`bench/grounding/paraphrase/`) was written from these sheets, not from
the specification files: a sheet lists the part's faces (with the description a drawing would
carry), its features with their dimensions, every requirement with its characteristic, values
and datums, and the drawing's functional notes with the requirements each covers. It leaves out
every concept's aliases and the names of feature, group and region concepts, which are what the
embedded grounder matches; a corpus written from them would measure the grounder on its own
words.

    .venv/bin/python -m bench.grounding.drawing [WORKPIECE ...] > sheets.txt
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from app.domain.scope import expand
from app.domain.spec import Specification, SpecIndex, parse_specification

SPECS = Path(__file__).resolve().parents[2] / "specs"
# the benchmark world's 14 workpieces and the cube of the end-to-end tests
WORKPIECES = tuple(sorted(p.stem for p in (SPECS / "world").glob("*.yaml"))) + ("cube-l1",)


def load(workpiece: str) -> Specification:
    """The shipped specification of a workpiece."""
    document = yaml.safe_load((SPECS / f"{workpiece}.yaml").read_text(encoding="utf-8"))
    return parse_specification(document)


def _values(req: object) -> str:
    parts = []
    for field, label in (("nominal_mm", "nominal"), ("tolerance_mm", "±"),
                         ("upper_limit_mm", "max")):
        value = getattr(req, field)
        if value is not None:
            parts.append(f"{label} {value:g} mm")
    return ", ".join(parts)


def sheet(spec: Specification) -> str:
    """The drawing sheet of one specification, as plain text."""
    index = SpecIndex(spec)
    lines = [f"## {spec.id}: {spec.title} (family {spec.family})", "", "Faces:"]
    lines += [f"- {r.id}: {r.description}" for r in spec.regions]
    lines += ["", "Features:"]
    for f in spec.features:
        dims = {k: v for k, v in f.model_dump().items()
                if k not in ("id", "type", "region") and v not in (None, 0.0)}
        shown = ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                          for k, v in dims.items())
        lines.append(f"- {f.id}: {f.type} on {f.region} ({shown})")
    lines += ["", "Requirements (the only things this part is inspected for):"]
    for r in spec.requirements:
        where = [f"face {r.region}"] if r.region else []
        where += [f"feature {r.feature}"] if r.feature else []
        where += [f"relates {' & '.join(r.relates)}"] if r.relates else []
        note = f" - {r.description}" if r.description else ""
        datums = f", datums {'|'.join(r.datums)}" if r.datums else ""
        lines.append(f"- {r.id}: {r.characteristic} ({', '.join(where)}) {_values(r)}"
                     f"{datums}{note}")
    notes = [c for c in spec.concepts if c.kind == "function"]
    if notes:
        lines += ["", "Functional notes on the drawing (requirements each covers):"]
        lines += [f"- \"{c.name}\": {', '.join(expand(index, [c.id]))}" for c in notes]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("workpieces", nargs="*", default=list(WORKPIECES))
    args = parser.parse_args(argv)
    print("\n".join(sheet(load(w)) for w in args.workpieces))


if __name__ == "__main__":
    main()
