"""Datum reference frame of a circular face, paper eq. 16 with plane A, axis B, feature C.

Primary A is the fitted host plane, as on a rectangular face. Secondary B is the axis of the
face's circular boundary. Its samples sit midway between a host pixel and a 4-neighbour of the
table (non-host pixels connected to those beyond the nominal circle grown by
``datum_search_mm``), within ``datum_search_mm`` of the nominal circle in the commanded frame.
Lifted onto the plane chart, they are fitted by the robust geometric circle of eq. 18; its
centre is the DRF point ``(size_u / 2, size_v / 2)``, the origin of the in-plane frame.
Tertiary C is the clocking feature (a hole or counterbore): the one circular opening whose
fitted centre lies at its nominal distance from the fitted axis (± ``association_radius_mm``)
and within ``clocking_search_deg`` of its nominal direction. The angle from its nominal to its
fitted direction about the axis is the yaw, so the clocking feature's centre lies along the
direction of its basic location. Without a declared clocking feature the commanded rotation
is kept and the frame is not ``clocked``.

Accuracy: each boundary sample is quantised to ±pitch/2 across the rim, but thousands of them
spread all around the circle, so the centre is known to about a micrometre; the yaw error is
the clocking centre error over its distance from the axis (a few 1e-5 rad at 20 mm).
"""

from __future__ import annotations

import math

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.admissibility import opening_failures
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.model import AdmissibilityParams, RegionGeometry
from app.domain.metrology.openings import fit_contour, footprint_truncated
from app.domain.metrology.operators import OpeningFit, fit_opening
from app.domain.metrology.reconstruction import PlaneChart
from app.domain.metrology.segmentation import Segmentation, boundary_points, contour_points
from app.domain.metrology.window import Grid


def _wrap(angle: float) -> float:
    """``angle`` (rad) wrapped into ``(-pi, pi]``."""
    return math.pi - (math.pi - angle) % (2.0 * math.pi)


def boundary_samples(
    grid: Grid,
    host: np.ndarray,
    labels: np.ndarray,
    region: RegionGeometry,
    params: AdmissibilityParams,
) -> tuple[np.ndarray, bool]:
    """``(N, 2)`` scan-frame (u, v) mm of the host-to-table boundary near the nominal circle.

    ``host`` is the ``(Nv, Nu)`` bool host mask and ``labels`` its non-host 4-connected label
    image (0 = host). Also returns whether the host reaches the map edge near the boundary
    (the circle is truncated by the patch).
    """
    u, v = grid.u_coords(), grid.v_coords()
    cu, cv = region.center_mm
    reach = region.radius_mm + params.datum_search_mm
    slack = 2.0 * max(grid.meta.pitch_u_mm, grid.meta.pitch_v_mm)
    lines = ((host[0], u, v[0]), (host[-1], u, v[-1]), (host[:, 0], u[0], v),
             (host[:, -1], u[-1], v))
    truncated = any(bool(np.any(on & (np.hypot(lu - cu, lv - cv) <= reach + slack)))
                    for on, lu, lv in lines)
    cols = np.flatnonzero(np.abs(u - cu) <= reach + slack)
    rows = np.flatnonzero(np.abs(v - cv) <= reach + slack)
    if len(rows) < 2 or len(cols) < 2:
        return np.empty((0, 2)), True
    window = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    rho = np.hypot(u[window[1]][None, :] - cu, v[window[0]][:, None] - cv)
    crop = labels[window]
    table = np.zeros(int(labels.max()) + 1, dtype=bool)
    table[crop[(rho > reach) & (crop > 0)]] = True
    exterior = table[crop]
    points = boundary_points(exterior, host[window], (int(rows[0]), int(cols[0])), u, v)
    radial = np.hypot(points[:, 0] - cu, points[:, 1] - cv) - region.radius_mm
    return points[np.abs(radial) <= params.datum_search_mm], truncated


def clocking_basic(region: RegionGeometry) -> tuple[float, float, float]:
    """Basic centre (u, v) and outer radius of the clocking feature, mm."""
    fid = region.clocking_feature
    hole = region.hole(fid) if fid is not None else None
    if hole is not None:
        return hole.center_u_mm, hole.center_v_mm, hole.radius_mm
    bore = region.counterbore(fid) if fid is not None else None
    if bore is None:
        raise ValueError(f"{region.region_id}: no clocking hole or counterbore")
    return bore.center_u_mm, bore.center_v_mm, bore.outer_radius_mm


