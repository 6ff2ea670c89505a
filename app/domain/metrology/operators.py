"""Operator library ``h_type(r)`` (the paper's measurement operator; eqs. 18–19).

Operators act on calibrated samples already expressed in a DRF and return frozen results; they
never see tolerances.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology.fit import CircleFit, fit_circle, fit_plane

_PLANE_FIT_SAMPLES = 200_000
_TAIL_SUBSAMPLE = 16


@dataclass(frozen=True)
class OpeningFit:
    """Circle fitted to an opening contour (eq. 18) with its angular support statistics."""

    circle: CircleFit
    n_points: int
    arc_coverage: float
    max_gap_deg: float


@dataclass(frozen=True)
class DepthResult:
    """Recess depth (eq. 19): median host-to-floor separation and the floor spread, mm."""

    depth_mm: float
    mad_mm: float
    n_samples: int


@dataclass(frozen=True)
class FlatnessResult:
    """Robust peak-to-valley band of host residuals about their least-squares plane, mm."""

    flatness_mm: float
    rms_mm: float
    n_samples: int


def _order_statistics(x: np.ndarray, ks: tuple[int, int], lower: bool) -> tuple[float, float]:
    """The ``ks`` order statistics of ``x`` from one tail, partitioning only that tail.

    A threshold from an even subsample brackets the tail; when the bracket holds enough values
    the answer is exact (it holds the ``k``-th smallest iff it holds at least ``k + 1`` values),
    else the whole array is partitioned.
    """
    n = len(x)
    depth = ks[1] if lower else n - 1 - ks[0]
    sub = x[::_TAIL_SUBSAMPLE]
    if depth < n // 8 and len(sub) > 64:
        pick = min(len(sub) - 1, 2 * (depth // _TAIL_SUBSAMPLE) + 8)
        if lower:
            tail = x[x <= np.partition(sub, pick)[pick]]
        else:
            tail = x[x >= np.partition(sub, len(sub) - 1 - pick)[len(sub) - 1 - pick]]
        if len(tail) > depth:
            offset = 0 if lower else n - len(tail)
            local = np.partition(tail, [ks[0] - offset, ks[1] - offset])
            return float(local[ks[0] - offset]), float(local[ks[1] - offset])
    full = np.partition(x, list(ks))
    return float(full[ks[0]]), float(full[ks[1]])


def tail_quantiles(x: np.ndarray, quantile: float) -> tuple[float, float]:
    """``(Q_q, Q_{1-q})`` of ``(K,)`` values, equal to ``np.quantile`` (linear interpolation).

    Only the two tails are partitioned, which matters on millions of host samples.
    """
    x = np.asarray(x, dtype=np.float64).ravel()
    n = len(x)
    if n == 0:
        raise ValueError("tail_quantiles: needs samples")
    out = []
    for q, lower in ((quantile, True), (1.0 - quantile, False)):
        position = q * (n - 1)
        k = int(np.floor(position))
        k1 = min(k + 1, n - 1)
        low, high = _order_statistics(x, (k, k1), lower)
        out.append(low + (position - k) * (high - low))
    return out[0], out[1]


def arc_statistics(points: np.ndarray, circle: CircleFit, pitch_mm: float) -> tuple[float, float]:
    """Arc coverage (fraction of angular bins holding a radial inlier) and largest gap (deg).

    ``points`` are the ``(N, 2)`` contour points (mm) the circle was fitted to. Bins are as fine
    as 1° but no finer than two pixel pitches of arc, so a fully seen contour fills every bin.
    """
    inliers = points[circle.inliers]
    if len(inliers) == 0:
        return 0.0, 360.0
    angles = np.arctan2(inliers[:, 1] - circle.center_v_mm, inliers[:, 0] - circle.center_u_mm)
    circumference = 2.0 * np.pi * circle.radius_mm
    n_bins = int(np.clip(circumference / (2.0 * pitch_mm), 8, 360))
    bins = np.floor((angles + np.pi) / (2.0 * np.pi) * n_bins).astype(int) % n_bins
    coverage = len(np.unique(bins)) / n_bins
    ordered = np.sort(angles)
    gaps = np.diff(np.concatenate([ordered, ordered[:1] + 2.0 * np.pi]))
    return float(coverage), float(np.degrees(gaps.max()))


def fit_opening(
    points: np.ndarray, *, pitch_mm: float, loss_scale_mm: float, inlier_mm: float
) -> OpeningFit:
    """Fit an opening contour ((N, 2) DRF mm, N >= 3) and measure its angular support (eq. 18)."""
    circle = fit_circle(points, loss_scale_mm=loss_scale_mm, inlier_mm=inlier_mm)
    coverage, gap = arc_statistics(points, circle, pitch_mm)
    return OpeningFit(circle=circle, n_points=len(points), arc_coverage=coverage, max_gap_deg=gap)


def true_position(
    center_u_mm: float, center_v_mm: float, basic_u_mm: float, basic_v_mm: float
) -> float:
    """Projected true position: twice the DRF-plane distance fitted → basic centre, mm."""
    return 2.0 * float(np.hypot(center_u_mm - basic_u_mm, center_v_mm - basic_v_mm))


def recess_depth(separation_mm: np.ndarray) -> DepthResult:
    """Eq. 19: ``Q_0.50`` of host-plane minus floor heights ``(K,)`` (mm, normal distances)."""
    separation_mm = np.asarray(separation_mm, dtype=np.float64).ravel()
    if len(separation_mm) == 0 or not np.all(np.isfinite(separation_mm)):
        raise ValueError("recess_depth: needs finite floor samples")
    median = float(np.median(separation_mm))
    mad = float(np.median(np.abs(separation_mm - median)))
    return DepthResult(depth_mm=median, mad_mm=mad, n_samples=len(separation_mm))


def flatness_band(
    u_mm: np.ndarray, v_mm: np.ndarray, w_mm: np.ndarray, quantile: float
) -> FlatnessResult:
    """Robust flatness: ``Q_{1-q} - Q_q`` of residuals of ``(K,)`` samples about their LS plane.

    The plane is fitted on an even stride of at most ``_PLANE_FIT_SAMPLES`` samples (the
    samples are already tilt-free, so this costs nothing in accuracy); the band uses them all.
    An operational measure (not ISO minimum zone), paper §Operator Library.
    """
    if not 0.0 <= quantile < 0.5:
        raise ValueError("flatness_band: quantile must lie in [0, 0.5)")
    u, v, w = (np.asarray(x, dtype=np.float64).ravel() for x in (u_mm, v_mm, w_mm))
    stride = max(1, len(u) // _PLANE_FIT_SAMPLES)
    plane = fit_plane(u[::stride], v[::stride], w[::stride])
    residual = (w - plane.evaluate(u, v)) * plane.normal_w
    low, high = tail_quantiles(residual, quantile)
    return FlatnessResult(
        flatness_mm=float(high - low),
        rms_mm=float(np.sqrt(np.mean(residual * residual))),
        n_samples=len(residual),
    )


def principal_axes(u_mm: np.ndarray, v_mm: np.ndarray) -> tuple[float, float, float]:
    """Principal axes of a footprint's ``(K,)`` sample positions (DRF mm).

    Returns the major-axis angle from +u (rad, in ``(-pi/2, pi/2]``) and the standard
    deviations along the major and minor axes (mm).
    """
    u, v = np.asarray(u_mm, dtype=np.float64), np.asarray(v_mm, dtype=np.float64)
    if len(u) < 2:
        return 0.0, 0.0, 0.0
    du, dv = u - u.mean(), v - v.mean()
    suu, svv, suv = float(du @ du) / len(u), float(dv @ dv) / len(u), float(du @ dv) / len(u)
    angle = 0.5 * float(np.arctan2(2.0 * suv, suu - svv))
    spread = float(np.hypot(0.5 * (suu - svv), suv))
    mean = 0.5 * (suu + svv)
    if angle <= -0.5 * np.pi:
        angle += np.pi
    return angle, float(np.sqrt(mean + spread)), float(np.sqrt(max(mean - spread, 0.0)))


def quantile_extent(x_mm: np.ndarray, quantile: float) -> tuple[float, float]:
    """Support ``[a, b]`` of ``(K,)`` samples uniform along an axis, from two quantiles (mm).

    ``Q_q = a + q (b - a)`` and ``Q_{1-q} = b - q (b - a)`` for a uniform density, so trimming
    ``q`` of each tail (robust to stray pixels) costs no bias on a rectangular footprint.
    """
    if not 0.0 <= quantile < 0.5:
        raise ValueError("quantile_extent: quantile must lie in [0, 0.5)")
    x = np.asarray(x_mm, dtype=np.float64).ravel()
    if len(x) == 0:
        raise ValueError("quantile_extent: needs samples")
    low, high = np.quantile(x, [quantile, 1.0 - quantile])
    length = float(high - low) / (1.0 - 2.0 * quantile)
    start = float(low) - quantile * length
    return start, start + length


def coaxiality(outer_u_mm: float, outer_v_mm: float, inner_u_mm: float, inner_v_mm: float) -> float:
    """Projected coaxiality: twice the DRF-plane distance between the two fitted centres, mm."""
    return 2.0 * float(np.hypot(outer_u_mm - inner_u_mm, outer_v_mm - inner_v_mm))


def height_band(w_mm: np.ndarray, quantile: float) -> float:
    """Robust peak-to-valley ``Q_{1-q} - Q_q`` of ``(K,)`` heights (mm), no plane removed.

    Groove-floor parallelism: the floor's heights relative to the host plane (datum A).
    """
    if not 0.0 <= quantile < 0.5:
        raise ValueError("height_band: quantile must lie in [0, 0.5)")
    w = np.asarray(w_mm, dtype=np.float64).ravel()
    if len(w) == 0:
        raise ValueError("height_band: needs samples")
    low, high = tail_quantiles(w, quantile)
    return float(high - low)


def step_height(host_w_mm: np.ndarray, tread_w_mm: np.ndarray) -> float:
    """Step height: ``|Q_0.50(host) - Q_0.50(tread)|`` of two support regions' heights (mm)."""
    host, tread = np.asarray(host_w_mm).ravel(), np.asarray(tread_w_mm).ravel()
    if len(host) == 0 or len(tread) == 0:
        raise ValueError("step_height: needs samples on both support regions")
    return abs(float(np.median(host)) - float(np.median(tread)))


def robust_max_depth(depth_mm: np.ndarray) -> float:
    """Largest depth held by a whole 3 × 3 patch: ``max`` of the 3 × 3 grey erosion, >= 0 (mm).

    ``depth_mm`` ``(Nv, Nu)`` is the depth below the host plane, ``-inf`` where a sample is not
    eligible (missing, designed feature, edge band), so a patch touching one is ignored. A
    single spike or dropout cannot set the value; on an undented face it is the deepest level
    the noise reaches over a whole patch (about one noise sigma), never negative.
    """
    d = np.asarray(depth_mm)
    if d.ndim != 2 or d.shape[0] < 3 or d.shape[1] < 3:
        return 0.0
    rows = np.minimum(np.minimum(d[:-2], d[1:-1]), d[2:])
    patch = np.minimum(np.minimum(rows[:, :-2], rows[:, 1:-1]), rows[:, 2:])
    deepest = float(patch.max())
    return max(deepest, 0.0) if np.isfinite(deepest) else 0.0
