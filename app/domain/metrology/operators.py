"""Operator library ``h_type(r)`` (the paper's measurement operator; eqs. 18–19).

Operators act on calibrated samples already expressed in a DRF and return frozen results; they
never see tolerances.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.domain.metrology.fit import CircleFit, fit_circle, fit_plane

_PLANE_FIT_SAMPLES = 200_000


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
    low, high = np.quantile(residual, [quantile, 1.0 - quantile])
    return FlatnessResult(
        flatness_mm=float(high - low),
        rms_mm=float(np.sqrt(np.mean(residual * residual))),
        n_samples=len(residual),
    )
