"""Cross-reference validation of a specification, with errors that name path and identifier."""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from typing import Any

from pydantic import ValidationError

from app.domain.spec.checks import check_feature, check_requirement
from app.domain.spec.model import Specification
from app.domain.spec.validate_types import SpecError, SpecificationInvalid

__all__ = ["SpecError", "SpecificationInvalid", "canonical_json", "check_references",
           "parse_specification", "revision"]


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
    state: dict[str, int] = {}      # 1: on the current path, 2: done
    errors: list[SpecError] = []
    for c in spec.concepts:         # depth first with an explicit stack: graphs may be deep
        if c.id in state:
            continue
        state[c.id], trail = 1, [c.id]
        stack = [iter(graph[c.id])]
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                state[trail.pop()] = 2
                stack.pop()
            elif nxt not in graph:
                continue
            elif state.get(nxt) == 1:
                cycle = " -> ".join([*trail[trail.index(nxt) :], nxt])
                errors.append(
                    SpecError(f"concepts[{index[trail[-1]]}].includes", f"expansion cycle {cycle}",
                              nxt)
                )
            elif nxt not in state:
                state[nxt] = 1
                trail.append(nxt)
                stack.append(iter(graph[nxt]))
    return errors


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
    for i, g in enumerate(spec.regions):
        if g.shape == "circle" and g.size_u_mm != g.size_v_mm:
            errors.append(SpecError(f"regions[{i}].size_v_mm", "a circular region's size_u_mm "
                                    "and size_v_mm are both its diameter", g.id))
    for i in range(len(spec.features)):
        check_feature(spec, i, errors)
    for i, d in enumerate(spec.datums):
        if d.region not in regions:
            errors.append(
                SpecError(f"datums[{i}].region", f"unknown region '{d.region}'", d.region)
            )
        if (d.primitive == "edge") != (d.edge is not None):
            errors.append(
                SpecError(f"datums[{i}].edge", "an edge datum (only) names its edge", d.id)
            )
        if (d.primitive == "feature") != (d.feature is not None):
            errors.append(SpecError(f"datums[{i}].feature",
                                    "a feature datum (only) names its feature", d.id))
        host = regions.get(d.region)
        if host is not None:
            circle = host.shape == "circle"
            if circle and d.primitive == "edge":
                errors.append(SpecError(f"datums[{i}].primitive", f"circular region "
                                        f"'{host.id}' has no straight edges; use axis", d.id))
            if not circle and d.primitive in ("axis", "feature"):
                errors.append(SpecError(f"datums[{i}].primitive", f"{d.primitive} datums frame "
                                        f"circular regions; '{host.id}' is a rectangle", d.id))
        if d.feature is not None:
            feat = next((f for f in spec.features if f.id == d.feature), None)
            if feat is None or feat.region != d.region or feat.type not in ("hole",
                                                                             "counterbore"):
                errors.append(SpecError(f"datums[{i}].feature", f"'{d.feature}' is not a hole "
                                        f"or counterbore on region '{d.region}'", d.feature))
            elif feat.center_u_mm is not None and host is not None and math.hypot(
                    feat.center_u_mm - host.size_u_mm / 2,
                    (feat.center_v_mm or 0.0) - host.size_v_mm / 2) < 1.0:
                errors.append(SpecError(f"datums[{i}].feature", f"clocking feature "
                                        f"'{d.feature}' sits on the axis and fixes no angle",
                                        d.feature))
    clocking: dict[str, str] = {}
    for i, d in enumerate(spec.datums):
        if d.primitive != "feature" or d.feature is None:
            continue
        # The metrology builds one frame per region: one feature can fix its clocking.
        first = clocking.setdefault(d.region, d.feature)
        if first != d.feature:
            errors.append(SpecError(f"datums[{i}].feature", f"region '{d.region}' is already "
                                    f"clocked by feature '{first}'", d.id))
    for i in range(len(spec.requirements)):
        check_requirement(spec, i, errors)
    _check_presentation(spec, errors)
    return errors
