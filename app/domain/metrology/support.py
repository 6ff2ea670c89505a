"""Support regions: where the host, a flatness domain or a step tread is expected on the grid.

A *box* is an axis-aligned rectangle in DRF coordinates (mm); a :class:`Keepout` is a designed
feature's footprint grown by a margin (a disc for holes and counterbores, a rotated rectangle
for grooves). A domain is a box minus keep-outs, rasterised on the scan grid through the frame's
affine map (eq. 16); on a circular face it is also clipped to the face's disc (``within``,
:func:`host_disc`), since the corners of its bounding square are not part of it. The commanded
frame (identity) gives the nominal host footprint used before any fit exists (scan gates, RANSAC
support).

The box is rasterised row by row: in one row the DRF coordinates are affine in u, so the box (and
a disc) is an interval of columns found by ``searchsorted``; only keep-outs are evaluated per
pixel, and only inside their own bounding window.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.domain.metrology.drf import DatumFrame, nominal_frame
from app.domain.metrology.model import RegionGeometry
from app.domain.metrology.reconstruction import PlaneChart
from app.domain.metrology.window import Grid, row_spacing

Box = tuple[float, float, float, float]
_AREA_RASTER_MM = 0.1


@dataclass(frozen=True)
class Keepout:
    """Disc (``round``, radius ``half_u_mm``) or rectangle (half extents, major axis angle)."""

    center_u_mm: float
    center_v_mm: float
    half_u_mm: float
    half_v_mm: float
    angle_rad: float = 0.0
    round: bool = True

    @property
    def reach_mm(self) -> float:
        """Radius of a disc about the centre holding the whole shape."""
        return self.half_u_mm if self.round else math.hypot(self.half_u_mm, self.half_v_mm)

    def contains(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Bool mask of DRF points ``(u, v)`` (broadcast arrays, mm) inside the shape."""
        du, dv = u - self.center_u_mm, v - self.center_v_mm
        if self.round:
            return du * du + dv * dv <= self.half_u_mm * self.half_u_mm
        c, s = math.cos(self.angle_rad), math.sin(self.angle_rad)
        return (np.abs(c * du + s * dv) <= self.half_u_mm) & (
            np.abs(-s * du + c * dv) <= self.half_v_mm
        )


def designed_keepouts(region: RegionGeometry, margin_mm: float) -> list[Keepout]:
    """Every designed opening and groove of ``region`` at its basic location, grown by a margin."""
    out = [
        Keepout(h.center_u_mm, h.center_v_mm, h.radius_mm + margin_mm, 0.0) for h in region.holes
    ]
    out += [
        Keepout(c.center_u_mm, c.center_v_mm, c.outer_radius_mm + margin_mm, 0.0)
        for c in region.counterbores
    ]
    out += [
        Keepout(
            g.center_u_mm,
            g.center_v_mm,
            0.5 * g.length_mm + margin_mm,
            0.5 * g.width_mm + margin_mm,
            math.radians(g.angle_deg),
            round=False,
        )
        for g in region.grooves
    ]
    return out


def host_box(region: RegionGeometry, inset_mm: float) -> Box:
    """The host support region ``[0, host_size]`` shrunk by ``inset_mm`` (u0, u1, v0, v1)."""
    return (inset_mm, region.host_size_u_mm - inset_mm, inset_mm, region.host_size_v_mm - inset_mm)


def host_disc(region: RegionGeometry, inset_mm: float) -> Keepout | None:
    """A circular face's disc shrunk by ``inset_mm`` (DRF); None for a rectangular face."""
    if not region.circular:
        return None
    cu, cv = region.center_mm
    return Keepout(cu, cv, max(region.radius_mm - inset_mm, 0.0), 0.0)


