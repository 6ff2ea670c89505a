"""Cross-reference validation of a specification, with errors that name path and identifier."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from pydantic import ValidationError

from app.domain.spec.model import Specification


@dataclass(frozen=True)
class SpecError:
    """One problem in a specification document."""

    path: str
    message: str
    identifier: str | None = None


class SpecificationInvalid(ValueError):
    """The document is not a valid specification; `errors` lists every problem found."""

    def __init__(self, errors: Iterable[SpecError]) -> None:
        self.errors = tuple(errors)
        first = self.errors[0] if self.errors else SpecError("", "invalid")
        more = f" (and {len(self.errors) - 1} more)" if len(self.errors) > 1 else ""
        super().__init__(f"{first.path}: {first.message}{more}")


def _loc_path(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def parse_specification(document: Mapping[str, Any]) -> Specification:
    """Build and fully validate a Specification from a decoded YAML/JSON mapping."""
    if not isinstance(document, Mapping):
        raise SpecificationInvalid([SpecError("", "a specification must be a mapping/object")])
    try:
        spec = Specification.model_validate(dict(document))
    except ValidationError as exc:
        raise SpecificationInvalid(
            SpecError(_loc_path(tuple(e["loc"])), e["msg"]) for e in exc.errors()
        ) from None
    errors = check_references(spec)
    if errors:
        raise SpecificationInvalid(errors)
    return spec


def canonical_json(spec: Specification) -> str:
    """Canonical form: defaults filled in, keys sorted, no insignificant white space."""
    return json.dumps(
        spec.model_dump(mode="json", by_alias=True),
        sort_keys=True,
        separators=(",", ":"),
        ensure_ascii=False,
    )


def revision(spec: Specification) -> str:
    """The content hash (sha256 hex of the canonical form) that events cite."""
    return hashlib.sha256(canonical_json(spec).encode("utf-8")).hexdigest()


def _duplicates(path: str, ids: list[str]) -> list[SpecError]:
    seen: set[str] = set()
    errs = []
    for i, ident in enumerate(ids):
        if ident in seen:
            errs.append(SpecError(f"{path}[{i}].id", f"duplicate identifier '{ident}'", ident))
        seen.add(ident)
    return errs


def _concept_cycles(spec: Specification) -> list[SpecError]:
    graph = {c.id: c.includes for c in spec.concepts}
    index = {c.id: i for i, c in enumerate(spec.concepts)}
    state: dict[str, int] = {}
    errors: list[SpecError] = []

    def visit(node: str, trail: list[str]) -> None:
        state[node] = 1
        for nxt in graph.get(node, ()):
            if nxt not in graph:
                continue
            if state.get(nxt) == 1:
                cycle = " -> ".join([*trail[trail.index(nxt) :], nxt])
                errors.append(
                    SpecError(f"concepts[{index[node]}].includes", f"expansion cycle {cycle}", nxt)
                )
            elif nxt not in state:
                visit(nxt, [*trail, nxt])
        state[node] = 2

    for c in spec.concepts:
        if c.id not in state:
            visit(c.id, [c.id])
    return errors


def _check_requirement(spec: Specification, i: int, errors: list[SpecError]) -> None:
    r = spec.requirements[i]
    p = f"requirements[{i}]"
    regions = {g.id for g in spec.regions}
    features = {f.id: f for f in spec.features}
    datums = {d.id: d for d in spec.datums}
    if r.region not in regions:
        errors.append(SpecError(f"{p}.region", f"unknown region '{r.region}'", r.region))
    if r.characteristic in ("diameter", "depth", "true_position"):
        feat = features.get(r.feature or "")
        if r.feature is None:
            errors.append(SpecError(f"{p}.feature", f"{r.characteristic} needs a feature", r.id))
        elif feat is None:
            errors.append(SpecError(f"{p}.feature", f"unknown feature '{r.feature}'", r.feature))
        else:
            if feat.region != r.region:
                errors.append(
                    SpecError(
                        f"{p}.feature",
                        f"feature '{feat.id}' lies on region '{feat.region}', not on '{r.region}'",
                        feat.id,
                    )
                )
            if r.characteristic == "depth" and feat.depth_mm is None:
                errors.append(
                    SpecError(
                        f"{p}.characteristic",
                        f"depth of through hole '{feat.id}' is undefined",
                        feat.id,
                    )
                )
    elif r.feature is not None:
        errors.append(
            SpecError(f"{p}.feature", "flatness applies to a region, not a feature", r.id)
        )
    bilateral = r.characteristic in ("diameter", "depth")
    if bilateral and (r.nominal_mm is None or r.tolerance_mm is None or r.upper_limit_mm):
        errors.append(
            SpecError(
                p, f"{r.characteristic} needs nominal_mm and tolerance_mm (bilateral, eq. 20)", r.id
            )
        )
    if not bilateral and (r.upper_limit_mm is None or r.nominal_mm is not None):
        errors.append(SpecError(p, f"{r.characteristic} needs upper_limit_mm only (eq. 21)", r.id))
    for j, d in enumerate(r.datums):
        if d not in datums:
            errors.append(SpecError(f"{p}.datums[{j}]", f"unknown datum '{d}'", d))
        elif datums[d].region != r.region:
            errors.append(
                SpecError(
                    f"{p}.datums[{j}]",
                    f"datum '{d}' is on region '{datums[d].region}'; "
                    "single-sided acquisition needs the frame on the scanned region",
                    d,
                )
            )
    if r.characteristic == "true_position":
        kinds = [(datums[d].primitive, datums[d].edge) for d in r.datums if d in datums]
        if kinds != [("plane", None), ("edge", "v_min"), ("edge", "u_min")]:
            errors.append(
                SpecError(
                    f"{p}.datums",
                    "true position needs a frame plane | edge v_min | edge u_min",
                    r.id,
                )
            )


def _check_presentation(spec: Specification, errors: list[SpecError]) -> None:
    pres = spec.presentation
    regions = {g.id for g in spec.regions}
    slots = set(pres.slots)
    for j, s in enumerate(pres.scan_slots):
        if s not in slots:
            errors.append(SpecError(f"presentation.scan_slots[{j}]", f"unknown slot '{s}'", s))
    seen: dict[tuple[tuple[str, str], ...], str] = {}
    for i, cfg in enumerate(pres.configurations):
        p = f"presentation.configurations[{i}]"
        if set(cfg.assignment) != slots:
            errors.append(
                SpecError(
                    f"{p}.assignment", f"must assign exactly the slots {sorted(slots)}", cfg.id
                )
            )
        for slot, reg in cfg.assignment.items():
            if reg not in regions:
                errors.append(SpecError(f"{p}.assignment.{slot}", f"unknown region '{reg}'", reg))
        if len(set(cfg.assignment.values())) != len(cfg.assignment):
            errors.append(SpecError(f"{p}.assignment", "a region is assigned twice", cfg.id))
        key = tuple(sorted(cfg.assignment.items()))
        if key in seen:
            errors.append(
                SpecError(
                    f"{p}.assignment", f"same assignment as configuration '{seen[key]}'", cfg.id
                )
            )
        seen[key] = cfg.id
    configs = {c.id for c in pres.configurations}
    for i, group in enumerate(pres.equivalent):
        for j, c in enumerate(group):
            if c not in configs:
                errors.append(
                    SpecError(
                        f"presentation.equivalent[{i}][{j}]", f"unknown configuration '{c}'", c
                    )
                )
    for i, sk in enumerate(pres.skills):
        if set(sk.moves) != set(sk.moves.values()) or not set(sk.moves) <= slots:
            errors.append(
                SpecError(f"presentation.skills[{i}].moves", "must permute known slots", sk.id)
            )
    for i, look in enumerate(pres.looks):
        for j, s in enumerate(look.target_slots):
            if s not in slots:
                errors.append(
                    SpecError(
                        f"presentation.looks[{i}].target_slots[{j}]", f"unknown slot '{s}'", s
                    )
                )
    scannable = {cfg.assignment.get(s) for cfg in pres.configurations for s in pres.scan_slots}
    for i, r in enumerate(spec.requirements):
        if r.region in regions and r.region not in scannable:
            errors.append(
                SpecError(
                    f"requirements[{i}].region",
                    f"requirement '{r.id}' is on region '{r.region}', "
                "which no configuration can scan",
                    r.id,
                )
            )


def check_references(spec: Specification) -> list[SpecError]:
    """Every cross-reference problem of a structurally valid specification (empty when sound)."""
    errors: list[SpecError] = []
    for path, items in (
        ("concepts", spec.concepts),
        ("regions", spec.regions),
        ("features", spec.features),
        ("datums", spec.datums),
        ("requirements", spec.requirements),
        ("presentation.configurations", spec.presentation.configurations),
        ("presentation.skills", spec.presentation.skills),
        ("presentation.looks", spec.presentation.looks),
    ):
        errors += _duplicates(path, [x.id for x in items])
    concept_ids = {c.id for c in spec.concepts}
    req_ids = {r.id for r in spec.requirements}
    for i, c in enumerate(spec.concepts):
        for j, r in enumerate(c.requirements):
            if r not in req_ids:
                errors.append(
                    SpecError(f"concepts[{i}].requirements[{j}]", f"unknown requirement '{r}'", r)
                )
        for j, inc in enumerate(c.includes):
            if inc not in concept_ids:
                errors.append(
                    SpecError(f"concepts[{i}].includes[{j}]", f"unknown concept '{inc}'", inc)
                )
    errors += _concept_cycles(spec)
    regions = {g.id: g for g in spec.regions}
    for i, f in enumerate(spec.features):
        reg = regions.get(f.region)
        if reg is None:
            errors.append(
                SpecError(f"features[{i}].region", f"unknown region '{f.region}'", f.region)
            )
            continue
        rad = f.diameter_mm / 2
        if not (
            rad <= f.center_u_mm <= reg.size_u_mm - rad
            and rad <= f.center_v_mm <= reg.size_v_mm - rad
        ):
            errors.append(
                SpecError(
                    f"features[{i}]",
                    f"feature '{f.id}' does not fit inside region '{reg.id}'",
                    f.id,
                )
            )
    for i, d in enumerate(spec.datums):
        if d.region not in regions:
            errors.append(
                SpecError(f"datums[{i}].region", f"unknown region '{d.region}'", d.region)
            )
        if (d.primitive == "edge") != (d.edge is not None):
            errors.append(
                SpecError(f"datums[{i}].edge", "an edge datum (only) names its edge", d.id)
            )
    for i in range(len(spec.requirements)):
        _check_requirement(spec, i, errors)
    _check_presentation(spec, errors)
    return errors
