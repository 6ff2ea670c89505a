"""From specification identifiers to the measurement expert's inputs, and back to evidence."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, replace
from typing import Any

from app.domain.acquisition import (
    AcquisitionFix,
    AcquisitionPlan,
    ZWindow,
    needs_two_directions,
    plan_scan,
)
from app.domain.metrology.fusion import fuse_opposite
from app.domain.metrology.measure import measure_region
from app.domain.metrology.model import (
    AdmissibilityParams,
    CounterboreGeometry,
    GrooveGeometry,
    HoleGeometry,
    MeasurementTask,
    RegionGeometry,
    RegionMeasurement,
    StepGeometry,
)
from app.domain.metrology.scan import HeightMap
from app.domain.metrology.sweep import synchronize_sweep
from app.domain.spec import Feature, SpecIndex


def _f(value: float | None) -> float:
    assert value is not None, "validated specifications define every field their type needs"
    return value


def region_geometry(index: SpecIndex, region_id: str) -> RegionGeometry:
    """The nominal geometry of a region: its outline, every designed feature on it, by type.

    A circular region's clocking feature is the one its `feature` datum names (validation
    allows one per region).
    """
    reg = index.regions[region_id]
    on = [f for f in index.spec.features if f.region == region_id]
    holes = tuple(HoleGeometry(f.id, _f(f.center_u_mm), _f(f.center_v_mm), _f(f.diameter_mm),
                               f.depth_mm) for f in on if f.type == "hole")
    bores = tuple(CounterboreGeometry(
        f.id, _f(f.center_u_mm), _f(f.center_v_mm), _f(f.outer_diameter_mm),
        _f(f.seat_depth_mm), _f(f.diameter_mm), f.depth_mm) for f in on if f.type == "counterbore")
    grooves = tuple(GrooveGeometry(
        f.id, _f(f.center_u_mm), _f(f.center_v_mm), _f(f.length_mm), _f(f.width_mm),
        _f(f.depth_mm), f.angle_deg) for f in on if f.type == "groove")
    steps = tuple(StepGeometry(f.id, f.axis or "u", _f(f.boundary_mm), _f(f.height_mm))
                  for f in on if f.type == "step")
    clocking = next((d.feature for d in index.spec.datums
                     if d.region == region_id and d.primitive == "feature"), None)
    return RegionGeometry(region_id, reg.size_u_mm, reg.size_v_mm, holes,
                          counterbores=bores, grooves=grooves, steps=steps, shape=reg.shape,
                          clocking_feature=clocking if reg.shape == "circle" else None)


def tasks(index: SpecIndex, requirement_ids: Sequence[str]) -> tuple[MeasurementTask, ...]:
    """Measurement tasks for requirements, in the given order.

    The metrology names datum roles of the region frame: A = primary plane, B = the v_min
    edge (a circular region: its boundary's axis), C = the u_min edge (a circular region: the
    clocking feature); the specification's own datum identifiers map onto them.
    """
    datums = {d.id: d for d in index.spec.datums}
    out = []
    for rid in requirement_ids:
        r = index.requirements[rid]
        if r.relates:
            continue             # relations are evaluated from admitted records, not scans
        roles = tuple(_ROLE[(datums[d].primitive, datums[d].edge)] for d in r.datums) or ("A",)
        out.append(MeasurementTask(rid, r.characteristic, r.feature, roles))  # type: ignore[arg-type]
    return tuple(out)


_ROLE = {("plane", None): "A", ("edge", "v_min"): "B", ("edge", "u_min"): "C",
         ("axis", None): "B", ("feature", None): "C"}


def register(scans: Sequence[HeightMap], *, pose_sync: bool = True) -> HeightMap:
    """One registered height map from the sweeps of one acquisition.

    Each sweep is first placed at the robot's timestamped poses (when it carries them and
    `pose_sync` is on), then two opposite sweeps are fused into one map.
    """
    if not 1 <= len(scans) <= 2:
        raise ValueError(f"an acquisition has one or two sweeps, not {len(scans)}")
    maps = [synchronize_sweep(m) if pose_sync and m.pose_v_mm is not None else m for m in scans]
    if len(maps) == 1:
        return maps[0]
    forward, backward = sorted(maps, key=lambda m: -m.meta.direction)
    return fuse_opposite(forward, backward)


def measure_scan(index: SpecIndex, scans: Sequence[HeightMap], region_id: str,
                 requirement_ids: Sequence[str], *, pose_sync: bool = True,
                 scan_keys: tuple[str, ...] | None = None) -> RegionMeasurement:
    """The one measurement path for episodes, offline measurement and recertification.

    `scan_keys` (the scans' blob hashes) lets a repeated measurement of the same bytes with the
    same geometry, tasks and admissibility parameters reuse the first result; the metrology
    never sees tolerances, so a PASS-spec and a FAIL-spec revision share it.
    """
    geometry, todo, params = (region_geometry(index, region_id), tasks(index, requirement_ids),
                              admissibility(index))
    if scan_keys is None:
        return measure_region(register(scans, pose_sync=pose_sync), geometry, todo, params)
    key = (scan_keys, pose_sync, geometry, todo, params)
    hit = _MEASURED.pop(key, None)
    if hit is None:
        hit = measure_region(register(scans, pose_sync=pose_sync), geometry, todo, params)
    _MEASURED[key] = hit
    while len(_MEASURED) > _MEASURED_MAX:
        _MEASURED.pop(next(iter(_MEASURED)))
    return hit


# Least-recently-used results of measure_scan by content key: a pure function's memo.
_MEASURED: dict[tuple[Any, ...], RegionMeasurement] = {}
_MEASURED_MAX = 64


def admissibility(index: SpecIndex) -> AdmissibilityParams:
    """Admissibility parameters A, the specification's values over the service defaults."""
    a = index.spec.admissibility
    return AdmissibilityParams(
        min_valid_density=a.min_valid_density,
        max_plane_rms_mm=a.max_plane_rms_mm,
        association_radius_mm=a.association_radius_mm,
        max_circle_rms_mm=a.max_circle_rms_mm,
        min_arc_coverage=a.min_arc_coverage,
    )


_LEVEL_MARGIN_MM = 0.1


def _level_needed(feature: Feature, characteristic: str) -> float:
    """How far below the host (mm, nominal) a characteristic needs valid returns."""
    if feature.type == "hole":
        return _f(feature.depth_mm) if characteristic == "depth" else 0.0
    if feature.type == "counterbore":
        if characteristic == "inner_depth":
            return _f(feature.depth_mm)
        return 0.0 if characteristic in ("outer_diameter", "true_position") else \
            _f(feature.seat_depth_mm)
    if feature.type == "groove":
        return _f(feature.depth_mm)
    return _f(feature.height_mm)          # a step: both treads


def z_envelope(index: SpecIndex, requirement_ids: Sequence[str]) -> tuple[float, float]:
    """Allowed feature envelope [D-, D+] in region-frame w, enlarged by each tolerance (eq. 14).

    Every level a requirement must observe (host, seat, floor, lower tread) is inside, widened
    by the requirement's tolerance so that a nonconforming feature is not clipped.
    """
    lo, hi = -0.1, 0.1
    for rid in requirement_ids:
        r = index.requirements[rid]
        tol = r.tolerance_mm or r.upper_limit_mm or 0.0
        if r.feature is not None:
            level = _level_needed(index.features[r.feature], r.characteristic)
            if level > 0:
                lo = min(lo, -(level + max(tol, _LEVEL_MARGIN_MM)))
        elif r.characteristic in ("flatness", "defect_depth"):
            lo, hi = min(lo, -tol), max(hi, tol if r.characteristic == "flatness" else hi)
    return lo, hi


def initial_plan(
    index: SpecIndex, region_id: str, requirement_ids: Sequence[str]
) -> AcquisitionPlan:
    """Acquisition plan before motion: Z window (eq. 14), scan speed (eq. 15), lateral patch."""
    lo, hi = z_envelope(index, requirement_ids)
    a = index.spec.admissibility
    plan = plan_scan(region_geometry(index, region_id), lo, hi, margin_z_mm=a.z_margin_mm,
                     patch_margin_mm=a.patch_margin_mm)
    deep = any(needs_two_directions(level, width) for level, width in
               recesses(index, requirement_ids))
    return replace(plan, directions=2) if deep else plan


def recesses(index: SpecIndex, requirement_ids: Sequence[str]) -> list[tuple[float, float]]:
    """(level below host, width) of every recess a requirement must see the bottom of."""
    out = []
    for rid in requirement_ids:
        r = index.requirements[rid]
        if r.feature is None:
            continue
        f = index.features[r.feature]
        level = _level_needed(f, r.characteristic)
        if level <= 0 or f.type == "step":
            continue
        if f.type == "groove":
            width = _f(f.width_mm)
        elif f.type == "counterbore" and r.characteristic != "inner_depth":
            width = _f(f.outer_diameter_mm)
        else:
            width = _f(f.diameter_mm)
        out.append((level, width))
    return out


def plan_to_dict(plan: AcquisitionPlan) -> dict[str, Any]:
    """JSON form of a plan (stored in the Scan command and its dispatch event)."""
    d = asdict(plan)
    d["patch_u_mm"] = list(plan.patch_u_mm)
    d["patch_v_mm"] = list(plan.patch_v_mm)
    return d


def plan_from_dict(d: Mapping[str, Any]) -> AcquisitionPlan:
    """Inverse of plan_to_dict."""
    fields = dict(d)
    fields["window"] = ZWindow(**fields["window"])
    fields["patch_u_mm"] = tuple(fields["patch_u_mm"])
    fields["patch_v_mm"] = tuple(fields["patch_v_mm"])
    return AcquisitionPlan(**fields)


def fix_to_dict(fix: AcquisitionFix | None) -> dict[str, Any] | None:
    """JSON form of a targeted reacquisition fix."""
    return asdict(fix) if fix is not None else None


def finite(values: Mapping[str, Any]) -> dict[str, float | None]:
    """Details made JSON-safe: non-finite floats become None, non-numbers are dropped."""
    out: dict[str, float | None] = {}
    for k, v in values.items():
        if isinstance(v, bool) or not isinstance(v, int | float):
            continue
        out[str(k)] = float(v) if math.isfinite(v) else None
    return out
