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
from app.domain.metrology.window import Grid

_RANSAC_SEED = 0x5EED
_RANSAC_ITERATIONS = 128
_RANSAC_SAMPLES = 40_000
_RANSAC_SCORE_SAMPLES = 5_000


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
    """Inlier mask of the best of a fixed number of 3-point planes (seeded, deterministic).

    Hypotheses are scored together on an even subset of at most ``_RANSAC_SCORE_SAMPLES``
    samples (a ``(hypotheses, samples)`` residual matrix); the winner's inliers are then taken
    over all samples.
    """
    rng = np.random.default_rng(_RANSAC_SEED)
    picks = rng.integers(0, len(u), size=(_RANSAC_ITERATIONS, 3))
    p = np.stack([u[picks], v[picks], w[picks]], axis=-1)
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    usable = np.abs(normals[:, 2]) > 1e-9 * np.linalg.norm(normals, axis=1) + 1e-15
    if not usable.any():
        return np.zeros(len(u), dtype=bool)
    n = normals[usable]
    a, b = -n[:, 0] / n[:, 2], -n[:, 1] / n[:, 2]
    c = p[usable, 0, 2] - a * p[usable, 0, 0] - b * p[usable, 0, 1]
    stride = max(1, len(u) // _RANSAC_SCORE_SAMPLES)
    su, sv, sw = u[::stride], v[::stride], w[::stride]
    model = a[:, None] * su[None, :] + b[:, None] * sv[None, :] + c[:, None]
    scores = np.count_nonzero(np.abs(sw[None, :] - model) <= inlier_mm, axis=1)
    best = int(np.argmax(scores))
    return np.abs(w - (a[best] * u + b[best] * v + c[best])) <= inlier_mm


def _refine(
    u: np.ndarray, v: np.ndarray, w: np.ndarray, inlier_mm: float
) -> tuple[PlaneCoefficients, np.ndarray] | None:
    """RANSAC, then two least-squares refits on the inliers of the previous plane."""
    if len(u) < 3:
        return None
    inliers = _ransac(u, v, w, inlier_mm)
    if inliers.sum() < 3:
        return None
    plane = fit_plane(u[inliers], v[inliers], w[inliers])
    for _ in range(2):
        inliers = np.abs(w - plane.evaluate(u, v)) <= inlier_mm
        if inliers.sum() < 3:
            return None
        plane = fit_plane(u[inliers], v[inliers], w[inliers])
    return plane, inliers


def residual_map(grid: Grid, plane: PlaneCoefficients) -> np.ndarray:
    """``(Nv, Nu)`` vertical residual ``w - (a u + b v + c)`` (mm, NaN where invalid)."""
    u, v = grid.u_coords(), grid.v_coords()
    residual = np.subtract(grid.height, (plane.a * u + plane.c)[None, :])
    residual -= (plane.b * v)[:, None]
    return residual


def _plane_statistics(
    residual: np.ndarray,
    plane: PlaneCoefficients,
    inlier_mm: float,
    sample_u: np.ndarray,
    sample_v: np.ndarray,
    size_u_mm: float,
    size_v_mm: float,
) -> HostPlane:
    full = np.abs(residual) <= inlier_mm
    n_full = int(np.count_nonzero(full))
    inside = np.where(full, residual, 0.0).ravel()
    rms = float(np.sqrt(inside @ inside / n_full)) * plane.normal_w if n_full else float("inf")
    spread_u = float(np.subtract(*np.percentile(sample_u, [99, 1]))) / size_u_mm
    spread_v = float(np.subtract(*np.percentile(sample_v, [99, 1]))) / size_v_mm
    return HostPlane(plane, n_full, rms, spread_u, spread_v)


def _samples(grid: Grid, support: np.ndarray | None) -> tuple[np.ndarray, ...]:
    """Valid support samples on an even sub-grid of at most ``_RANSAC_SAMPLES`` points."""
    nv, nu = grid.shape
    count = nv * nu if support is None else max(int(np.count_nonzero(support)), 1)
    stride = max(1, int(np.ceil(np.sqrt(count / _RANSAC_SAMPLES))))
    sub_w = grid.height[::stride, ::stride]
    keep = np.isfinite(sub_w)
    if support is not None:
        keep &= support[::stride, ::stride]
    rows, cols = np.nonzero(keep)
    return grid.u_coords()[::stride][cols], grid.v_coords()[::stride][rows], sub_w[rows, cols]


_NO_PLANE = HostPlane(None, 0, float("inf"), 0.0, 0.0)


def fit_host_plane(
    scan: Grid,
    *,
    inlier_mm: float,
    size_u_mm: float,
    size_v_mm: float,
    support: np.ndarray | None = None,
) -> HostPlane:
    """RANSAC host plane on a spatially uniform subsample of valid samples, refitted on inliers.

    ``support`` ``(Nv, Nu)`` bool restricts the samples to where the host is expected (designed
    features, lower treads and the face edges excluded); None uses every valid sample.
    ``inlier_mm`` is the absolute residual band of the host; the spread fractions are the
    1–99 % inlier extents over the host size ``size_u_mm`` × ``size_v_mm``.
    """
    plane, _ = reconstruct(
        scan,
        inlier_mm=inlier_mm,
        host_band_mm=inlier_mm,
        size_u_mm=size_u_mm,
        size_v_mm=size_v_mm,
        support=support,
    )
    return plane


def reconstruct(
    grid: Grid,
    *,
    inlier_mm: float,
    host_band_mm: float,
    size_u_mm: float,
    size_v_mm: float,
    support: np.ndarray | None = None,
) -> tuple[HostPlane, HeightPopulations]:
    """Host plane (as :func:`fit_host_plane`) and the height populations, one residual pass."""
    u, v, w = _samples(grid, support)
    refined = _refine(u, v, w, inlier_mm)
    if refined is None:
        return _NO_PLANE, separate_populations(grid, None, host_band_mm)
    plane, inliers = refined
    residual = residual_map(grid, plane)
    host = _plane_statistics(
        residual, plane, inlier_mm, u[inliers], v[inliers], size_u_mm, size_v_mm
    )
    return host, _populations(grid, residual, host_band_mm)


def _populations(grid: Grid, residual: np.ndarray, host_band_mm: float) -> HeightPopulations:
    # Comparisons with NaN are False, so invalid samples fall in no population.
    return HeightPopulations(
        residual=residual,
        valid=np.isfinite(grid.height),
        host=np.abs(residual) <= host_band_mm,
        recessed=residual < -host_band_mm,
        raised=residual > host_band_mm,
    )


def separate_populations(
    scan: Grid, plane: PlaneCoefficients | None, host_band_mm: float
) -> HeightPopulations:
    """Subtract the host plane from the valid cells and split host / recessed / raised samples."""
    if plane is None:
        residual = np.full(scan.shape, np.nan)
    else:
        residual = residual_map(scan, plane)
    return _populations(scan, residual, host_band_mm)
