"""Opening candidates of a scan and their association with the region's holes (eqs. 17–18)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.association import (
    CIRCULAR_OPENING,
    PROTRUSION,
    Candidate,
    associate,
)
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.model import AdmissibilityParams, HoleGeometry, RegionGeometry
from app.domain.metrology.operators import OpeningFit, fit_opening
from app.domain.metrology.scan import HeightMap
from app.domain.metrology.segmentation import (
    Component,
    Segmentation,
    component_pixels,
    contour_points,
)


@dataclass(frozen=True)
class Opening:
    """A geometrically valid opening candidate: component, DRF descriptor, fit, edge contact."""

    component: Component
    candidate: Candidate
    fit: OpeningFit | None
    touches_map_edge: bool


@dataclass(frozen=True)
class LocatedHole:
    """A hole of the region with its associated opening (if any) and location failures."""

    hole: HoleGeometry
    opening: Opening | None
    distance_mm: float | None
    failures: frozenset[str]


def _is_exterior(
    seg: Segmentation,
    comp: Component,
    scan: HeightMap,
    frame: DatumFrame,
    region: RegionGeometry,
    tolerance_mm: float,
) -> bool:
    """True when the component reaches outside the face: the table ring, not an opening."""
    u, v = scan.u_coords(), scan.v_coords()
    corner_u = np.array([u[comp.col_start], u[comp.col_stop - 1]])[None, :]
    corner_v = np.array([v[comp.row_start], v[comp.row_stop - 1]])[:, None]
    cu, cv = frame.to_drf(corner_u, corner_v)
    lo, hi_u, hi_v = -tolerance_mm, region.size_u_mm + tolerance_mm, region.size_v_mm + tolerance_mm
    if cu.min() >= lo and cu.max() <= hi_u and cv.min() >= lo and cv.max() <= hi_v:
        return False
    rows, cols = component_pixels(seg, comp)
    pu, pv = frame.to_drf(u[cols], v[rows])
    return bool(np.any((pu < lo) | (pu > hi_u) | (pv < lo) | (pv > hi_v)))


def find_openings(
    scan: HeightMap,
    seg: Segmentation,
    raised: np.ndarray,
    frame: DatumFrame,
    region: RegionGeometry,
    params: AdmissibilityParams,
) -> tuple[Opening, ...]:
    """Fit every interior non-host component as a candidate (eq. 18).

    A component is typed ``circular_opening`` when the host loses support there (missing or
    recessed returns) and ``protrusion`` when most of it is raised above the host band
    (``raised`` is the ``(Nv, Nu)`` bool mask); only the first can be associated with a hole.
    """
    u, v = scan.u_coords(), scan.v_coords()
    pitch = min(scan.meta.pitch_u_mm, scan.meta.pitch_v_mm)
    margin_px = int(np.ceil(params.boundary_margin_mm / pitch))
    tolerance = params.boundary_margin_mm if frame.valid else params.placement_margin_mm
    openings = []
    for comp in seg.components:
        if _is_exterior(seg, comp, scan, frame, region, tolerance):
            continue
        rows, cols = component_pixels(seg, comp)
        ftype = PROTRUSION if raised[rows, cols].mean() > 0.5 else CIRCULAR_OPENING
        points = contour_points(seg, comp, u, v)
        du, dv = frame.to_drf(points[:, 0], points[:, 1])
        drf_points = np.column_stack([du, dv])
        fit: OpeningFit | None = None
        if len(drf_points) >= max(params.min_feature_samples, 3):
            try:
                fit = fit_opening(
                    drf_points,
                    pitch_mm=pitch,
                    loss_scale_mm=params.circle_loss_scale_mm,
                    inlier_mm=params.circle_inlier_mm,
                )
            except ValueError:
                fit = None
        if fit is not None:
            centre = (fit.circle.center_u_mm, fit.circle.center_v_mm)
        else:
            pu, pv = frame.to_drf(u[cols], v[rows])
            centre = (float(pu.mean()), float(pv.mean()))
        openings.append(
            Opening(
                component=comp,
                candidate=Candidate(ftype, float(centre[0]), float(centre[1])),
                fit=fit,
                touches_map_edge=comp.touches(scan.shape, margin_px),
            )
        )
    return tuple(openings)


def footprint_truncated(
    scan: HeightMap,
    frame: DatumFrame,
    center_u_mm: float,
    center_v_mm: float,
    reach_u_mm: float,
    reach_v_mm: float,
    margin_mm: float,
) -> bool:
    """True when the DRF box ``centre ± reach`` is not inside the map (less ``margin_mm``)."""
    corners_u = center_u_mm + reach_u_mm * np.array([-1.0, 1.0, 1.0, -1.0])
    corners_v = center_v_mm + reach_v_mm * np.array([-1.0, -1.0, 1.0, 1.0])
    su, sv = frame.from_drf(corners_u, corners_v)
    u, v = scan.u_coords(), scan.v_coords()
    return bool(
        su.min() < u[0] + margin_mm
        or su.max() > u[-1] - margin_mm
        or sv.min() < v[0] + margin_mm
        or sv.max() > v[-1] - margin_mm
    )


def locate_hole(
    hole: HoleGeometry,
    openings: tuple[Opening, ...],
    scan: HeightMap,
    frame: DatumFrame,
    params: AdmissibilityParams,
) -> LocatedHole:
    """Associate ``hole`` with an opening by basic location only (eq. 17)."""
    result = associate(
        hole.center_u_mm,
        hole.center_v_mm,
        CIRCULAR_OPENING,
        [o.candidate for o in openings],
        params.association_radius_mm,
    )
    failures = set(result.failures)
    # An ambiguous association selects nothing: no value may be attributed to either candidate.
    chosen = result.index if not result.failures else None
    opening = openings[chosen] if chosen is not None else None
    reach = hole.radius_mm + params.association_radius_mm
    if footprint_truncated(
        scan, frame, hole.center_u_mm, hole.center_v_mm, reach, reach, params.boundary_margin_mm
    ):
        failures.add(F.BOUNDARY_CONTACT)
    if opening is not None and opening.touches_map_edge:
        failures.add(F.BOUNDARY_CONTACT)
    return LocatedHole(hole, opening, result.distance_mm, frozenset(failures))
