"""Opening candidates of a scan and their association with the region's features (eqs. 17–18).

Every interior non-host component is a candidate, typed from its own footprint only (never from
the specification): ``protrusion`` when most of it is raised above the host band, ``groove``
when its principal standard deviations differ by ``min_groove_aspect`` (elongated), else
``circular_opening``, whose contour is fitted by eq. 18. Holes and counterbores associate with
circular openings (a counterbore at its outer contour), grooves with grooves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.association import (
    CIRCULAR_OPENING,
    GROOVE,
    PROTRUSION,
    Candidate,
    associate,
)
from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.model import AdmissibilityParams, GrooveGeometry, RegionGeometry
from app.domain.metrology.operators import OpeningFit, fit_opening, principal_axes
from app.domain.metrology.segmentation import (
    Component,
    Segmentation,
    component_pixels,
    contour_points,
)
from app.domain.metrology.support import Box, Keepout
from app.domain.metrology.window import Grid


def fit_contour(du: np.ndarray, dv: np.ndarray, pitch_mm: float,
                params: AdmissibilityParams) -> OpeningFit | None:
    """Robust circle fit (eq. 18) of DRF contour points ``(K,)`` mm; None when degenerate."""
    try:
        return fit_opening(np.column_stack([du, dv]), pitch_mm=pitch_mm,
                           loss_scale_mm=params.circle_loss_scale_mm,
                           inlier_mm=params.circle_inlier_mm)
    except ValueError:
        return None

@dataclass(frozen=True)
class Opening:
    """A geometrically valid opening candidate: component, DRF descriptor, fit, edge contact.

    ``aspect`` is the ratio of the footprint's principal standard deviations (>= 1).
    """

    component: Component
    candidate: Candidate
    fit: OpeningFit | None
    touches_map_edge: bool
    aspect: float


@dataclass(frozen=True)
class LocatedFeature:
    """A designed feature with its associated opening (if any) and location failures."""

    feature_id: str
    basic_u_mm: float
    basic_v_mm: float
    opening: Opening | None
    distance_mm: float | None
    failures: frozenset[str]


def _is_exterior(
    seg: Segmentation,
    comp: Component,
    scan: Grid,
    frame: DatumFrame,
    region: RegionGeometry,
    tolerance_mm: float,
) -> bool:
    """True when the component reaches outside the face: the table ring, not an opening."""
    u, v = scan.u_coords(), scan.v_coords()
    lo, hi_u, hi_v = -tolerance_mm, region.size_u_mm + tolerance_mm, region.size_v_mm + tolerance_mm
    (mid_u, mid_v), reach = region.center_mm, region.radius_mm + tolerance_mm

    def beyond(pu: np.ndarray, pv: np.ndarray) -> np.ndarray:
        if region.circular:
            return np.hypot(pu - mid_u, pv - mid_v) > reach
        return (pu < lo) | (pu > hi_u) | (pv < lo) | (pv > hi_v)

    corner_u = np.array([u[comp.col_start], u[comp.col_stop - 1]])[None, :]
    corner_v = np.array([v[comp.row_start], v[comp.row_stop - 1]])[:, None]
    # The face is convex: a component whose bounding box corners are on it lies on it.
    if not beyond(*frame.to_drf(corner_u, corner_v)).any():
        return False

    def outside(rows: np.ndarray, cols: np.ndarray) -> bool:
        return bool(np.any(beyond(*frame.to_drf(u[cols], v[rows]))))

    # The table ring reaches the window border far outside the face: its border pixels decide
    # without visiting the whole component.
    labels = seg.labels
    nv, nu = labels.shape
    last_row, last_col = np.full(nu, nv - 1), np.full(nv, nu - 1)
    border_rows = np.concatenate([np.zeros(nu, int), last_row, np.arange(nv), np.arange(nv)])
    border_cols = np.concatenate([np.arange(nu), np.arange(nu), np.zeros(nv, int), last_col])
    on_border = labels[border_rows, border_cols] == comp.label
    if on_border.any() and outside(border_rows[on_border], border_cols[on_border]):
        return True
    return outside(*component_pixels(seg, comp))


def find_openings(
    scan: Grid,
    seg: Segmentation,
    raised: np.ndarray,
    frame: DatumFrame,
    region: RegionGeometry,
    params: AdmissibilityParams,
) -> tuple[Opening, ...]:
    """Type every interior non-host component and fit the circular ones (eq. 18).

    ``raised`` is the ``(Nv, Nu)`` bool mask of samples above the host band.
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
        pu, pv = frame.to_drf(u[cols], v[rows])
        _, sd_major, sd_minor = principal_axes(pu, pv)
        aspect = sd_major / sd_minor if sd_minor > 0.0 else math.inf
        if raised[rows, cols].mean() > 0.5:
            ftype = PROTRUSION
        elif aspect >= params.min_groove_aspect:
            ftype = GROOVE
        else:
            ftype = CIRCULAR_OPENING
        fit: OpeningFit | None = None
        if ftype == CIRCULAR_OPENING:
            points = contour_points(seg, comp, u, v)
            du, dv = frame.to_drf(points[:, 0], points[:, 1])
            if len(points) >= max(params.min_feature_samples, 3):
                fit = fit_contour(du, dv, pitch, params)
        if fit is not None:
            centre = (fit.circle.center_u_mm, fit.circle.center_v_mm)
        else:
            centre = (float(pu.mean()), float(pv.mean()))
        openings.append(
            Opening(
                component=comp,
                candidate=Candidate(ftype, float(centre[0]), float(centre[1])),
                fit=fit,
                touches_map_edge=comp.touches(scan.shape, margin_px),
                aspect=float(aspect),
            )
        )
    return tuple(openings)


