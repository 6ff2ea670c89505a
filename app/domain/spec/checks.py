"""Per-item checks of features and requirements: what each type and characteristic needs."""

from __future__ import annotations

import math
from dataclasses import dataclass

from app.domain.spec.model import (
    FEATURE_CHARACTERISTICS,
    REGION_CHARACTERISTICS,
    RELATION_CHARACTERISTICS,
    UPPER_LIMIT_CHARACTERISTICS,
    Datum,
    Feature,
    Region,
    Requirement,
    Specification,
)
from app.domain.spec.validate_types import SpecError

_NEEDS: dict[str, tuple[str, ...]] = {
    "hole": ("center_u_mm", "center_v_mm", "diameter_mm"),
    "counterbore": ("center_u_mm", "center_v_mm", "diameter_mm", "outer_diameter_mm",
                    "seat_depth_mm"),
    "groove": ("center_u_mm", "center_v_mm", "length_mm", "width_mm", "depth_mm"),
    "step": ("axis", "boundary_mm", "height_mm"),
}
_LOCATED = frozenset({"true_position", "coaxiality"})
_EDGE_FRAME = [("plane", None), ("edge", "v_min"), ("edge", "u_min")]
_AXIS_FRAME = [("plane", None), ("axis", None), ("feature", None)]


def half_extents(f: Feature) -> tuple[float, float]:
    """Half extents (mm) along u and v of a feature's outline around its centre."""
    if f.type == "groove":
        a = math.radians(f.angle_deg)
        hl, hw = (f.length_mm or 0.0) / 2, (f.width_mm or 0.0) / 2
        return (hl * abs(math.cos(a)) + hw * abs(math.sin(a)),
                hl * abs(math.sin(a)) + hw * abs(math.cos(a)))
    r = (f.outer_diameter_mm if f.type == "counterbore" else f.diameter_mm) or 0.0
    return r / 2, r / 2


def reach_from(f: Feature, u_mm: float, v_mm: float) -> float:
    """Largest distance (mm) from the point ``(u, v)`` to a hole, counterbore or groove outline."""
    assert f.center_u_mm is not None and f.center_v_mm is not None
    du, dv = f.center_u_mm - u_mm, f.center_v_mm - v_mm
    if f.type != "groove":
        return math.hypot(du, dv) + half_extents(f)[0]
    a = math.radians(f.angle_deg)
    hl, hw = (f.length_mm or 0.0) / 2, (f.width_mm or 0.0) / 2
    return max(math.hypot(du + sl * hl * math.cos(a) - sw * hw * math.sin(a),
                          dv + sl * hl * math.sin(a) + sw * hw * math.cos(a))
               for sl in (-1.0, 1.0) for sw in (-1.0, 1.0))


@dataclass(frozen=True)
class _Lookups:
    regions: dict[str, Region]
    features: dict[str, Feature]
    datums: dict[str, Datum]
    requirements: dict[str, Requirement]


_LAST: list[tuple[Specification, _Lookups]] = []


def _lookups(spec: Specification) -> _Lookups:
    """The specification's id lookups, built once per specification: the checks below run
    once per item, and rebuilding them each time made validation quadratic (10,000 relations
    took a minute)."""
    last = _LAST[0] if _LAST else None
    if last is not None and last[0] is spec:
        return last[1]
    built = _Lookups({g.id: g for g in spec.regions}, {f.id: f for f in spec.features},
                     {d.id: d for d in spec.datums}, {q.id: q for q in spec.requirements})
    _LAST[:] = [(spec, built)]
    return built


def check_feature(spec: Specification, i: int, errors: list[SpecError]) -> None:
    """Fields a feature type needs, nesting of counterbores, and fit inside its region."""
    f = spec.features[i]
    p = f"features[{i}]"
    missing = [name for name in _NEEDS[f.type] if getattr(f, name) is None]
    for name in missing:
        errors.append(SpecError(f"{p}.{name}", f"a {f.type} needs {name}", f.id))
    if missing:
        return
    reg = _lookups(spec).regions.get(f.region)
    if reg is None:
        errors.append(SpecError(f"{p}.region", f"unknown region '{f.region}'", f.region))
        return
    if f.type == "counterbore":
        assert f.outer_diameter_mm and f.diameter_mm and f.seat_depth_mm
        if f.diameter_mm >= f.outer_diameter_mm:
            errors.append(SpecError(f"{p}.diameter_mm", "the inner bore must be narrower "
                                    "than the seat (outer_diameter_mm)", f.id))
        if f.depth_mm is not None and f.depth_mm <= f.seat_depth_mm:
            errors.append(SpecError(f"{p}.depth_mm", "the inner bore must reach below the seat",
                                    f.id))
    if f.type == "step":
        assert f.boundary_mm is not None
        size = reg.size_u_mm if f.axis == "u" else reg.size_v_mm
        if not 0 < f.boundary_mm < size:
            errors.append(SpecError(f"{p}.boundary_mm", f"the step boundary must lie inside "
                                    f"region '{reg.id}'", f.id))
        return
    hu, hv = half_extents(f)
    assert f.center_u_mm is not None and f.center_v_mm is not None
    if reg.shape == "circle":
        # A groove's corners reach further from the axis than its bounding box's half extents.
        radius = 0.5 * min(reg.size_u_mm, reg.size_v_mm)
        if reach_from(f, 0.5 * reg.size_u_mm, 0.5 * reg.size_v_mm) > radius:
            errors.append(SpecError(p, f"feature '{f.id}' does not fit inside circular region "
                                    f"'{reg.id}'", f.id))
    elif not (hu <= f.center_u_mm <= reg.size_u_mm - hu
              and hv <= f.center_v_mm <= reg.size_v_mm - hv):
        errors.append(SpecError(p, f"feature '{f.id}' does not fit inside region '{reg.id}'",
                                f.id))


