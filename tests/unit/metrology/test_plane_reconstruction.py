"""Tilt removal: RANSAC host plane + refit, the plane chart, height populations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.domain.metrology.fit import PlaneCoefficients
from app.domain.metrology.reconstruction import (
    PlaneChart,
    fit_host_plane,
    separate_populations,
)
from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta

A, B, C = 0.0035, -0.0021, 0.042


def _map(recessed_fraction: float, seed: int = 11) -> HeightMap:
    """A 30 × 30 mm tilted host at 50 µm pitch with 1 µm noise and recessed / missing blocks."""
    rng = np.random.default_rng(seed)
    u = np.arange(0.0, 30.0, 0.05)
    v = np.arange(0.0, 30.0, 0.05)
    height = C + A * u[None, :] + B * v[:, None] + 0.001 * rng.standard_normal((len(v), len(u)))
    rows = int(len(v) * recessed_fraction)
    height[:rows, : len(u) // 2] -= 6.0  # a big recess: RANSAC must not be pulled by it
    height[rng.random(height.shape) < 0.01] = np.nan
    code = np.where(np.isnan(height), ReturnCode.NO_RETURN, ReturnCode.VALID).astype(np.uint8)
    meta = ScanMeta(0.05, 0.05, 0.0, 0.0, 0.0, 17.0, "cal", "r")
    return HeightMap(height=height, code=code, meta=meta)


def test_ransac_recovers_the_host_plane_beside_a_large_recess() -> None:
    # Truth: w = 0.042 + 0.0035 u - 0.0021 v, 1 µm noise; 40 % of one half is 6 mm lower.
    plane = fit_host_plane(_map(0.8), inlier_mm=0.03, size_u_mm=30.0, size_v_mm=30.0)
    assert plane.coefficients is not None
    assert plane.coefficients.a == pytest.approx(A, abs=2e-6)
    assert plane.coefficients.b == pytest.approx(B, abs=2e-6)
    assert plane.coefficients.c == pytest.approx(C, abs=0.5e-3)
    assert plane.rms_mm == pytest.approx(0.001, rel=0.05)
    expected_inliers = 600 * 600 * (1 - 0.4) * 0.99
    assert plane.n_inliers == pytest.approx(expected_inliers, rel=0.01)
    assert min(plane.spread_u_fraction, plane.spread_v_fraction) > 0.95


def test_ransac_is_deterministic() -> None:
    scan = _map(0.5)
    first = fit_host_plane(scan, inlier_mm=0.03, size_u_mm=30.0, size_v_mm=30.0)
    second = fit_host_plane(scan, inlier_mm=0.03, size_u_mm=30.0, size_v_mm=30.0)
    assert first == second


def test_no_valid_returns_means_no_plane() -> None:
    scan = _map(0.0)
    empty = HeightMap(
        height=np.full(scan.shape, np.nan),
        code=np.full(scan.shape, ReturnCode.NO_RETURN, dtype=np.uint8),
        meta=scan.meta,
    )
    plane = fit_host_plane(empty, inlier_mm=0.03, size_u_mm=30.0, size_v_mm=30.0)
    assert plane.coefficients is None and plane.n_inliers == 0


def test_populations_split_host_recess_raise_and_missing() -> None:
    scan = _map(0.5)
    height = scan.height.copy()
    height[-10:, -10:] += 0.5
    scan = HeightMap(height=height, code=scan.code, meta=scan.meta)
    pops = separate_populations(scan, PlaneCoefficients(A, B, C), host_band_mm=0.1)
    valid = np.isfinite(scan.height)
    assert np.array_equal(pops.host | pops.recessed | pops.raised, valid)
    assert not (pops.host & pops.recessed).any()
    assert pops.recessed[:150, :300][valid[:150, :300]].all()
    assert pops.raised[-10:, -10:][valid[-10:, -10:]].all()
    assert np.nanmax(np.abs(pops.residual[pops.host])) < 0.006


@pytest.mark.parametrize(("a", "b"), [(0.0, 0.0), (0.02, -0.03), (-0.1, 0.05)])
def test_plane_chart_measures_true_lengths_on_a_tilted_host(a: float, b: float) -> None:
    # Two points on w = a u + b v: their chart distance is their 3-D distance (exact).
    chart = PlaneChart.of(PlaneCoefficients(a, b, 1.0))
    p = np.array([[1.0, 2.0], [31.0, -7.0], [5.0, 40.0]])
    s, t = chart.to_plane(p[:, 0], p[:, 1])
    for i, j in [(0, 1), (1, 2), (0, 2)]:
        du, dv = p[j] - p[i]
        true = math.sqrt(du * du + dv * dv + (a * du + b * dv) ** 2)
        assert math.hypot(s[j] - s[i], t[j] - t[i]) == pytest.approx(true, rel=1e-12)
    back_u, back_v = chart.from_plane(s, t)
    np.testing.assert_allclose(np.column_stack([back_u, back_v]), p, atol=1e-12)
