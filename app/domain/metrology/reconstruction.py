"""Calibrated geometric reconstruction: robust host plane, tilt removal, height populations.

Paper §Calibrated Geometric Reconstruction: a RANSAC plane is fitted to spatially distributed
support samples, refitted by least squares on its inliers and subtracted from the valid cells;
missing returns stay undefined. The residual map separates the host population from recessed
and raised samples.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology.fit import PlaneCoefficients, fit_plane
from app.domain.metrology.scan import HeightMap

_RANSAC_SEED = 0x5EED
_RANSAC_ITERATIONS = 128
_RANSAC_SAMPLES = 40_000


@dataclass(frozen=True)
class HostPlane:
    """Fitted host plane (datum A) and its support statistics; ``coefficients`` None if unfit."""

    coefficients: PlaneCoefficients | None
    n_inliers: int
    rms_mm: float
    spread_u_fraction: float
    spread_v_fraction: float


@dataclass(frozen=True)
class PlaneChart:
    """Affine map from scan (u, v) to in-plane coordinates (s, t) of the host plane, mm.

    Lifting ``(u, v)`` onto ``w = a u + b v + c`` and expressing the point in the orthonormal
    in-plane basis ``e1 ~ (1, 0, a)``, ``e2 = n x e1`` gives the upper-triangular map
    ``s = m00 u + m01 v``, ``t = m11 v``: exact lengths on a tilted host.
    """

    m00: float = 1.0
    m01: float = 0.0
    m11: float = 1.0

    @classmethod
    def of(cls, plane: PlaneCoefficients | None) -> PlaneChart:
        """Chart of a fitted plane (identity when there is none)."""
        if plane is None:
            return cls()
        a, b = plane.a, plane.b
        k1 = float(np.sqrt(1.0 + a * a))
        kn = float(np.sqrt(1.0 + a * a + b * b))
        return cls(m00=k1, m01=a * b / k1, m11=kn / k1)

    def to_plane(self, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Scan (u, v) → in-plane (s, t), broadcast arrays in mm."""
        return self.m00 * u + self.m01 * v, self.m11 * v

    def from_plane(self, s: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """In-plane (s, t) → scan (u, v), broadcast arrays in mm."""
        v = t / self.m11
        return (s - self.m01 * v) / self.m00, v


@dataclass(frozen=True, eq=False)
class HeightPopulations:
    """Tilt-removed map: vertical residual ``(Nv, Nu)`` mm (NaN if invalid) and class masks."""

    residual: np.ndarray
    valid: np.ndarray
    host: np.ndarray
    recessed: np.ndarray
    raised: np.ndarray


def _ransac(u: np.ndarray, v: np.ndarray, w: np.ndarray, inlier_mm: float) -> np.ndarray:
    """Inlier mask of the best of a fixed number of 3-point planes (seeded, deterministic)."""
    rng = np.random.default_rng(_RANSAC_SEED)
    picks = rng.integers(0, len(u), size=(_RANSAC_ITERATIONS, 3))
    p = np.stack([u[picks], v[picks], w[picks]], axis=-1)
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    usable = np.abs(normals[:, 2]) > 1e-9 * np.linalg.norm(normals, axis=1) + 1e-15
    best = np.zeros(len(u), dtype=bool)
    for index in np.flatnonzero(usable):
        nu, nv, nw = normals[index]
        a, b = -nu / nw, -nv / nw
        c = p[index, 0, 2] - a * p[index, 0, 0] - b * p[index, 0, 1]
        inliers = np.abs(w - (a * u + b * v + c)) <= inlier_mm
        if inliers.sum() > best.sum():
            best = inliers
    return best


def fit_host_plane(
    scan: HeightMap, *, inlier_mm: float, size_u_mm: float, size_v_mm: float
) -> HostPlane:
    """RANSAC host plane on a spatially uniform subsample of valid samples, refitted on inliers.

    ``inlier_mm`` is the absolute residual band of the host; the spread fractions are the
    1–99 % inlier extents over the face size ``size_u_mm`` × ``size_v_mm``.
    """
    nv, nu = scan.shape
    stride = max(1, int(np.ceil(np.sqrt(nv * nu / _RANSAC_SAMPLES))))
    sub_w = scan.height[::stride, ::stride]
    sub_u, sub_v = np.meshgrid(scan.u_coords()[::stride], scan.v_coords()[::stride])
    keep = np.isfinite(sub_w)
    u, v, w = sub_u[keep], sub_v[keep], sub_w[keep]
    if len(u) < 3:
        return HostPlane(None, 0, float("inf"), 0.0, 0.0)
    inliers = _ransac(u, v, w, inlier_mm)
    if inliers.sum() < 3:
        return HostPlane(None, 0, float("inf"), 0.0, 0.0)
    plane = fit_plane(u[inliers], v[inliers], w[inliers])
    for _ in range(2):
        inliers = np.abs(w - plane.evaluate(u, v)) <= inlier_mm
        if inliers.sum() < 3:
            return HostPlane(None, 0, float("inf"), 0.0, 0.0)
        plane = fit_plane(u[inliers], v[inliers], w[inliers])
    residual = scan.height - plane.evaluate(scan.u_coords()[None, :], scan.v_coords()[:, None])
    full = np.abs(np.nan_to_num(residual, nan=np.inf)) <= inlier_mm
    n_full = int(full.sum())
    rms = float(np.sqrt(np.mean(residual[full] ** 2))) * plane.normal_w if n_full else float("inf")
    iu, iv = u[inliers], v[inliers]
    spread_u = float(np.subtract(*np.percentile(iu, [99, 1]))) / size_u_mm
    spread_v = float(np.subtract(*np.percentile(iv, [99, 1]))) / size_v_mm
    return HostPlane(plane, n_full, rms, spread_u, spread_v)


def separate_populations(
    scan: HeightMap, plane: PlaneCoefficients | None, host_band_mm: float
) -> HeightPopulations:
    """Subtract the host plane from the valid cells and split host / recessed / raised samples."""
    valid = np.isfinite(scan.height)
    if plane is None:
        residual = np.full(scan.shape, np.nan)
    else:
        u, v = scan.u_coords()[None, :], scan.v_coords()[:, None]
        residual = scan.height - plane.evaluate(u, v)
    filled = np.nan_to_num(residual, nan=0.0)
    known = valid & np.isfinite(residual)
    host = known & (np.abs(filled) <= host_band_mm)
    recessed = known & (filled < -host_band_mm)
    raised = known & (filled > host_band_mm)
    return HeightPopulations(
        residual=residual, valid=valid, host=host, recessed=recessed, raised=raised
    )
