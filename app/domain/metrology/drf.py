"""Datum reference frame construction, paper eq. 16 (3-2-1: plane A, edge B, edge C).

This module frames rectangular faces; a circular face (plane | axis | feature) is framed by
:mod:`app.domain.metrology.drf_axis` into the same :class:`DatumFrame`.

Primary A is the fitted host plane: it supplies the normal and the in-plane chart. Secondary B
is the face edge nominally at v = 0, found where the host surface drops off towards the table;
its fitted direction fixes the u axis. Tertiary C is the edge nominally at u = 0; its
intersection with B fixes the origin. With a step, both edges are searched along the host
region only (the lower tread drops off elsewhere), and their spread is judged against it. Edge
samples sit midway between the last non-host and the first host pixel of each column (B) or row
(C) — at the mean of the two rows' sweep coordinates — within ``datum_search_mm`` of the
nominal edge and ``datum_inset_mm`` away from the corners.

Accuracy limit: the drop to the table is binary in the height map, so every edge sample is
quantised to ±pitch/2. When the part's yaw makes an edge cross several pixel rows the line fit
averages this away; a grid-aligned edge (|yaw| below ~pitch / edge length) is known only to
±pitch/2 in offset and ±pitch/length in angle, which bounds true-position accuracy (about
±20 µm at 25 µm pitch). ``b_levels`` / ``c_levels`` report the distinct pixel rows / columns.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from app.domain.metrology import failures as F
from app.domain.metrology.fit import LineFit, fit_line
from app.domain.metrology.model import AdmissibilityParams, RegionGeometry
from app.domain.metrology.reconstruction import PlaneChart
from app.domain.metrology.window import Grid

_QUANTISATION_BAND = 0.6


@dataclass(frozen=True)
class DatumFrame:
    """Rigid in-plane frame on chart ``chart``: DRF (u, v) = rotate(x - origin) by -yaw.

    ``clocked`` is False when no tertiary datum fixed the rotation (a circular face without a
    clocking feature keeps the commanded one): no requirement referencing C can use the frame.
    ``fallback`` is the trusted part of an invalid frame (a fitted axis with the clocking found,
    else the commanded one), used only to locate evidence; None means the commanded placement.
    """

    chart: PlaneChart
    origin_s_mm: float
    origin_t_mm: float
    yaw_rad: float
    valid: bool
    failures: tuple[str, ...] = ()
    diagnostics: Mapping[str, float] = field(default_factory=dict)
    clocked: bool = True
    fallback: DatumFrame | None = None

    def to_drf(self, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Scan-frame (u, v) mm → DRF (u, v) mm (broadcast arrays), eq. 16."""
        s, t = self.chart.to_plane(u, v)
        ds, dt = s - self.origin_s_mm, t - self.origin_t_mm
        c, k = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        return c * ds + k * dt, -k * ds + c * dt

    def from_drf(self, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """DRF (u, v) mm → scan-frame (u, v) mm (broadcast arrays)."""
        c, k = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        s = self.origin_s_mm + c * u - k * v
        t = self.origin_t_mm + k * u + c * v
        return self.chart.from_plane(s, t)

    def affine(self) -> np.ndarray:
        """``(2, 3)`` matrix ``M`` with DRF ``(u, v) = M @ (u_scan, v_scan, 1)`` (eq. 16)."""
        c, k = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        m00, m01, m11 = self.chart.m00, self.chart.m01, self.chart.m11
        s0, t0 = self.origin_s_mm, self.origin_t_mm
        return np.array(
            [
                [c * m00, c * m01 + k * m11, -(c * s0 + k * t0)],
                [-k * m00, -k * m01 + c * m11, k * s0 - c * t0],
            ]
        )

    def summary(self) -> dict[str, float]:
        """JSON-safe description: origin and yaw in the scan frame, validity and residuals."""
        origin_u, origin_v = self.chart.from_plane(
            np.asarray(self.origin_s_mm), np.asarray(self.origin_t_mm)
        )
        return {
            "origin_u_mm": float(origin_u),
            "origin_v_mm": float(origin_v),
            "yaw_rad": self.yaw_rad,
            "valid": 1.0 if self.valid else 0.0,
            **self.diagnostics,
        }


def nominal_frame(chart: PlaneChart) -> DatumFrame:
    """The commanded placement taken as the frame; used only to locate evidence when invalid."""
    return DatumFrame(chart=chart, origin_s_mm=0.0, origin_t_mm=0.0, yaw_rad=0.0, valid=False)


def evidence_frame(drf: DatumFrame) -> DatumFrame:
    """The frame evidence is located in: the DRF if valid, else its fallback or the commanded."""
    if drf.valid:
        return drf
    return drf.fallback if drf.fallback is not None else nominal_frame(drf.chart)


@dataclass(frozen=True, eq=False)
class _EdgeSamples:
    points: np.ndarray
    truncated: bool
    levels: int = 0


def _first_host(mask: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    first = np.argmax(mask, axis=axis)
    return first, mask.any(axis=axis) & (first > 0)


def _edge_b(
    scan: Grid, host: np.ndarray, region: RegionGeometry, p: AdmissibilityParams
) -> _EdgeSamples:
    u, v = scan.u_coords(), scan.v_coords()
    rows = np.flatnonzero(np.abs(v) <= p.datum_search_mm)
    cols = np.flatnonzero((u >= p.datum_inset_mm) & (u <= region.host_size_u_mm - p.datum_inset_mm))
    if len(rows) < 2 or len(cols) == 0:
        return _EdgeSamples(np.empty((0, 2)), truncated=True)
    band = host[rows[0] : rows[-1] + 1][:, cols]
    first, ok = _first_host(band, axis=0)
    truncated = rows[0] == 0 and v[0] > -p.datum_search_mm and bool(band[0].mean() > 0.5)
    index = rows[0] + first[ok]
    edge_v = 0.5 * (v[index - 1] + v[index])
    levels = len(np.unique(first[ok]))
    return _EdgeSamples(np.column_stack([u[cols[ok]], edge_v]), truncated, levels)


def _edge_c(
    scan: Grid, host: np.ndarray, region: RegionGeometry, p: AdmissibilityParams
) -> _EdgeSamples:
    u, v = scan.u_coords(), scan.v_coords()
    cols = np.flatnonzero(np.abs(u) <= p.datum_search_mm)
    rows = np.flatnonzero((v >= p.datum_inset_mm) & (v <= region.host_size_v_mm - p.datum_inset_mm))
    if len(cols) < 2 or len(rows) == 0:
        return _EdgeSamples(np.empty((0, 2)), truncated=True)
    band = host[rows][:, cols[0] : cols[-1] + 1]
    first, ok = _first_host(band, axis=1)
    truncated = cols[0] == 0 and u[0] > -p.datum_search_mm and bool(band[:, 0].mean() > 0.5)
    index = cols[0] + first[ok]
    edge_u = 0.5 * (u[index - 1] + u[index])
    levels = len(np.unique(first[ok]))
    return _EdgeSamples(np.column_stack([edge_u, v[rows[ok]]]), truncated, levels)


def _fit_datum_line(
    name: str,
    samples: _EdgeSamples,
    chart: PlaneChart,
    span_mm: float,
    pitch_mm: float,
    p: AdmissibilityParams,
    diagnostics: dict[str, float],
    problems: set[str],
) -> LineFit | None:
    diagnostics[f"{name}_points"] = float(len(samples.points))
    # Few distinct pixel rows along an edge (near-zero yaw) leave its offset and angle known only
    # to the sampling quantum: the dominant true-position uncertainty.
    diagnostics[f"{name}_levels"] = float(samples.levels)
    if samples.truncated:
        problems.update({F.DRF_INVALID, F.BOUNDARY_CONTACT})
    if len(samples.points) < max(p.min_datum_points, 2):
        problems.add(F.DRF_INVALID)
        return None
    s, t = chart.to_plane(samples.points[:, 0], samples.points[:, 1])
    # Binary edge samples are quantised to ±pitch/2 about the true edge (eq. 16 inputs).
    line = fit_line(np.column_stack([s, t]), band_mm=_QUANTISATION_BAND * pitch_mm)
    along = (np.column_stack([s, t]) - line.point) @ line.direction
    spread = float(np.ptp(along[line.inliers])) / span_mm
    diagnostics[f"{name}_rms_mm"] = line.rms_mm
    diagnostics[f"{name}_spread_fraction"] = spread
    if line.rms_mm > p.max_datum_line_rms_mm or spread < p.min_datum_spread_fraction:
        problems.add(F.DRF_INVALID)
    if int(line.inliers.sum()) < p.min_datum_points:
        problems.add(F.DRF_INVALID)
    return line


def build_drf(
    scan: Grid,
    host: np.ndarray,
    region: RegionGeometry,
    chart: PlaneChart,
    params: AdmissibilityParams,
) -> DatumFrame:
    """Construct and validate the A|B|C frame from the ``(Nv, Nu)`` host mask (eq. 16)."""
    diagnostics: dict[str, float] = {}
    problems: set[str] = set()
    pitch = min(scan.meta.pitch_u_mm, scan.meta.pitch_v_mm)
    line_b = _fit_datum_line(
        "b",
        _edge_b(scan, host, region, params),
        chart,
        region.host_size_u_mm,
        pitch,
        params,
        diagnostics,
        problems,
    )
    line_c = _fit_datum_line(
        "c",
        _edge_c(scan, host, region, params),
        chart,
        region.host_size_v_mm,
        pitch,
        params,
        diagnostics,
        problems,
    )
    if line_b is None or line_c is None:
        return DatumFrame(chart, 0.0, 0.0, 0.0, False, F.ordered(problems), diagnostics)
    d_b = line_b.direction * np.sign(line_b.direction[0] or 1.0)
    d_c = line_c.direction * np.sign(line_c.direction[1] or 1.0)
    squareness = float(np.arcsin(min(1.0, abs(float(d_b @ d_c)))))
    diagnostics["perpendicularity_rad"] = squareness
    if squareness > params.max_datum_perpendicularity_rad:
        problems.add(F.DRF_INVALID)
    # Origin: B ∩ C, i.e. p_b + x d_b = p_c + y d_c.
    system = np.column_stack([d_b, -d_c])
    x, _ = np.linalg.solve(system, line_c.point - line_b.point)
    origin = line_b.point + x * d_b
    yaw = float(np.arctan2(d_b[1], d_b[0]))
    return DatumFrame(
        chart=chart,
        origin_s_mm=float(origin[0]),
        origin_t_mm=float(origin[1]),
        yaw_rad=yaw,
        valid=not problems,
        failures=F.ordered(problems),
        diagnostics=diagnostics,
    )