def footprint_truncated(
    scan: Grid,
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


def domain_truncated(scan: Grid, frame: DatumFrame, box: Box, within: Keepout | None) -> bool:
    """True when the DRF domain ``box`` (clipped to the disc ``within``) is cut by the map edge.

    The clipped domain is inside the map when either the box or the disc is; a disc's scan
    footprint lies within its radius of its centre (the scan sees plane lengths foreshortened).
    """
    half_u, half_v = 0.5 * (box[1] - box[0]), 0.5 * (box[3] - box[2])
    centre_u, centre_v = 0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3])
    if not footprint_truncated(scan, frame, centre_u, centre_v, half_u, half_v, 0.0):
        return False
    if within is None:
        return True
    su, sv = frame.from_drf(np.asarray(within.center_u_mm), np.asarray(within.center_v_mm))
    u, v, r = scan.u_coords(), scan.v_coords(), within.reach_mm
    return bool(float(su) - r < u[0] or float(su) + r > u[-1]
                or float(sv) - r < v[0] or float(sv) + r > v[-1])


def locate_circular(
    feature_id: str,
    center_u_mm: float,
    center_v_mm: float,
    radius_mm: float,
    openings: tuple[Opening, ...],
    scan: Grid,
    frame: DatumFrame,
    params: AdmissibilityParams,
) -> LocatedFeature:
    """Associate a hole or counterbore (basic centre, outer radius) with an opening (eq. 17)."""
    result = associate(
        center_u_mm,
        center_v_mm,
        CIRCULAR_OPENING,
        [o.candidate for o in openings],
        params.association_radius_mm,
    )
    failures = set(result.failures)
    # An ambiguous association selects nothing: no value may be attributed to either candidate.
    chosen = result.index if not result.failures else None
    opening = openings[chosen] if chosen is not None else None
    reach = radius_mm + params.association_radius_mm
    if footprint_truncated(
        scan, frame, center_u_mm, center_v_mm, reach, reach, params.boundary_margin_mm
    ):
        failures.add(F.BOUNDARY_CONTACT)
    if opening is not None and opening.touches_map_edge:
        failures.add(F.BOUNDARY_CONTACT)
    return LocatedFeature(
        feature_id, center_u_mm, center_v_mm, opening, result.distance_mm, frozenset(failures)
    )


def groove_neighbourhood(groove: GrooveGeometry, params: AdmissibilityParams) -> Keepout:
    """``N_r`` of a groove: its basic footprint grown by ``association_radius_mm``."""
    grow = params.association_radius_mm
    return Keepout(
        groove.center_u_mm,
        groove.center_v_mm,
        0.5 * groove.length_mm + grow,
        0.5 * groove.width_mm + grow,
        math.radians(groove.angle_deg),
        round=False,
    )


def locate_groove(
    groove: GrooveGeometry,
    openings: tuple[Opening, ...],
    scan: Grid,
    frame: DatumFrame,
    params: AdmissibilityParams,
) -> LocatedFeature:
    """Associate a groove with the one groove candidate inside its ``N_r`` (eq. 17).

    Every non-protrusion piece whose centre lies in ``N_r`` counts: several pieces, or one
    that is not elongated, mean the footprint is not one connected component there.
    """
    hood = groove_neighbourhood(groove, params)
    pieces = [
        o
        for o in openings
        if o.candidate.ftype != PROTRUSION
        and bool(
            hood.contains(np.asarray(o.candidate.center_u_mm), np.asarray(o.candidate.center_v_mm))
        )
    ]
    failures: set[str] = set()
    opening = None
    distance = None
    if not pieces:
        failures.add(F.NO_CANDIDATE)
    elif len(pieces) > 1 or pieces[0].candidate.ftype != GROOVE:
        failures.add(F.GROOVE_TRUNCATED)
    else:
        opening = pieces[0]
        distance = math.hypot(
            opening.candidate.center_u_mm - groove.center_u_mm,
            opening.candidate.center_v_mm - groove.center_v_mm,
        )
        if opening.touches_map_edge:
            failures.update({F.GROOVE_TRUNCATED, F.BOUNDARY_CONTACT})
    angle = math.radians(groove.angle_deg)
    reach_u = abs(math.cos(angle)) * hood.half_u_mm + abs(math.sin(angle)) * hood.half_v_mm
    reach_v = abs(math.sin(angle)) * hood.half_u_mm + abs(math.cos(angle)) * hood.half_v_mm
    if footprint_truncated(
        scan,
        frame,
        groove.center_u_mm,
        groove.center_v_mm,
        reach_u,
        reach_v,
        params.boundary_margin_mm,
    ):
        failures.add(F.BOUNDARY_CONTACT)
    return LocatedFeature(
        groove.feature_id,
        groove.center_u_mm,
        groove.center_v_mm,
        opening,
        distance,
        frozenset(failures),
    )
