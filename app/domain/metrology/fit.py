"""Primitive fits: robust geometric circle (eq. 18), robust line, least-squares plane.

Every fit centres and scales its data before solving and rejects degenerate input with a
``ValueError`` that says why.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares


@dataclass(frozen=True, eq=False)
class CircleFit:
    """Fitted circle; ``residuals`` are the radial residuals ``eta_i`` (mm) of every point."""

    center_u_mm: float
    center_v_mm: float
    radius_mm: float
    rms_mm: float
    inlier_fraction: float
    residuals: np.ndarray
    inliers: np.ndarray

    @property
    def diameter_mm(self) -> float:
        """``2 r`` (eq. 18)."""
        return 2.0 * self.radius_mm


@dataclass(frozen=True, eq=False)
class LineFit:
    """Fitted 2-D line ``point + s * direction`` (unit direction); residuals are signed, mm."""

    point: np.ndarray
    direction: np.ndarray
    rms_mm: float
    residuals: np.ndarray
    inliers: np.ndarray


@dataclass(frozen=True)
class PlaneCoefficients:
    """Plane ``w = a u + b v + c`` (mm); ``a`` and ``b`` are slopes (dimensionless)."""

    a: float
    b: float
    c: float

    def evaluate(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Plane height at ``u``, ``v`` (broadcast arrays, mm)."""
        return self.a * u + self.b * v + self.c

    @property
    def normal_w(self) -> float:
        """w component of the unit normal: vertical residual times this is the normal distance."""
        return float(1.0 / np.sqrt(1.0 + self.a * self.a + self.b * self.b))

    @property
    def tilt_rad(self) -> float:
        """Angle between the plane normal and the w axis."""
        return float(np.arctan(np.hypot(self.a, self.b)))


def _check_points(points: np.ndarray, minimum: int, what: str) -> np.ndarray:
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"{what}: points must have shape (N, 2), got {points.shape}")
    if points.shape[0] < minimum:
        raise ValueError(f"{what}: needs at least {minimum} points, got {points.shape[0]}")
    if not np.all(np.isfinite(points)):
        raise ValueError(f"{what}: points must be finite")
    return points


def fit_circle(
    points: np.ndarray, *, loss_scale_mm: float = 0.02, inlier_mm: float = 0.05
) -> CircleFit:
    """Robust geometric circle fit of ``points`` ((N, 2) mm), paper eq. 18.

    Minimises ``sum rho(eta_i)`` with ``eta_i = |p_i - c| - r`` and the soft-L1 loss ``rho``
    whose knee is ``loss_scale_mm``, starting from the algebraic (Kasa) solution, then refits by
    least squares on the points with ``|eta_i| <= inlier_mm`` (the inliers); ``rms_mm`` is
    their rms residual.
    """
    points = _check_points(points, 3, "fit_circle")
    mean = points.mean(axis=0)
    centred = points - mean
    scale = float(np.sqrt(np.mean(np.sum(centred * centred, axis=1))))
    if scale == 0.0:
        raise ValueError("fit_circle: all points coincide")
    x = centred / scale
    # Kasa: x^2 + y^2 + D x + E y + F = 0, linear in (D, E, F).
    design = np.column_stack([x[:, 0], x[:, 1], np.ones(len(x))])
    target = -np.sum(x * x, axis=1)
    solution, _, rank, singular = np.linalg.lstsq(design, target, rcond=None)
    if rank < 3 or singular[-1] < 1e-9 * singular[0]:
        raise ValueError("fit_circle: points are collinear")
    cx, cy = -0.5 * solution[0], -0.5 * solution[1]
    r0_squared = cx * cx + cy * cy - solution[2]
    if r0_squared <= 0.0:
        raise ValueError("fit_circle: algebraic initialisation failed")

    def solve(start: np.ndarray, keep: np.ndarray, loss: str) -> np.ndarray:
        xs = x[keep]

        def residual(params: np.ndarray) -> np.ndarray:
            return np.hypot(xs[:, 0] - params[0], xs[:, 1] - params[1]) - params[2]

        def jacobian(params: np.ndarray) -> np.ndarray:
            dx, dy = xs[:, 0] - params[0], xs[:, 1] - params[1]
            dist = np.maximum(np.hypot(dx, dy), 1e-12)
            return np.column_stack([-dx / dist, -dy / dist, -np.ones(len(xs))])

        result = least_squares(
            residual,
            start,
            jac=jacobian,
            loss=loss,
            f_scale=loss_scale_mm / scale,
            method="trf",
            x_scale="jac",
        )
        if not result.success:
            raise ValueError(f"fit_circle: solver failed ({result.message})")
        return np.asarray(result.x)

    def radial(params: np.ndarray) -> np.ndarray:
        center = mean + scale * params[:2]
        return np.hypot(points[:, 0] - center[0], points[:, 1] - center[1]) - abs(params[2]) * scale

    params = solve(np.array([cx, cy, np.sqrt(r0_squared)]), np.ones(len(x), dtype=bool), "soft_l1")
    inliers = np.abs(radial(params)) <= inlier_mm
    # Soft-L1 still feels far outliers; a plain least-squares refit on the radial inliers removes
    # their pull (the robust fit only has to find who the inliers are).
    if 3 <= inliers.sum() < len(points):
        params = solve(params, inliers, "linear")
    center = mean + scale * params[:2]
    radius = abs(float(params[2])) * scale
    eta = radial(params)
    inliers = np.abs(eta) <= inlier_mm
    rms = float(np.sqrt(np.mean(eta[inliers] ** 2))) if inliers.any() else float("inf")
    return CircleFit(
        center_u_mm=float(center[0]),
        center_v_mm=float(center[1]),
        radius_mm=radius,
        rms_mm=rms,
        inlier_fraction=float(inliers.mean()),
        residuals=eta,
        inliers=inliers,
    )


