"""The measurement expert on one registered scan: ``measure_region``.

Pipeline (paper §Measurement Expert): scan gates (density, clipping) → host plane by RANSAC and
refit (tilt removal) → height populations → DRF (eq. 16) → opening candidates and circle fits
(eq. 18) → association by basic location (eq. 17) → operators (eq. 18–19, true position,
flatness) → admissibility ``b_r`` (eq. 21). Tolerances are never consulted.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.admissibility import (
    ScanGates,
    depth_failures,
    opening_failures,
    plane_failures,
    plane_support_ok,
    scan_gates,
)
from app.domain.metrology.drf import DatumFrame, build_drf, nominal_frame
from app.domain.metrology.flatness import evaluate_flatness
from app.domain.metrology.model import (
    CHARACTERISTICS,
    AdmissibilityParams,
    Measurement,
    MeasurementTask,
    RegionGeometry,
    RegionMeasurement,
)
from app.domain.metrology.openings import (
    LocatedHole,
    Opening,
    find_openings,
    locate_hole,
)
from app.domain.metrology.operators import (
    DepthResult,
    recess_depth,
    true_position,
)
from app.domain.metrology.reconstruction import (
    HeightPopulations,
    HostPlane,
    PlaneChart,
    fit_host_plane,
    separate_populations,
)
from app.domain.metrology.scan import HeightMap, ReturnCode
from app.domain.metrology.segmentation import segment_non_host

_MAX_DATUMS = 3
# Characteristics whose evaluation region is defined in the full A|B|C frame.
_LOCATED = frozenset({"true_position", "flatness"})
_FEATURE_CHARACTERISTICS = frozenset({"diameter", "depth", "true_position"})
DEFAULT_PARAMS = AdmissibilityParams()


@dataclass(frozen=True)
class _Scene:
    """Everything the tasks of one scan share."""

    scan: HeightMap
    region: RegionGeometry
    params: AdmissibilityParams
    gates: ScanGates
    plane: HostPlane
    populations: HeightPopulations
    frame: DatumFrame
    drf: DatumFrame
    scan_failures: frozenset[str]
    openings: tuple[Opening, ...]


def _check_tasks(tasks: Sequence[MeasurementTask]) -> None:
    for task in tasks:
        if task.characteristic not in CHARACTERISTICS:
            raise ValueError(
                f"{task.requirement_id}: unknown characteristic {task.characteristic!r}"
            )
        if task.characteristic in _FEATURE_CHARACTERISTICS and task.feature_id is None:
            raise ValueError(f"{task.requirement_id}: {task.characteristic} needs a feature_id")
        if len(task.datums) > _MAX_DATUMS:
            raise ValueError(f"{task.requirement_id}: at most 3 datums (plane, edge, edge)")


def _finite(values: Mapping[str, float | int | None]) -> dict[str, float]:
    return {k: float(x) for k, x in values.items() if x is not None and math.isfinite(float(x))}


def _plane_summary(
    plane: HostPlane, gates: ScanGates, params: AdmissibilityParams
) -> dict[str, float]:
    coefficients = plane.coefficients
    return _finite(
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


def _depends_on_drf(task: MeasurementTask) -> bool:
    """Whether the edge datums matter: for a position, a flatness domain, a secondary datum.

    Datum labels are the specification's; their roles are positional (primary = host plane,
    secondary = the v_min edge, tertiary = the u_min edge), so only the count matters here.
    """
    return task.characteristic in _LOCATED or len(task.datums) > 1


def _opening_details(located: LocatedHole) -> dict[str, float | int | None]:
    details: dict[str, float | int | None] = {"association_distance_mm": located.distance_mm}
    opening = located.opening
    if opening is not None and opening.fit is not None:
        circle = opening.fit.circle
        details.update(
            center_u_mm=circle.center_u_mm,
            center_v_mm=circle.center_v_mm,
            radius_mm=circle.radius_mm,
            fit_rms_mm=circle.rms_mm,
            inlier_fraction=circle.inlier_fraction,
            arc_coverage=opening.fit.arc_coverage,
            max_gap_deg=opening.fit.max_gap_deg,
            n_contour=opening.fit.n_points,
        )
    return details


def _floor(scene: _Scene, located: LocatedHole) -> tuple[DepthResult | None, float, int]:
    """Floor core of a blind hole: eq. 19 depth, BELOW_RANGE fraction and core size."""
    hole, scan, p = located.hole, scene.scan, scene.params
    fit = located.opening.fit if located.opening is not None else None
    cu, cv, r = hole.center_u_mm, hole.center_v_mm, hole.radius_mm
    if fit is not None:
        cu, cv, r = fit.circle.center_u_mm, fit.circle.center_v_mm, fit.circle.radius_mm
    core = r - p.wall_band_mm
    if core <= 0.0:
        return None, 0.0, 0
    su, sv = scene.frame.from_drf(np.asarray(cu), np.asarray(cv))
    u, v = scan.u_coords(), scan.v_coords()
    cols = np.flatnonzero(np.abs(u - su) <= core + 2 * scan.meta.pitch_u_mm)
    rows = np.flatnonzero(np.abs(v - sv) <= core + 2 * scan.meta.pitch_v_mm)
    if len(cols) == 0 or len(rows) == 0:
        return None, 0.0, 0
    window = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    du, dv = scene.frame.to_drf(u[window[1]][None, :], v[window[0]][:, None])
    inside = np.hypot(du - cu, dv - cv) < core
    n_core = int(inside.sum())
    if n_core == 0:
        return None, 0.0, 0
    below = float(np.mean(scan.code[window][inside] == ReturnCode.BELOW_RANGE))
    floor = inside & scene.populations.recessed[window]
    if not floor.any() or scene.plane.coefficients is None:
        return None, below, n_core
    separation = -scene.populations.residual[window][floor] * scene.plane.coefficients.normal_w
    return recess_depth(separation), below, n_core


def _flatness(scene: _Scene, task: MeasurementTask, located: Sequence[LocatedHole]) -> Measurement:
    result = evaluate_flatness(
        scene.scan, scene.region, scene.frame, scene.populations, located, scene.params
    )
    # Without a valid DRF the domain is only guessed: its coverage proves nothing either way.
    own = result.failures if scene.drf.valid else frozenset()
    return _record(task, scene, result.value_mm, own, result.details)


def _record(
    task: MeasurementTask,
    scene: _Scene,
    value: float | None,
    own: set[str] | frozenset[str],
    details: Mapping[str, float | int | None],
) -> Measurement:
    failures = set(own) | scene.scan_failures
    if _depends_on_drf(task):
        failures |= set(scene.drf.failures)
    codes = F.ordered(failures)
    return Measurement(
        requirement_id=task.requirement_id,
        characteristic=task.characteristic,
        feature_id=task.feature_id,
        value_mm=value,
        admissible=not codes,
        failures=codes,
        details=_finite(details),
    )


def _feature(task: MeasurementTask, scene: _Scene, located: LocatedHole | None) -> Measurement:
    if located is None:
        return _record(task, scene, None, {F.NO_CANDIDATE}, {})
    details = _opening_details(located)
    failures = set(located.failures)
    fit = located.opening.fit if located.opening is not None else None
    if task.characteristic == "depth":
        if located.hole.depth_mm is None:
            return _record(task, scene, None, failures | {F.NO_FLOOR}, details)
        result, below, n_core = _floor(scene, located)
        failures |= depth_failures(result, below, scene.params)
        details.update(floor_below_fraction=below, n_floor_core=n_core)
        if result is not None:
            details.update(n_floor=result.n_samples, floor_mad_mm=result.mad_mm)
        return _record(task, scene, result.depth_mm if result else None, failures, details)
    if located.opening is not None:
        failures |= opening_failures(fit, scene.params)
    if fit is None:
        return _record(task, scene, None, failures, details)
    circle = fit.circle
    if task.characteristic == "diameter":
        return _record(task, scene, circle.diameter_mm, failures, details)
    value = true_position(
        circle.center_u_mm, circle.center_v_mm, located.hole.center_u_mm, located.hole.center_v_mm
    )
    return _record(task, scene, value, failures, details)


def measure_region(
    scan: HeightMap,
    region: RegionGeometry,
    tasks: Sequence[MeasurementTask],
    params: AdmissibilityParams = DEFAULT_PARAMS,
) -> RegionMeasurement:
    """Measure every task on one registered scan of ``region`` and decide its admissibility."""
    _check_tasks(tasks)
    plane = fit_host_plane(
        scan,
        inlier_mm=params.plane_inlier_mm,
        size_u_mm=region.size_u_mm,
        size_v_mm=region.size_v_mm,
    )
    gates = scan_gates(scan, region, plane.coefficients, params)
    populations = separate_populations(scan, plane.coefficients, params.host_band_mm)
    chart = PlaneChart.of(plane.coefficients)
    if plane.coefficients is not None:
        drf = build_drf(scan, populations.host, region, chart, params)
    else:
        drf = DatumFrame(chart, 0.0, 0.0, 0.0, False, (F.DRF_INVALID,))
    frame = drf if drf.valid else nominal_frame(chart)
    pixel_area = scan.meta.pitch_u_mm * scan.meta.pitch_v_mm
    segmentation = segment_non_host(
        populations.host, max(1, int(np.ceil(params.min_opening_area_mm2 / pixel_area)))
    )
    scene = _Scene(
        scan=scan,
        region=region,
        params=params,
        gates=gates,
        plane=plane,
        populations=populations,
        frame=frame,
        drf=drf,
        scan_failures=frozenset(gates.failures) | frozenset(plane_failures(plane, params)),
        openings=find_openings(scan, segmentation, populations.raised, frame, region, params),
    )
    located: dict[str, LocatedHole] = {}
    for hole in region.holes:
        if any(t.feature_id == hole.feature_id for t in tasks) or any(
            t.characteristic == "flatness" for t in tasks
        ):
            located[hole.feature_id] = locate_hole(hole, scene.openings, scan, frame, params)
    measurements = []
    for task in tasks:
        if task.characteristic == "flatness":
            measurements.append(_flatness(scene, task, tuple(located.values())))
        else:
            measurements.append(_feature(task, scene, located.get(task.feature_id or "")))
    return RegionMeasurement(
        region_id=region.region_id,
        measurements=tuple(measurements),
        plane=_plane_summary(plane, gates, params),
        drf=drf.summary(),
        common_failures=F.ordered(set(scene.scan_failures) | set(drf.failures)),
    )