def _interval(a: np.ndarray, b: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """Per row, the u interval with ``lo <= a u + b <= hi`` (``a`` scalar array, ``b`` (Nv,))."""
    if abs(float(a)) < 1e-15:
        inside = (b >= lo) & (b <= hi)
        return np.where(inside, -np.inf, np.inf), np.where(inside, np.inf, -np.inf)
    first, second = (lo - b) / a, (hi - b) / a
    return np.minimum(first, second), np.maximum(first, second)


def box_mask(grid: Grid, frame: DatumFrame, box: Box) -> np.ndarray:
    """``(Nv, Nu)`` bool: grid samples whose DRF coordinates lie in ``box`` (inclusive)."""
    u, v = grid.u_coords(), grid.v_coords()
    m = frame.affine()
    lo1, hi1 = _interval(m[0, 0], m[0, 1] * v + m[0, 2], box[0], box[1])
    lo2, hi2 = _interval(m[1, 0], m[1, 1] * v + m[1, 2], box[2], box[3])
    start = np.searchsorted(u, np.maximum(lo1, lo2), side="left")
    stop = np.searchsorted(u, np.minimum(hi1, hi2), side="right")
    columns = np.arange(len(u))
    return (columns[None, :] >= start[:, None]) & (columns[None, :] < stop[:, None])


def keepout_window(grid: Grid, frame: DatumFrame, keepout: Keepout) -> tuple[slice, slice] | None:
    """Grid window (rows, cols) holding ``keepout``, or None when it misses the grid."""
    u, v = grid.u_coords(), grid.v_coords()
    su, sv = frame.from_drf(np.asarray(keepout.center_u_mm), np.asarray(keepout.center_v_mm))
    # The DRF is near-isometric to the scan frame (tilt well under 0.1 rad): 1 % and two pitches.
    reach = 1.01 * keepout.reach_mm + 2.0 * max(grid.meta.pitch_u_mm, grid.meta.pitch_v_mm)
    c0, c1 = np.searchsorted(u, [float(su) - reach, float(su) + reach])
    r0, r1 = np.searchsorted(v, [float(sv) - reach, float(sv) + reach])
    if c1 <= c0 or r1 <= r0:
        return None
    return slice(int(r0), int(r1)), slice(int(c0), int(c1))


def carve(mask: np.ndarray, grid: Grid, frame: DatumFrame, keepouts: Sequence[Keepout]) -> None:
    """Clear, in place, the samples of the ``(Nv, Nu)`` ``mask`` inside any keep-out."""
    u, v = grid.u_coords(), grid.v_coords()
    for keepout in keepouts:
        window = keepout_window(grid, frame, keepout)
        if window is None:
            continue
        rows, cols = window
        du, dv = frame.to_drf(u[cols][None, :], v[rows][:, None])
        mask[rows, cols] &= ~keepout.contains(du, dv)


def disc_mask(grid: Grid, frame: DatumFrame, disc: Keepout) -> np.ndarray:
    """``(Nv, Nu)`` bool: grid samples whose DRF coordinates lie in the round ``disc``.

    In one row the DRF point is affine in u, ``(p u + q, s u + t)``, so the disc is the
    interval of u between the roots of ``(p u + q)² + (s u + t)² = r²``.
    """
    u, v = grid.u_coords(), grid.v_coords()
    m = frame.affine()
    p, s = float(m[0, 0]), float(m[1, 0])
    q = m[0, 1] * v + m[0, 2] - disc.center_u_mm
    t = m[1, 1] * v + m[1, 2] - disc.center_v_mm
    a = p * p + s * s
    half = p * q + s * t
    discriminant = half * half - a * (q * q + t * t - disc.half_u_mm * disc.half_u_mm)
    root = np.sqrt(np.maximum(discriminant, 0.0))
    lo = np.where(discriminant >= 0.0, (-half - root) / a, np.inf)
    hi = np.where(discriminant >= 0.0, (-half + root) / a, -np.inf)
    start = np.searchsorted(u, lo, side="left")
    stop = np.searchsorted(u, hi, side="right")
    columns = np.arange(len(u))
    return (columns[None, :] >= start[:, None]) & (columns[None, :] < stop[:, None])


def domain_mask(
    grid: Grid,
    frame: DatumFrame,
    box: Box,
    keepouts: Sequence[Keepout],
    within: Keepout | None = None,
) -> np.ndarray:
    """``(Nv, Nu)`` bool: inside ``box`` (and ``within``) and outside every keep-out (DRF)."""
    mask = box_mask(grid, frame, box)
    if within is not None:
        mask &= disc_mask(grid, frame, within)
    carve(mask, grid, frame, keepouts)
    return mask


def domain_area(box: Box, keepouts: Sequence[Keepout], within: Keepout | None = None) -> float:
    """Area (mm²) of ``box`` (and ``within``) minus the keep-outs, rasterised at 0.1 mm (DRF)."""
    step = _AREA_RASTER_MM
    gu = np.arange(box[0] + 0.5 * step, box[1], step)
    gv = np.arange(box[2] + 0.5 * step, box[3], step)
    if len(gu) == 0 or len(gv) == 0:
        return 0.0
    keep = np.ones((len(gv), len(gu)), dtype=bool)
    if within is not None:
        keep &= within.contains(gu[None, :], gv[:, None])
    for k in keepouts:
        cols = slice(*np.searchsorted(gu, [k.center_u_mm - k.reach_mm, k.center_u_mm + k.reach_mm]))
        rows = slice(*np.searchsorted(gv, [k.center_v_mm - k.reach_mm, k.center_v_mm + k.reach_mm]))
        keep[rows, cols] &= ~k.contains(gu[cols][None, :], gv[rows][:, None])
    return float(keep.sum()) * step * step


def host_footprint(grid: Grid, region: RegionGeometry, margin_mm: float) -> np.ndarray:
    """``(Nv, Nu)`` bool: where the host is expected whatever the placement error.

    The nominal host region (a circular face: its disc) shrunk by ``margin_mm`` minus every
    designed feature grown by it, in the commanded scan frame (no fitted geometry is needed, so
    it also works when fits fail).
    """
    return domain_mask(
        grid,
        nominal_frame(PlaneChart()),
        host_box(region, margin_mm),
        designed_keepouts(region, margin_mm),
        host_disc(region, margin_mm),
    )


def sample_area(mask: np.ndarray, grid: Grid, frame: DatumFrame) -> float:
    """In-plane area (mm²) the samples of ``mask`` stand for: per-row spacing × pitch × chart."""
    per_row = np.count_nonzero(mask, axis=1).astype(np.float64)
    return (
        float(per_row @ row_spacing(grid))
        * grid.meta.pitch_u_mm
        * frame.chart.m00
        * (frame.chart.m11)
    )


def ring_fraction(
    grid: Grid, frame: DatumFrame, host: np.ndarray, outer: Keepout, inner: Keepout
) -> float:
    """Fraction of the ring ``outer`` minus ``inner`` (DRF) holding ``host`` samples (0 if empty).

    ``host`` is the ``(Nv, Nu)`` bool mask of valid host-population samples.
    """
    window = keepout_window(grid, frame, outer)
    if window is None:
        return 0.0
    rows, cols = window
    du, dv = frame.to_drf(grid.u_coords()[cols][None, :], grid.v_coords()[rows][:, None])
    ring = outer.contains(du, dv) & ~inner.contains(du, dv)
    n_ring = int(np.count_nonzero(ring))
    return float(np.count_nonzero(ring & host[rows, cols])) / n_ring if n_ring else 0.0