def fit_line(points: np.ndarray, *, band_mm: float, rounds: int = 3) -> LineFit:
    """Robust total-least-squares line through ``points`` ((N, 2) mm).

    The first rounds refit on points within ``3 * 1.4826 * MAD`` of the previous line; the
    last keeps only points within ``band_mm`` (the expected error band, e.g. the sampling
    quantisation of an edge), so sporadic dropouts next to an edge do not pull or inflate it.
    """
    points = _check_points(points, 2, "fit_line")
    inliers = np.ones(len(points), dtype=bool)
    point = direction = np.zeros(2)
    residuals = np.zeros(len(points))
    for round_index in range(max(2, rounds) + 1):
        subset = points[inliers]
        if len(subset) < 2:
            raise ValueError("fit_line: too few inliers")
        point = subset.mean(axis=0)
        _, singular, vt = np.linalg.svd(subset - point, full_matrices=False)
        if singular[0] == 0.0:
            raise ValueError("fit_line: all points coincide")
        direction = vt[0]
        residuals = (points - point) @ np.array([-direction[1], direction[0]])
        if round_index == max(2, rounds):
            break
        if round_index < max(2, rounds) - 1:
            kept = residuals[inliers]
            mad = float(np.median(np.abs(kept - np.median(kept))))
            inliers = np.abs(residuals) <= max(3.0 * 1.4826 * mad, band_mm)
        else:
            inliers = np.abs(residuals) <= band_mm
    rms = float(np.sqrt(np.mean(residuals[inliers] ** 2))) if inliers.any() else float("inf")
    return LineFit(
        point=point, direction=direction, rms_mm=rms, residuals=residuals, inliers=inliers
    )


def fit_plane(u: np.ndarray, v: np.ndarray, w: np.ndarray) -> PlaneCoefficients:
    """Least-squares plane ``w = a u + b v + c`` through ``(N,)`` samples (mm)."""
    u, v, w = (np.asarray(x, dtype=np.float64).ravel() for x in (u, v, w))
    if not (len(u) == len(v) == len(w)):
        raise ValueError("fit_plane: u, v, w must have the same length")
    if len(u) < 3:
        raise ValueError(f"fit_plane: needs at least 3 samples, got {len(u)}")
    mu, mv, mw = u.mean(), v.mean(), w.mean()
    su = max(float(np.abs(u - mu).max()), 1e-12)
    sv = max(float(np.abs(v - mv).max()), 1e-12)
    design = np.column_stack([(u - mu) / su, (v - mv) / sv])
    solution, _, rank, _ = np.linalg.lstsq(design, w - mw, rcond=None)
    if rank < 2:
        raise ValueError("fit_plane: samples are collinear")
    a, b = solution[0] / su, solution[1] / sv
    return PlaneCoefficients(a=float(a), b=float(b), c=float(mw - a * mu - b * mv))
