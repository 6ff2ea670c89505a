"""The measurement expert on one registered scan: ``measure_region``.

Pipeline (paper §Measurement Expert): evidence window → nominal host footprint → scan gates
(density, clipping) → host plane by RANSAC on the footprint and refit (tilt removal) → height
populations → DRF (eq. 16) → candidates typed from their footprints, circle fits (eq. 18) →
association by basic location and type (eq. 17) → operators (eqs. 18–19, counterbore, groove,
step, true position, coaxiality, flatness, parallelism, defect depth) → admissibility ``b_r``
(eq. 21). Tolerances are never consulted.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.admissibility import (
    ScanGates,
    plane_failures,
    plane_support_ok,
    scan_gates,
)
from app.domain.metrology.counterbore import CounterboreEvaluation, evaluate_counterbore
from app.domain.metrology.drf import DatumFrame, build_drf, evidence_frame
from app.domain.metrology.drf_axis import build_axis_drf
from app.domain.metrology.flatness import HostDomain, host_domain
from app.domain.metrology.groove import GrooveEvaluation, evaluate_groove
from app.domain.metrology.model import (
    CHARACTERISTICS,
    AdmissibilityParams,
    Measurement,
    MeasurementTask,
    RegionGeometry,
    RegionMeasurement,
)
from app.domain.metrology.openings import (
    LocatedFeature,
    find_openings,
    locate_circular,
    locate_groove,
)
from app.domain.metrology.reconstruction import HostPlane, PlaneChart, reconstruct
from app.domain.metrology.records import (
    counterbore_record,
    groove_record,
    hole_record,
    region_record,
    step_record,
)
from app.domain.metrology.scan import HeightMap
from app.domain.metrology.scene import Scene, finite, record
from app.domain.metrology.segmentation import segment_non_host
from app.domain.metrology.support import Keepout, host_footprint
from app.domain.metrology.window import evidence_window

_MAX_DATUMS = 3
_KINDS: dict[str, frozenset[str]] = {
    "hole": frozenset({"diameter", "depth", "true_position"}),
    "counterbore": frozenset(
        {
            "outer_diameter",
            "inner_diameter",
            "seat_depth",
            "inner_depth",
            "coaxiality",
            "true_position",
        }
    ),
    "groove": frozenset({"groove_length", "groove_width", "groove_depth", "parallelism"}),
    "step": frozenset({"step_height"}),
}
_REGION_LEVEL = frozenset({"flatness", "defect_depth"})
DEFAULT_PARAMS = AdmissibilityParams()


def _kind(region: RegionGeometry, feature_id: str) -> str | None:
    if region.hole(feature_id) is not None:
        return "hole"
    if region.counterbore(feature_id) is not None:
        return "counterbore"
    if region.groove(feature_id) is not None:
        return "groove"
    if region.step(feature_id) is not None:
        return "step"
    return None


def _check_tasks(region: RegionGeometry, tasks: Sequence[MeasurementTask]) -> None:
    for task in tasks:
        rid, kind = task.requirement_id, task.characteristic
        if kind not in CHARACTERISTICS:
            raise ValueError(f"{rid}: unknown characteristic {kind!r}")
        if kind not in _REGION_LEVEL and task.feature_id is None:
            raise ValueError(f"{rid}: {kind} needs a feature_id")
        if len(task.datums) > _MAX_DATUMS:
            raise ValueError(f"{rid}: at most 3 datums (plane, edge, edge | plane, axis, feature)")
        feature = _kind(region, task.feature_id) if task.feature_id else None
        if feature is not None and kind not in _KINDS[feature]:
            raise ValueError(f"{rid}: {kind} does not apply to {feature} {task.feature_id}")


def _plane_summary(
    plane: HostPlane, gates: ScanGates, params: AdmissibilityParams
) -> dict[str, float]:
    coefficients = plane.coefficients
    return finite(
        {
            "a": coefficients.a if coefficients else None,
            "b": coefficients.b if coefficients else None,
            "c_mm": coefficients.c if coefficients else None,
            "tilt_rad": coefficients.tilt_rad if coefficients else None,
            "n_inliers": plane.n_inliers,
            "rms_mm": plane.rms_mm,
            "spread_u_fraction": plane.spread_u_fraction,
            "spread_v_fraction": plane.spread_v_fraction,
            "support_ok": 1.0 if plane_support_ok(plane, params) else 0.0,
            "valid": 0.0 if plane_failures(plane, params) else 1.0,
            "host_level_mm": gates.host_level_mm,
            "host_return_fraction": gates.return_fraction,
            "host_below_fraction": gates.below_fraction,
            "host_above_fraction": gates.above_fraction,
        }
    )


def reconstruct_scene(
    scan: HeightMap, region: RegionGeometry, params: AdmissibilityParams
) -> Scene:
    """Everything before the operators: window, gates, plane, populations, DRF, candidates."""
    grid = evidence_window(scan, region, params.evidence_margin_mm)
    footprint = host_footprint(grid, region, params.placement_margin_mm)
    plane, populations = reconstruct(
        grid,
        inlier_mm=params.plane_inlier_mm,
        host_band_mm=params.host_band_mm,
        size_u_mm=region.host_size_u_mm,
        size_v_mm=region.host_size_v_mm,
        support=footprint,
    )
    gates = scan_gates(grid, region, plane.coefficients, params, footprint)
    chart = PlaneChart.of(plane.coefficients)
    pixel_area = grid.meta.pitch_u_mm * grid.meta.pitch_v_mm
    segmentation = segment_non_host(
        populations.host, max(1, int(np.ceil(params.min_opening_area_mm2 / pixel_area)))
    )
    if plane.coefficients is None:
        drf = DatumFrame(chart, 0.0, 0.0, 0.0, False, (F.DRF_INVALID,),
                         clocked=not region.circular)
    elif region.circular:
        drf = build_axis_drf(grid, populations.host, segmentation, region, chart, params)
    else:
        drf = build_drf(grid, populations.host, region, chart, params)
    frame = evidence_frame(drf)
    return Scene(
        grid=grid,
        region=region,
        params=params,
        gates=gates,
        plane=plane,
        populations=populations,
        frame=frame,
        drf=drf,
        scan_failures=frozenset(gates.failures) | frozenset(plane_failures(plane, params)),
        segmentation=segmentation,
        openings=find_openings(grid, segmentation, populations.raised, frame, region, params),
    )


def _locate(scene: Scene, feature_id: str) -> LocatedFeature | None:
    region, p = scene.region, scene.params
    hole, bore, groove = (
        region.hole(feature_id),
        region.counterbore(feature_id),
        region.groove(feature_id),
    )
    if hole is not None:
        cu, cv, r = hole.center_u_mm, hole.center_v_mm, hole.radius_mm
    elif bore is not None:
        cu, cv, r = bore.center_u_mm, bore.center_v_mm, bore.outer_radius_mm
    elif groove is not None:
        return locate_groove(groove, scene.openings, scene.grid, scene.frame, p)
    else:
        return None
    return locate_circular(feature_id, cu, cv, r, scene.openings, scene.grid, scene.frame, p)


@dataclass(frozen=True)
class _Evidence:
    """Located features and the evaluated geometry of the counterbores and grooves needed."""

    located: dict[str, LocatedFeature]
    counterbores: dict[str, CounterboreEvaluation]
    grooves: dict[str, GrooveEvaluation]

    def fitted_keepouts(self, margin_mm: float) -> list[Keepout]:
        """Measured footprints of the located features grown by ``margin_mm`` (DRF)."""
        out = []
        for item in self.located.values():
            if item.opening is not None and item.opening.fit is not None:
                c = item.opening.fit.circle
                out.append(Keepout(c.center_u_mm, c.center_v_mm, c.radius_mm + margin_mm, 0.0))
        out += [g.footprint(margin_mm) for g in self.grooves.values()]
        return out


def _evidence(scene: Scene, tasks: Sequence[MeasurementTask]) -> _Evidence:
    region = scene.region
    wanted = {t.feature_id for t in tasks if t.feature_id is not None}
    if any(t.characteristic in _REGION_LEVEL for t in tasks):
        wanted |= {h.feature_id for h in region.holes}
        wanted |= {c.feature_id for c in region.counterbores}
        wanted |= {g.feature_id for g in region.grooves}
    located = {}
    for fid in sorted(wanted):
        item = _locate(scene, fid)
        if item is not None:
            located[fid] = item
    counterbores, grooves = {}, {}
    plane = scene.coefficients
    for fid, item in located.items():
        if item.opening is None or plane is None:
            continue
        bore = region.counterbore(fid)
        if bore is not None:
            counterbores[fid] = evaluate_counterbore(
                scene.grid,
                scene.segmentation,
                item.opening,
                bore,
                scene.frame,
                scene.populations,
                plane,
                scene.params,
            )
        if region.groove(fid) is not None:
            grooves[fid] = evaluate_groove(
                scene.grid,
                scene.segmentation,
                item.opening,
                scene.frame,
                scene.populations,
                plane,
                scene.params,
            )
    return _Evidence(located, counterbores, grooves)


def _measure_task(
    task: MeasurementTask, scene: Scene, evidence: _Evidence, domain: HostDomain | None
) -> Measurement:
    region = scene.region
    if task.characteristic in _REGION_LEVEL:
        assert domain is not None
        return region_record(task, scene, domain)
    fid = task.feature_id or ""
    step = region.step(fid)
    if step is not None:
        return step_record(task, scene, step)
    located = evidence.located.get(fid)
    if located is None:
        return record(task, scene, None, {F.NO_CANDIDATE}, {})
    hole, bore = region.hole(fid), region.counterbore(fid)
    if hole is not None:
        return hole_record(task, scene, located, hole)
    if bore is not None:
        return counterbore_record(task, scene, located, bore, evidence.counterbores.get(fid))
    return groove_record(task, scene, located, evidence.grooves.get(fid))


def measure_region(
    scan: HeightMap,
    region: RegionGeometry,
    tasks: Sequence[MeasurementTask],
    params: AdmissibilityParams = DEFAULT_PARAMS,
) -> RegionMeasurement:
    """Measure every task on one registered scan of ``region`` and decide its admissibility."""
    _check_tasks(region, tasks)
    scene = reconstruct_scene(scan, region, params)
    evidence = _evidence(scene, tasks)
    domain = None
    if any(t.characteristic in _REGION_LEVEL for t in tasks):
        domain = host_domain(
            scene.grid,
            region,
            scene.frame,
            evidence.fitted_keepouts(params.feature_margin_mm),
            params,
        )
    measurements = tuple(_measure_task(t, scene, evidence, domain) for t in tasks)
    return RegionMeasurement(
        region_id=region.region_id,
        measurements=measurements,
        plane=_plane_summary(scene.plane, scene.gates, params),
        drf=scene.drf.summary(),
        common_failures=F.ordered(set(scene.scan_failures) | set(scene.drf.failures)),
    )