def _fit_axis(
    points: np.ndarray,
    chart: PlaneChart,
    pitch_mm: float,
    params: AdmissibilityParams,
    diagnostics: dict[str, float],
    problems: set[str],
) -> OpeningFit | None:
    """Circle fit of the boundary samples on the plane chart and its validation (datum B)."""
    diagnostics["axis_points"] = float(len(points))
    if len(points) < max(params.min_datum_points, 3):
        problems.add(F.DRF_INVALID)
        return None
    s, t = chart.to_plane(points[:, 0], points[:, 1])
    try:
        fit = fit_opening(np.column_stack([s, t]), pitch_mm=pitch_mm,
                          loss_scale_mm=params.circle_loss_scale_mm,
                          inlier_mm=params.circle_inlier_mm)
    except ValueError:
        problems.add(F.DRF_INVALID)
        return None
    circle = fit.circle
    diagnostics.update(
        axis_radius_mm=circle.radius_mm,
        axis_rms_mm=circle.rms_mm,
        axis_inlier_fraction=circle.inlier_fraction,
        axis_arc_coverage=fit.arc_coverage,
        axis_max_gap_deg=fit.max_gap_deg,
    )
    if (
        int(circle.inliers.sum()) < params.min_datum_points
        or circle.rms_mm > params.max_datum_circle_rms_mm
        or circle.inlier_fraction < params.min_circle_inlier_fraction
        or fit.arc_coverage < params.min_datum_arc_coverage
        or fit.max_gap_deg > params.max_contour_gap_deg
    ):
        problems.add(F.DRF_INVALID)
    return fit


def _clocking_fits(
    grid: Grid,
    seg: Segmentation,
    region: RegionGeometry,
    provisional: DatumFrame,
    params: AdmissibilityParams,
) -> list[tuple[OpeningFit, bool]]:
    """Circle fits (provisional DRF) of the openings inside the clocking search window.

    Each comes with whether its component touches the map edge.
    """
    fu, fv, fr = clocking_basic(region)
    hu, hv = region.center_mm
    rho0, phi0 = math.hypot(fu - hu, fv - hv), math.atan2(fv - hv, fu - hu)
    assoc, window = params.association_radius_mm, math.radians(params.clocking_search_deg)
    u, v = grid.u_coords(), grid.v_coords()
    pitch = min(grid.meta.pitch_u_mm, grid.meta.pitch_v_mm)
    margin_px = int(np.ceil(params.boundary_margin_mm / pitch))
    slack = 0.5 + 2.0 * pitch

    def inside(du: float, dv: float, grow: float) -> bool:
        rho = math.hypot(du - hu, dv - hv)
        turn = abs(_wrap(math.atan2(dv - hv, du - hu) - phi0))
        return abs(rho - rho0) <= assoc + grow and turn <= window + grow / max(rho0, 1.0)

    found = []
    for comp in seg.components:
        u0, u1 = u[comp.col_start], u[comp.col_stop - 1]
        v0, v1 = v[comp.row_start], v[comp.row_stop - 1]
        if 0.5 * max(u1 - u0, v1 - v0) > fr + assoc + slack:
            continue
        du, dv = provisional.to_drf(np.asarray(0.5 * (u0 + u1)), np.asarray(0.5 * (v0 + v1)))
        if not inside(float(du), float(dv), slack):
            continue
        points = contour_points(seg, comp, u, v)
        if len(points) < max(params.min_feature_samples, 3):
            continue
        pu, pv = provisional.to_drf(points[:, 0], points[:, 1])
        fit = fit_contour(pu, pv, pitch, params)
        if fit is not None and inside(fit.circle.center_u_mm, fit.circle.center_v_mm, 0.0):
            found.append((fit, comp.touches(grid.shape, margin_px)))
    return found


