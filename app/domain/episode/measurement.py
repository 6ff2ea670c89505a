"""From specification identifiers to the measurement expert's inputs, and back to evidence."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict
from typing import Any

from app.domain.acquisition import AcquisitionFix, AcquisitionPlan, ZWindow, plan_scan
from app.domain.metrology.model import (
    AdmissibilityParams,
    HoleGeometry,
    MeasurementTask,
    RegionGeometry,
)
from app.domain.spec import SpecIndex


def region_geometry(index: SpecIndex, region_id: str) -> RegionGeometry:
    """The nominal geometry of a region, with every designed hole on it."""
    reg = index.regions[region_id]
    holes = tuple(
        HoleGeometry(f.id, f.center_u_mm, f.center_v_mm, f.diameter_mm, f.depth_mm)
        for f in index.spec.features
        if f.region == region_id and f.type == "hole"
    )
    return RegionGeometry(region_id, reg.size_u_mm, reg.size_v_mm, holes)


def tasks(index: SpecIndex, requirement_ids: Sequence[str]) -> tuple[MeasurementTask, ...]:
    """Measurement tasks for requirements, in the given order.

    The metrology names datum roles of the region frame: A = primary plane, B = the v_min
    edge, C = the u_min edge; the specification's own datum identifiers map onto them.
    """
    datums = {d.id: d for d in index.spec.datums}
    out = []
    for rid in requirement_ids:
        r = index.requirements[rid]
        roles = tuple(_ROLE[(datums[d].primitive, datums[d].edge)] for d in r.datums) or ("A",)
        out.append(MeasurementTask(rid, r.characteristic, r.feature, roles))
    return tuple(out)


_ROLE = {("plane", None): "A", ("edge", "v_min"): "B", ("edge", "u_min"): "C"}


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


def z_envelope(index: SpecIndex, requirement_ids: Sequence[str]) -> tuple[float, float]:
    """Allowed feature envelope [D-, D+] in region-frame w, enlarged by each tolerance (eq. 14)."""
    lo, hi = -0.1, 0.1
    for rid in requirement_ids:
        r = index.requirements[rid]
        if r.characteristic == "depth" and r.nominal_mm is not None and r.tolerance_mm:
            lo = min(lo, -(r.nominal_mm + r.tolerance_mm))
        if r.characteristic == "flatness" and r.upper_limit_mm:
            lo, hi = min(lo, -r.upper_limit_mm), max(hi, r.upper_limit_mm)
    return lo, hi


def initial_plan(
    index: SpecIndex, region_id: str, requirement_ids: Sequence[str]
) -> AcquisitionPlan:
    """Acquisition plan before motion: Z window (eq. 14), scan speed (eq. 15), lateral patch."""
    lo, hi = z_envelope(index, requirement_ids)
    a = index.spec.admissibility
    return plan_scan(
        region_geometry(index, region_id),
        lo,
        hi,
        margin_z_mm=a.z_margin_mm,
        patch_margin_mm=a.patch_margin_mm,
    )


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
