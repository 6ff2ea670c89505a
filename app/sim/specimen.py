"""Specimens: the as-built reference values of a physical part, and the faces the sim renders."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from app.domain.spec import Feature, SpecIndex
from app.sim.profiler import (
    CounterboreAsBuilt,
    DentAsBuilt,
    FaceAsBuilt,
    GrooveAsBuilt,
    HoleAsBuilt,
    StepAsBuilt,
)


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class FeatureDeviation(_Frozen):
    """As-built values of one feature; omitted values are as nominal (same fields as in S)."""

    center_u_mm: float | None = None
    center_v_mm: float | None = None
    diameter_mm: float | None = Field(default=None, gt=0)
    depth_mm: float | None = Field(default=None, gt=0)
    outer_diameter_mm: float | None = Field(default=None, gt=0)
    seat_depth_mm: float | None = Field(default=None, gt=0)
    inner_offset_u_mm: float = 0.0        # counterbore: inner bore axis off the seat's
    inner_offset_v_mm: float = 0.0
    length_mm: float | None = Field(default=None, gt=0)
    width_mm: float | None = Field(default=None, gt=0)
    angle_deg: float | None = None
    floor_tilt_mm: float = 0.0            # groove: floor height change end to end
    boundary_mm: float | None = Field(default=None, gt=0)
    height_mm: float | None = Field(default=None, gt=0)


class Dent(_Frozen):
    """A recessed surface defect."""

    center_u_mm: float
    center_v_mm: float
    radius_mm: float = Field(gt=0, le=20)
    depth_mm: float = Field(gt=0, le=5)


class RegionAsBuilt(_Frozen):
    """As-built form of one region."""

    flatness_bow_mm: float = Field(default=0.0, ge=0, le=1)
    features: dict[str, FeatureDeviation] = Field(default_factory=dict)
    dents: tuple[Dent, ...] = ()


class Specimen(_Frozen):
    """A specimen document (`frame-specimen/1`)."""

    schema_: str = Field(alias="schema", pattern=r"^frame-specimen/1$")
    id: str = Field(min_length=1, max_length=64)
    specification: str
    regions: dict[str, RegionAsBuilt] = Field(default_factory=dict)

    model_config = ConfigDict(frozen=True, extra="forbid", populate_by_name=True)


class SpecimenInvalid(ValueError):
    """A specimen document does not fit its specification."""


def parse_specimen(document: Mapping[str, Any], index: SpecIndex) -> Specimen:
    """Validate a specimen against the specification whose part it is."""
    try:
        sp = Specimen.model_validate(dict(document))
    except ValidationError as exc:
        raise SpecimenInvalid(str(exc)) from None
    for region, built in sp.regions.items():
        if region not in index.regions:
            raise SpecimenInvalid(f"regions.{region}: unknown region")
        for fid in built.features:
            feat = index.features.get(fid)
            if feat is None or feat.region != region:
                raise SpecimenInvalid(f"regions.{region}.features.{fid}: no such feature on "
                                      f"{region}")
    return sp


def _pick(built: float | None, nominal: float | None) -> float:
    value = nominal if built is None else built
    assert value is not None
    return value


AsBuiltFeature = HoleAsBuilt | CounterboreAsBuilt | GrooveAsBuilt | StepAsBuilt


def _as_built(f: Feature, d: FeatureDeviation) -> AsBuiltFeature:
    if f.type == "step":
        return StepAsBuilt(f.id, f.axis or "u", _pick(d.boundary_mm, f.boundary_mm),
                           _pick(d.height_mm, f.height_mm))
    cu, cv = _pick(d.center_u_mm, f.center_u_mm), _pick(d.center_v_mm, f.center_v_mm)
    if f.type == "hole":
        return HoleAsBuilt(f.id, cu, cv, _pick(d.diameter_mm, f.diameter_mm),
                           f.depth_mm if d.depth_mm is None else d.depth_mm)
    if f.type == "counterbore":
        return CounterboreAsBuilt(
            f.id, cu, cv, _pick(d.outer_diameter_mm, f.outer_diameter_mm),
            _pick(d.seat_depth_mm, f.seat_depth_mm), _pick(d.diameter_mm, f.diameter_mm),
            f.depth_mm if d.depth_mm is None else d.depth_mm,
            inner_offset_u_mm=d.inner_offset_u_mm, inner_offset_v_mm=d.inner_offset_v_mm)
    return GrooveAsBuilt(f.id, cu, cv, _pick(d.length_mm, f.length_mm),
                         _pick(d.width_mm, f.width_mm), _pick(d.depth_mm, f.depth_mm),
                         _pick(d.angle_deg, f.angle_deg), floor_tilt_mm=d.floor_tilt_mm)


def face_as_built(index: SpecIndex, specimen: Specimen, region_id: str) -> FaceAsBuilt:
    """The as-built face of a region: nominal geometry from S overridden by the specimen."""
    reg = index.regions[region_id]
    built = specimen.regions.get(region_id, RegionAsBuilt())
    parts = [_as_built(f, built.features.get(f.id, FeatureDeviation()))
             for f in index.spec.features if f.region == region_id]
    return FaceAsBuilt(
        region_id=region_id, size_u_mm=reg.size_u_mm, size_v_mm=reg.size_v_mm, shape=reg.shape,
        holes=tuple(p for p in parts if isinstance(p, HoleAsBuilt)),
        flatness_bow_mm=built.flatness_bow_mm, part_height_mm=reg.height_mm,
        counterbores=tuple(p for p in parts if isinstance(p, CounterboreAsBuilt)),
        grooves=tuple(p for p in parts if isinstance(p, GrooveAsBuilt)),
        steps=tuple(p for p in parts if isinstance(p, StepAsBuilt)),
        dents=tuple(DentAsBuilt(d.center_u_mm, d.center_v_mm, d.radius_mm, d.depth_mm)
                    for d in built.dents))


def _centre(part: AsBuiltFeature) -> tuple[float, float]:
    return (getattr(part, "center_u_mm", 0.0), getattr(part, "center_v_mm", 0.0))


def reference_values(index: SpecIndex, specimen: Specimen) -> dict[str, float]:
    """m_ref: the as-built value of every characteristic a reference instrument would report.

    Dimensions come straight from the specimen; true position is twice the as-built centre
    offset from basic; coaxiality twice the inner bore's offset; parallelism the groove floor's
    end-to-end fall; flatness the bow; defect depth the deepest dent (0 without dents);
    relations are formed from their constituents' reference values and centres.
    """
    out: dict[str, float] = {}
    parts: dict[str, AsBuiltFeature] = {}
    for region in index.regions:
        face = face_as_built(index, specimen, region)
        found: list[AsBuiltFeature] = [*face.holes, *face.counterbores, *face.grooves,
                                       *face.steps]
        parts.update((p.feature_id, p) for p in found)
    for r in index.spec.requirements:
        if r.relates:
            continue
        if r.feature is None:
            assert r.region is not None
            built = specimen.regions.get(r.region, RegionAsBuilt())
            out[r.id] = (built.flatness_bow_mm if r.characteristic == "flatness"
                         else max((d.depth_mm for d in built.dents), default=0.0))
            continue
        p, f = parts[r.feature], index.features[r.feature]
        c = r.characteristic
        if c == "true_position":
            du, dv = _centre(p)[0] - (f.center_u_mm or 0.0), _centre(p)[1] - (f.center_v_mm or 0.0)
            out[r.id] = 2.0 * math.hypot(du, dv)
        elif c == "coaxiality":
            assert isinstance(p, CounterboreAsBuilt)
            out[r.id] = 2.0 * math.hypot(p.inner_offset_u_mm, p.inner_offset_v_mm)
        else:
            attr = {"diameter": "diameter_mm", "depth": "depth_mm",
                    "outer_diameter": "outer_diameter_mm", "inner_diameter": "inner_diameter_mm",
                    "seat_depth": "seat_depth_mm", "inner_depth": "inner_depth_mm",
                    "groove_length": "length_mm", "groove_width": "width_mm",
                    "groove_depth": "depth_mm", "parallelism": "floor_tilt_mm",
                    "step_height": "height_mm"}[c]
            out[r.id] = abs(float(getattr(p, attr)))
    for r in index.spec.requirements:
        if not r.relates:
            continue
        a, b = r.relates
        if r.characteristic == "consistency":
            out[r.id] = abs(out[a] - out[b])
        else:
            pa = parts[index.requirements[a].feature or ""]
            pb = parts[index.requirements[b].feature or ""]
            out[r.id] = math.dist(_centre(pa), _centre(pb))
    return out
