"""Specimens: the as-built reference values of a physical part, and the faces the sim renders."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from app.domain.spec import SpecIndex
from app.sim.profiler import FaceAsBuilt, HoleAsBuilt


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class HoleDeviation(_Frozen):
    """As-built values of one hole; omitted values are as nominal."""

    center_u_mm: float | None = None
    center_v_mm: float | None = None
    diameter_mm: float | None = Field(default=None, gt=0)
    depth_mm: float | None = Field(default=None, gt=0)


class RegionAsBuilt(_Frozen):
    """As-built form of one region."""

    flatness_bow_mm: float = Field(default=0.0, ge=0, le=1)
    holes: dict[str, HoleDeviation] = Field(default_factory=dict)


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
        for hole in built.holes:
            feat = index.features.get(hole)
            if feat is None or feat.region != region:
                raise SpecimenInvalid(f"regions.{region}.holes.{hole}: no such hole on {region}")
    return sp


def face_as_built(index: SpecIndex, specimen: Specimen, region_id: str) -> FaceAsBuilt:
    """The as-built face of a region: nominal geometry from S overridden by the specimen."""
    reg = index.regions[region_id]
    built = specimen.regions.get(region_id, RegionAsBuilt())
    holes = []
    for f in index.spec.features:
        if f.region != region_id:
            continue
        d = built.holes.get(f.id, HoleDeviation())
        holes.append(HoleAsBuilt(
            feature_id=f.id,
            center_u_mm=f.center_u_mm if d.center_u_mm is None else d.center_u_mm,
            center_v_mm=f.center_v_mm if d.center_v_mm is None else d.center_v_mm,
            diameter_mm=f.diameter_mm if d.diameter_mm is None else d.diameter_mm,
            depth_mm=f.depth_mm if d.depth_mm is None else d.depth_mm,
        ))
    return FaceAsBuilt(region_id=region_id, size_u_mm=reg.size_u_mm, size_v_mm=reg.size_v_mm,
                       holes=tuple(holes), flatness_bow_mm=built.flatness_bow_mm,
                       part_height_mm=reg.height_mm)


def reference_values(index: SpecIndex, specimen: Specimen) -> dict[str, float]:
    """m_ref: the as-built value of every characteristic a reference instrument would report.

    Diameter and depth come straight from the specimen; true position is twice the as-built
    centre offset from basic; flatness is the as-built bow.
    """
    out: dict[str, float] = {}
    for r in index.spec.requirements:
        face = face_as_built(index, specimen, r.region)
        hole = next((h for h in face.holes if h.feature_id == r.feature), None)
        if r.characteristic == "diameter" and hole:
            out[r.id] = hole.diameter_mm
        elif r.characteristic == "depth" and hole and hole.depth_mm is not None:
            out[r.id] = hole.depth_mm
        elif r.characteristic == "true_position" and hole and r.feature:
            f = index.features[r.feature]
            du, dv = hole.center_u_mm - f.center_u_mm, hole.center_v_mm - f.center_v_mm
            out[r.id] = 2.0 * (du * du + dv * dv) ** 0.5
        elif r.characteristic == "flatness":
            out[r.id] = face.flatness_bow_mm
    return out