def _limits(p: str, rid: str, characteristic: str, nominal: float | None, tol: float | None,
            upper: float | None, errors: list[SpecError]) -> None:
    if characteristic in UPPER_LIMIT_CHARACTERISTICS:
        if upper is None or nominal is not None or tol is not None:
            errors.append(SpecError(p, f"{characteristic} needs upper_limit_mm only (eq. 21)",
                                    rid))
    elif nominal is None or tol is None or upper is not None:
        errors.append(SpecError(
            p, f"{characteristic} needs nominal_mm and tolerance_mm (bilateral, eq. 20)", rid))


def _check_relation(spec: Specification, i: int, errors: list[SpecError]) -> None:
    r = spec.requirements[i]
    p = f"requirements[{i}]"
    by_id = _lookups(spec).requirements
    if len(r.relates) != 2 or r.region is not None or r.feature is not None:
        errors.append(SpecError(f"{p}.relates", f"{r.characteristic} relates exactly two "
                                "requirements and names no region or feature", r.id))
        return
    parts = []
    for j, q in enumerate(r.relates):
        other = by_id.get(q)
        if other is None:
            errors.append(SpecError(f"{p}.relates[{j}]", f"unknown requirement '{q}'", q))
        elif other.characteristic in RELATION_CHARACTERISTICS:
            errors.append(SpecError(f"{p}.relates[{j}]", "a relation relates measured "
                                    "requirements, not other relations", q))
        else:
            parts.append(other)
    if len(parts) != 2:
        return
    a, b = parts
    if r.characteristic == "consistency" and a.characteristic != b.characteristic:
        errors.append(SpecError(f"{p}.relates", "consistency compares like characteristics "
                                f"({a.characteristic} vs {b.characteristic})", r.id))
    if r.characteristic == "spacing" and (a.region != b.region or not a.feature
                                          or not b.feature):
        errors.append(SpecError(f"{p}.relates", "spacing relates two located features on one "
                                "region (their centres share a datum frame)", r.id))


def check_requirement(spec: Specification, i: int, errors: list[SpecError]) -> None:
    """A requirement's region, feature, limits and datum frame fit its characteristic."""
    r = spec.requirements[i]
    p = f"requirements[{i}]"
    _limits(p, r.id, r.characteristic, r.nominal_mm, r.tolerance_mm, r.upper_limit_mm, errors)
    look = _lookups(spec)
    regions, features, datums = look.regions, look.features, look.datums
    if r.characteristic in RELATION_CHARACTERISTICS:
        _check_relation(spec, i, errors)
        for j, d in enumerate(r.datums):
            if d not in datums:
                errors.append(SpecError(f"{p}.datums[{j}]", f"unknown datum '{d}'", d))
        return
    if r.relates:
        errors.append(SpecError(f"{p}.relates", "only relations relate requirements", r.id))
    if r.region is None or r.region not in regions:
        errors.append(SpecError(f"{p}.region", f"unknown region '{r.region}'", r.region))
    if r.characteristic in REGION_CHARACTERISTICS:
        if r.feature is not None:
            errors.append(SpecError(f"{p}.feature",
                                    f"{r.characteristic} applies to a region, not a feature",
                                    r.id))
    elif r.feature is None:
        errors.append(SpecError(f"{p}.feature", f"{r.characteristic} needs a feature", r.id))
    elif r.feature not in features:
        errors.append(SpecError(f"{p}.feature", f"unknown feature '{r.feature}'", r.feature))
    else:
        feat = features[r.feature]
        if feat.region != r.region:
            errors.append(SpecError(f"{p}.feature", f"feature '{feat.id}' lies on region "
                                    f"'{feat.region}', not on '{r.region}'", feat.id))
        if r.characteristic not in FEATURE_CHARACTERISTICS[feat.type]:
            errors.append(SpecError(f"{p}.characteristic", f"{r.characteristic} does not apply "
                                    f"to {feat.type} '{feat.id}'", feat.id))
        if r.characteristic in ("depth", "inner_depth") and feat.depth_mm is None:
            errors.append(SpecError(f"{p}.characteristic", f"{r.characteristic} of through "
                                    f"{feat.type} '{feat.id}' is undefined", feat.id))
    for j, d in enumerate(r.datums):
        if d not in datums:
            errors.append(SpecError(f"{p}.datums[{j}]", f"unknown datum '{d}'", d))
        elif datums[d].region != r.region:
            errors.append(SpecError(
                f"{p}.datums[{j}]", f"datum '{d}' is on region '{datums[d].region}'; "
                "single-sided acquisition needs the frame on the scanned region", d))
    if r.characteristic in _LOCATED:
        kinds = [(datums[d].primitive, datums[d].edge) for d in r.datums if d in datums]
        circle = r.region in regions and regions[r.region].shape == "circle"
        frame, text = ((_AXIS_FRAME, "plane | axis | feature") if circle
                       else (_EDGE_FRAME, "plane | edge v_min | edge u_min"))
        if kinds != frame:
            errors.append(SpecError(f"{p}.datums", f"{r.characteristic} on a "
                                    f"{'circular' if circle else 'rectangular'} region needs a "
                                    f"frame {text}", r.id))
