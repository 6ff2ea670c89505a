"""New operators and support rasterisation, on data generated from known parameters."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.domain.metrology.drf import DatumFrame
from app.domain.metrology.operators import (
    coaxiality,
    height_band,
    principal_axes,
    quantile_extent,
    robust_max_depth,
    step_height,
    tail_quantiles,
)
from app.domain.metrology.reconstruction import PlaneChart
from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta
from app.domain.metrology.segmentation import boundary_points
from app.domain.metrology.support import Keepout, box_mask, domain_area, domain_mask
from app.domain.metrology.window import ScanWindow, row_spacing


def test_quantile_extent_recovers_a_uniform_support_despite_outliers() -> None:
    # Truth: an even grid of 200 001 samples on [-3.1, 7.4]: exact to the grid step. Far
    # outliers (0.1 % each side, 50 mm away) fall in the trimmed tails: they bias each end by
    # about their fraction of the length (~10 µm), not by their distance.
    x = np.linspace(-3.1, 7.4, 200_001)
    start, stop = quantile_extent(x, 0.01)
    assert abs(start + 3.1) < 1e-4 and abs(stop - 7.4) < 1e-4
    start, stop = quantile_extent(
        np.concatenate([x, np.full(200, -50.0), np.full(200, 60.0)]), 0.01
    )
    assert abs(start + 3.1) < 0.015 and abs(stop - 7.4) < 0.015


@pytest.mark.parametrize("angle_deg", [-75.0, 0.0, 30.0, 89.0])
def test_principal_axes_of_a_rectangle(angle_deg: float) -> None:
    # Truth: a 20 × 4 grid rectangle rotated by angle_deg; the sds are those of its own axes.
    a, b = np.meshgrid(np.linspace(-10, 10, 401), np.linspace(-2, 2, 81))
    t = math.radians(angle_deg)
    u = math.cos(t) * a - math.sin(t) * b
    v = math.sin(t) * a + math.cos(t) * b
    angle, major, minor = principal_axes(u.ravel(), v.ravel())
    assert math.degrees(angle) == pytest.approx(angle_deg, abs=1e-6)
    assert major == pytest.approx(float(np.std(a)), rel=1e-9)
    assert minor == pytest.approx(float(np.std(b)), rel=1e-9)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 5000), q=st.floats(0.0, 0.49), seed=st.integers(0, 10))
def test_tail_quantiles_equal_numpy_quantiles(n: int, q: float, seed: int) -> None:
    x = np.random.default_rng(seed).standard_normal(n).round(2)  # ties included
    low, high = tail_quantiles(x, q)
    expected = np.quantile(x, [q, 1.0 - q])
    assert (low, high) == pytest.approx(tuple(expected), abs=1e-12)


def test_robust_max_depth_ignores_spikes_and_ineligible_patches() -> None:
    depth = np.zeros((40, 40))
    depth[5, 5] = 0.5  # a single spike cannot set the value
    depth[20:23, 20:23] = 0.030  # a 3 × 3 dent can
    depth[10:13, 30:33] = 0.090
    depth[11, 31] = -np.inf  # ... unless one of its samples is missing
    assert robust_max_depth(depth) == pytest.approx(0.030)
    assert robust_max_depth(np.full((5, 5), -0.03)) == 0.0
    assert robust_max_depth(np.full((2, 2), 0.03)) == 0.0


def test_relation_and_level_operators() -> None:
    assert coaxiality(1.0, 2.0, 1.003, 1.996) == pytest.approx(0.010)
    rng = np.random.default_rng(2)
    host, tread = rng.normal(0.0, 1e-3, 5000), rng.normal(-2.5, 1e-3, 5000)
    tread[:400] = 0.0  # 8 % of the tread reads host level (a burr): the median ignores it
    assert step_height(host, tread) == pytest.approx(2.5, abs=3e-4)
    assert height_band(np.linspace(0.0, 0.02, 10_001), 0.0) == pytest.approx(0.02)


def _grid(nv: int = 120, nu: int = 150) -> HeightMap:
    meta = ScanMeta(0.1, 0.1, -2.0, -1.0, 0.0, 8.5, "cal", "r")
    return HeightMap(np.zeros((nv, nu)), np.zeros((nv, nu), dtype=np.uint8), meta)


@pytest.mark.parametrize("yaw", [0.0, 0.01, -0.3])
def test_box_and_domain_masks_match_a_pixelwise_test(yaw: float) -> None:
    grid = _grid()
    frame = DatumFrame(PlaneChart.of(None), 0.7, -0.4, yaw, True)
    box = (1.0, 9.5, 0.5, 8.0)
    keepouts = [Keepout(4.0, 4.0, 1.5, 0.0), Keepout(7.0, 3.0, 1.2, 0.4, 0.5, round=False)]
    du, dv = frame.to_drf(grid.u_coords()[None, :], grid.v_coords()[:, None])
    expected = (du >= box[0]) & (du <= box[1]) & (dv >= box[2]) & (dv <= box[3])
    np.testing.assert_array_equal(box_mask(grid, frame, box), expected)
    for k in keepouts:
        expected &= ~k.contains(du, dv)
    np.testing.assert_array_equal(domain_mask(grid, frame, box, keepouts), expected)
    area = 8.5 * 7.5 - math.pi * 1.5**2 - 4 * 1.2 * 0.4
    assert domain_area(box, keepouts) == pytest.approx(area, rel=2e-3)


def test_boundary_points_and_areas_follow_a_non_uniform_sweep_axis() -> None:
    # Truth: rows at v = 0, 0.1, 0.3, 0.35, 0.6; a block over rows 1–3 has its v-boundaries
    # midway between sampled rows (0.05 and 0.475), and each row stands for its local spacing.
    v = np.array([0.0, 0.1, 0.3, 0.35, 0.6])
    u = 0.1 * np.arange(6)
    height = np.zeros((5, 6))
    window = ScanWindow(height, height.astype(np.uint8), _grid().meta, u, v)
    inside = np.zeros((5, 6), dtype=bool)
    inside[1:4, 2:4] = True
    points = boundary_points(inside, ~inside, (0, 0), u, v)
    assert sorted(set(np.round(points[:, 1], 6))) == [0.05, 0.1, 0.3, 0.35, 0.475]
    np.testing.assert_allclose(row_spacing(window), [0.1, 0.15, 0.125, 0.15, 0.25])
    assert ReturnCode.VALID == 0