def _clocking_yaw(
    grid: Grid,
    seg: Segmentation,
    region: RegionGeometry,
    provisional: DatumFrame,
    params: AdmissibilityParams,
    diagnostics: dict[str, float],
    problems: set[str],
) -> float | None:
    """Yaw (rad) fixed by the clocking feature (datum C), or None when it is not found."""
    fu, fv, fr = clocking_basic(region)
    found = _clocking_fits(grid, seg, region, provisional, params)
    diagnostics["clock_candidates"] = float(len(found))
    if len(found) != 1:
        problems.add(F.DRF_INVALID)
        reach = fr + params.association_radius_mm
        if not found and footprint_truncated(grid, provisional, fu, fv, reach, reach, 0.0):
            problems.add(F.BOUNDARY_CONTACT)
        return None
    fit, touches = found[0]
    circle = fit.circle
    diagnostics.update(
        clock_center_u_mm=circle.center_u_mm,
        clock_center_v_mm=circle.center_v_mm,
        clock_radius_mm=circle.radius_mm,
        clock_rms_mm=circle.rms_mm,
        clock_arc_coverage=fit.arc_coverage,
        clock_max_gap_deg=fit.max_gap_deg,
    )
    if touches:
        problems.update({F.DRF_INVALID, F.BOUNDARY_CONTACT})
    if opening_failures(fit, params):
        problems.add(F.DRF_INVALID)
    hu, hv = region.center_mm
    nominal = math.atan2(fv - hv, fu - hu)
    return _wrap(math.atan2(circle.center_v_mm - hv, circle.center_u_mm - hu) - nominal)


def _origin(axis: tuple[float, float], region: RegionGeometry, yaw: float) -> tuple[float, float]:
    """Plane-chart origin of the frame putting ``axis`` at the face centre, rotated by ``yaw``."""
    hu, hv = region.center_mm
    c, k = math.cos(yaw), math.sin(yaw)
    return axis[0] - (c * hu - k * hv), axis[1] - (k * hu + c * hv)


def build_axis_drf(
    grid: Grid,
    host: np.ndarray,
    seg: Segmentation,
    region: RegionGeometry,
    chart: PlaneChart,
    params: AdmissibilityParams,
) -> DatumFrame:
    """Construct and validate the A|B|C frame of a circular face (``(Nv, Nu)`` host mask)."""
    diagnostics: dict[str, float] = {"clocked": 0.0}
    problems: set[str] = set()
    pitch = min(grid.meta.pitch_u_mm, grid.meta.pitch_v_mm)
    points, truncated = boundary_samples(grid, host, seg.labels, region, params)
    if truncated:
        problems.update({F.DRF_INVALID, F.BOUNDARY_CONTACT})
    fit = _fit_axis(points, chart, pitch, params, diagnostics, problems)
    if fit is None:
        return DatumFrame(chart, 0.0, 0.0, 0.0, False, F.ordered(problems), diagnostics,
                          clocked=False)
    axis = (fit.circle.center_u_mm, fit.circle.center_v_mm)
    centre_u, centre_v = chart.from_plane(np.asarray(axis[0]), np.asarray(axis[1]))
    diagnostics.update(axis_center_u_mm=float(centre_u), axis_center_v_mm=float(centre_v))
    provisional = DatumFrame(chart, *_origin(axis, region, 0.0), 0.0, False, clocked=False)
    yaw: float | None = None
    clocking_problems: set[str] = set()
    if region.clocking_feature is not None:
        yaw = _clocking_yaw(grid, seg, region, provisional, params, diagnostics,
                            clocking_problems)
        diagnostics["clocked"] = 0.0 if yaw is None else 1.0
    failures = F.ordered(problems | clocking_problems)
    origin = _origin(axis, region, yaw or 0.0)
    # An invalid frame still locates evidence by what of it was found: the axis if it lies near
    # the commanded one, the clocking if its own fit passed.
    offset = math.hypot(float(centre_u) - region.center_mm[0],
                        float(centre_v) - region.center_mm[1])
    fallback = None
    if failures and offset <= params.datum_search_mm and int(
            fit.circle.inliers.sum()) >= params.min_datum_points:
        trusted_yaw = yaw if yaw is not None and not clocking_problems else 0.0
        fallback = DatumFrame(chart, *_origin(axis, region, trusted_yaw), trusted_yaw, False,
                              clocked=False)
    return DatumFrame(chart, *origin, yaw or 0.0, not failures, failures, diagnostics,
                      clocked=yaw is not None, fallback=fallback)
