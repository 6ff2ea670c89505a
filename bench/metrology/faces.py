"""Benchmark faces: every inspectable face of the benchmark objects, in rotated presentations."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, is_dataclass, replace
from typing import Any

import yaml

from app.domain.acquisition import needs_two_directions
from app.domain.episode.measurement import recesses, region_geometry, tasks
from app.domain.metrology.model import MeasurementTask, RegionGeometry
from app.domain.spec import SpecIndex, parse_specification
from app.harness import SPECS
from app.sim.profiler import FaceAsBuilt
from app.sim.specimen import face_as_built, parse_specimen, reference_values

OBJECTS = (("cube-l1", "cube-l1.specimen-conforming.yaml"),
           ("validation-cube", "validation-cube.specimen.yaml"))

FAMILY = {
    "diameter": "opening diameter", "outer_diameter": "opening diameter",
    "inner_diameter": "opening diameter",
    "depth": "depth / surface offset", "seat_depth": "depth / surface offset",
    "inner_depth": "depth / surface offset", "groove_depth": "depth / surface offset",
    "step_height": "depth / surface offset",
    "groove_length": "groove footprint", "groove_width": "groove footprint",
    "true_position": "location / coaxiality", "coaxiality": "location / coaxiality",
    "spacing": "location / coaxiality",
    "flatness": "form / orientation", "parallelism": "form / orientation",
    "defect_depth": "form / orientation", "consistency": "form / orientation",
}


@dataclass(frozen=True)
class BenchFace:
    """One face in one in-plane presentation: nominal geometry, as-built truth, tasks, m_ref."""

    object_id: str
    region_id: str
    orientation_deg: int
    nominal: RegionGeometry
    built: FaceAsBuilt
    tasks: tuple[MeasurementTask, ...]
    reference: dict[str, float]
    characteristic: dict[str, str]
    relations: dict[str, tuple[str, str, str]]      # id -> (characteristic, a, b)
    index: SpecIndex
    deep: frozenset[str]        # requirements on a recess one sweep direction half shadows


def _rotate_xy(u: float, v: float, k: int, c: tuple[float, float]) -> tuple[float, float]:
    du, dv = u - c[0], v - c[1]
    for _ in range(k % 4):
        du, dv = -dv, du
    return c[0] + du, c[1] + dv


def rotate(obj: Any, k: int, centre: tuple[float, float]) -> Any:
    """A feature (nominal or as-built) turned by k * 90° about the face centre."""
    if isinstance(obj, tuple):
        return tuple(rotate(o, k, centre) for o in obj)
    if not is_dataclass(obj) or k % 4 == 0:
        return obj
    names = {f.name for f in fields(obj)}
    change: dict[str, Any] = {}
    if {"center_u_mm", "center_v_mm"} <= names:
        change["center_u_mm"], change["center_v_mm"] = _rotate_xy(
            obj.center_u_mm, obj.center_v_mm, k, centre)
    if {"inner_offset_u_mm", "inner_offset_v_mm"} <= names:
        ou, ov = _rotate_xy(obj.inner_offset_u_mm, obj.inner_offset_v_mm, k, (0.0, 0.0))
        change["inner_offset_u_mm"], change["inner_offset_v_mm"] = ou, ov
    if "angle_deg" in names:
        change["angle_deg"] = ((obj.angle_deg + 90.0 * k + 180.0) % 360.0) - 180.0
    if "axis" in names:
        if k % 4 != 1:
            raise ValueError("a step is representable turned by 0° or 90° only")
        change["axis"] = "v" if obj.axis == "u" else "u"
    for name in ("holes", "counterbores", "grooves", "steps", "dents"):
        if name in names:
            change[name] = rotate(getattr(obj, name), k, centre)
    return replace(obj, **change)


def orientations(nominal: RegionGeometry) -> tuple[tuple[int, int], ...]:
    """(quarter turns, sweep direction) of the three presentations of a face.

    Faces with a step cannot be turned by 180°; their third presentation is the 0° one swept
    the other way (it moves the occlusion shadow and the jitter's sign, as a turn would).
    """
    if nominal.steps:
        return ((0, 1), (1, 1), (0, -1))
    return ((0, 1), (1, 1), (2, 1))


def load_faces() -> list[tuple[BenchFace, int, int]]:
    """Every face with requirements, in each of its three presentations."""
    out = []
    for spec_name, specimen_file in OBJECTS:
        index = SpecIndex(parse_specification(yaml.safe_load((SPECS / f"{spec_name}.yaml")
                                                             .read_text())))
        specimen = parse_specimen(yaml.safe_load((SPECS / specimen_file).read_text()), index)
        ref = reference_values(index, specimen)
        for region in index.regions:
            reqs = [r for r in index.spec.requirements if r.region == region]
            if not reqs:
                continue
            rel = {r.id: (r.characteristic, *r.relates) for r in index.spec.requirements
                   if r.relates and index.requirements[r.relates[0]].region == region}
            nominal = region_geometry(index, region)
            built = face_as_built(index, specimen, region)
            centre = (nominal.size_u_mm / 2, nominal.size_v_mm / 2)
            for k, direction in orientations(nominal):
                face = BenchFace(
                    spec_name, region, 90 * k, rotate(nominal, k, centre),
                    rotate(built, k, centre), tasks(index, [r.id for r in reqs]),
                    {r: ref[r] for r in [*(q.id for q in reqs), *rel]},
                    {r.id: r.characteristic for r in index.spec.requirements}, rel, index,
                    frozenset(r.id for r in reqs if recesses(index, [r.id]) and any(
                        needs_two_directions(lv, w) for lv, w in recesses(index, [r.id]))))
                out.append((face, k, direction))
    return out


def relation_value(kind: str, a: Any, b: Any) -> float | None:
    """Consistency or spacing from two admitted measurements."""
    if kind == "consistency":
        return abs(a.value_mm - b.value_mm)
    ca = (a.details.get("center_u_mm"), a.details.get("center_v_mm"))
    cb = (b.details.get("center_u_mm"), b.details.get("center_v_mm"))
    if None in ca or None in cb:
        return None
    return math.dist(ca, cb)
