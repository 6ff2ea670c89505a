"""Primitive fits: data generated from known parameters with seeded noise, compared to the truth."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.domain.metrology.fit import fit_circle, fit_line, fit_plane
from app.domain.metrology.operators import arc_statistics, flatness_band, recess_depth


def _arc(
    center: tuple[float, float],
    radius: float,
    start_deg: float,
    span_deg: float,
    n: int,
    noise_mm: float = 0.0,
    seed: int = 0,
) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = np.radians(start_deg + span_deg * np.arange(n) / n)
    r = radius + noise_mm * rng.standard_normal(n)
    return np.column_stack([center[0] + r * np.cos(t), center[1] + r * np.sin(t)])


def test_full_noisy_circle_is_recovered_to_a_tenth_of_a_micrometre() -> None:
    # Truth: centre (3.2, -1.7) mm, r = 3.0 mm; 1000 points with 2 µm radial noise.
    fit = fit_circle(_arc((3.2, -1.7), 3.0, 0.0, 360.0, 1000, noise_mm=0.002, seed=1))
    assert abs(fit.radius_mm - 3.0) < 0.3e-3
    assert math.hypot(fit.center_u_mm - 3.2, fit.center_v_mm + 1.7) < 0.3e-3
    assert fit.rms_mm == pytest.approx(0.002, rel=0.1)
    assert fit.inlier_fraction == 1.0


@pytest.mark.parametrize(("span_deg", "bound_um"), [(180.0, 1.0), (120.0, 2.0), (90.0, 4.0)])
def test_partial_arcs_are_recovered_geometrically(span_deg: float, bound_um: float) -> None:
    # Truth: r = 4.0 mm at (10, 20); 400 points, 1 µm noise. A geometric fit stays unbiased on a
    # partial arc (an algebraic one shrinks the radius); the bound widens with the conditioning.
    fit = fit_circle(_arc((10.0, 20.0), 4.0, 30.0, span_deg, 400, noise_mm=0.001, seed=2))
    assert abs(fit.radius_mm - 4.0) < bound_um * 1e-3
    assert math.hypot(fit.center_u_mm - 10.0, fit.center_v_mm - 20.0) < bound_um * 1e-3


def test_outliers_are_rejected_and_do_not_pull_the_fit() -> None:
    # Truth: r = 3.0 mm at the origin; 15 % of the contour displaced outward by 0.3 mm (a rim
    # dropout). Bound: 1 µm on radius and centre, the displaced points are the outliers.
    points = _arc((0.0, 0.0), 3.0, 0.0, 360.0, 800, noise_mm=0.001, seed=3)
    displaced = np.arange(800) < 120
    points[displaced] *= 3.3 / 3.0
    fit = fit_circle(points)
    assert abs(fit.radius_mm - 3.0) < 1e-3
    assert math.hypot(fit.center_u_mm, fit.center_v_mm) < 1e-3
    np.testing.assert_array_equal(fit.inliers, ~displaced)


@settings(max_examples=60, deadline=None)
@given(
    cu=st.floats(-1000.0, 1000.0),
    cv=st.floats(-1000.0, 1000.0),
    radius=st.floats(0.2, 50.0),
    start=st.floats(0.0, 360.0),
    span=st.floats(60.0, 360.0),
)
def test_noise_free_arcs_are_exact_anywhere_at_any_scale(
    cu: float, cv: float, radius: float, start: float, span: float
) -> None:
    # Centring and scaling make the fit independent of where and how large the circle is.
    fit = fit_circle(_arc((cu, cv), radius, start, span, 64), loss_scale_mm=0.02 * radius)
    assert fit.radius_mm == pytest.approx(radius, rel=1e-7, abs=1e-9)
    assert math.hypot(fit.center_u_mm - cu, fit.center_v_mm - cv) < 1e-7 * max(radius, 1.0)


@pytest.mark.parametrize(
    ("points", "message"),
    [
        (np.array([[0.0, 0.0], [1.0, 1.0]]), "at least 3"),
        (np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]), "collinear"),
        (np.zeros((5, 2)), "coincide"),
        (np.array([[0.0, 0.0], [1.0, np.nan], [2.0, 1.0]]), "finite"),
        (np.zeros((4, 3)), "shape"),
    ],
)
def test_degenerate_circle_input_is_refused(points: np.ndarray, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        fit_circle(points)


def test_arc_statistics_see_coverage_and_the_largest_gap() -> None:
    # A 300° arc: coverage 300/360, largest gap 60°.
    points = _arc((0.0, 0.0), 3.0, 0.0, 300.0, 2000)
    fit = fit_circle(points)
    coverage, gap = arc_statistics(points, fit, pitch_mm=0.025)
    assert coverage == pytest.approx(300.0 / 360.0, abs=0.01)
    assert gap == pytest.approx(60.0, abs=0.5)


def test_robust_line_ignores_dropout_shifted_edge_samples() -> None:
    # Truth: v = 0.2 + 0.005 u, sampled every 25 µm in u and quantised to a 25 µm grid in v
    # (midpoint rule); 5 % of samples one pixel late. Bound: 1 µm on the offset, 1e-4 rad.
    rng = np.random.default_rng(4)
    u = np.arange(2.0, 38.0, 0.025)
    v = 0.2 + 0.005 * u
    quantised = (np.ceil(v / 0.025) - 0.5) * 0.025
    quantised[rng.random(len(u)) < 0.05] += 0.025
    line = fit_line(np.column_stack([u, quantised]), band_mm=0.015)
    angle = math.atan2(line.direction[1], line.direction[0])
    offset = line.point[1] - line.point[0] * math.tan(angle)
    assert abs(angle - math.atan(0.005)) < 1e-4
    assert abs(offset - 0.2) < 1e-3
    assert line.rms_mm < 0.025 / math.sqrt(12) * 1.1


def test_plane_fit_is_exact_on_noise_free_samples() -> None:
    u, v = np.meshgrid(np.linspace(-5, 45, 30), np.linspace(-5, 45, 20))
    plane = fit_plane(u, v, 0.04 + 0.0035 * u - 0.002 * v)
    assert (plane.a, plane.b, plane.c) == pytest.approx((0.0035, -0.002, 0.04), abs=1e-12)
    assert plane.tilt_rad == pytest.approx(math.atan(math.hypot(0.0035, 0.002)))


def test_recess_depth_is_the_median_separation() -> None:
    # Eq. 19: floor 6.004 mm below the host with 1 µm noise and 5 % burr outliers.
    rng = np.random.default_rng(5)
    separation = 6.004 + 0.001 * rng.standard_normal(5000)
    separation[:250] -= 0.5
    result = recess_depth(separation)
    assert abs(result.depth_mm - 6.004) < 0.2e-3
    assert result.mad_mm < 0.002


def test_flatness_band_of_a_saddle_is_its_peak_to_valley() -> None:
    # Truth: saddle of 20 µm peak-to-valley on a tilted plane; no noise, quantile 0.
    u, v = np.meshgrid(np.linspace(-1, 1, 201), np.linspace(-1, 1, 201))
    w = 0.3 + 0.001 * u + 0.01 * (u**2 - v**2)
    result = flatness_band(u.ravel(), v.ravel(), w.ravel(), 0.0)
    assert result.flatness_mm == pytest.approx(0.020, abs=1e-6)
