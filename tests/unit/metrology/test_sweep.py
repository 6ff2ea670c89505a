"""Sweep synchronisation: rows placed at the robot's logged poses recover the true geometry."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from app.domain.acquisition import plan_scan
from app.domain.metrology.model import RegionGeometry
from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta
from app.domain.metrology.sweep import (
    SweepSyncError,
    resample_rows,
    resample_uniform,
    synchronize_sweep,
)
from app.sim.profiler import FaceAsBuilt, HoleAsBuilt, Placement, ProfilerModel, simulate_scan

# Ground truth: a Ø6.000 through hole at (10, 10) on an ideal host; 5 % rms sweep-speed jitter.
HOLE = HoleAsBuilt("T", 10.0, 10.0, 6.0, None)
FACE = FaceAsBuilt("f", 20.0, 20.0, (HOLE,))
JITTER = ProfilerModel(z_noise_mm=0.0, missing_rate=0.0, sweep_jitter=0.05)


def _scan(seed: int, *, lo: float = -0.1, hi: float = 0.1, direction: int = 1) -> HeightMap:
    plan = plan_scan(RegionGeometry("f", 20.0, 20.0, ()), lo, hi, patch_margin_mm=1.0)
    return simulate_scan(
        FACE, Placement(), plan, JITTER, np.random.default_rng(seed), direction=direction
    )


def _ellipse_axes(hm: HeightMap) -> tuple[float, float, float]:
    """Axis-aligned ellipse fitted to the hole's rim: (u diameter, v diameter, v centre), mm.

    Rim points sit midway between the last host and the first hole sample of every row and
    column, placed by ``v_coords()``.
    """
    u, v = hm.u_coords(), hm.v_coords()
    hole = (hm.code != ReturnCode.VALID) & (np.hypot(u[None, :] - 10, v[:, None] - 10) < 4.5)
    i, j = np.nonzero(hole[1:] != hole[:-1])
    k, m = np.nonzero(hole[:, 1:] != hole[:, :-1])
    x = np.concatenate([u[j], 0.5 * (u[m] + u[m + 1])]) - 10.0
    y = np.concatenate([0.5 * (v[i] + v[i + 1]), v[k]]) - 10.0
    a, b, c, d = np.linalg.lstsq(np.c_[x * x, y * y, x, y], np.ones(len(x)), rcond=None)[0]
    x0, y0 = -c / (2 * a), -d / (2 * b)
    scale = 1.0 + a * x0 * x0 + b * y0 * y0
    return 2 * np.sqrt(scale / a), 2 * np.sqrt(scale / b), 10.0 + y0


def test_jitter_distorts_the_commanded_grid_and_synchronisation_recovers_the_hole() -> None:
    # Bound: over 4 sweeps the v-diameter error is > 0.1 mm rms on the commanded grid and drops
    # by more than 10x once rows sit at their logged poses (measured: 0.22 → 0.004 mm).
    raw, synced, centre_raw, centre_synced = [], [], [], []
    for seed in range(4):
        scan = _scan(seed)
        fixed = synchronize_sweep(scan)
        for errors, centres, hm in ((raw, centre_raw, scan), (synced, centre_synced, fixed)):
            _, dia_v, cv = _ellipse_axes(hm)
            errors.append(dia_v - HOLE.diameter_mm)
            centres.append(cv - HOLE.center_v_mm)
    rms = [float(np.sqrt(np.mean(np.square(e)))) for e in (raw, synced)]
    assert rms[0] > 0.1
    assert rms[1] < rms[0] / 10.0 and rms[1] < 0.01
    assert np.max(np.abs(centre_synced)) < 0.01 < np.max(np.abs(centre_raw))


def test_slow_sweeps_and_reverse_sweeps_are_recovered_too() -> None:
    # 68 mm range → f_s = 500 Hz, v_s = 12.5 mm/s: two poses per 100 µm of travel.
    for direction in (1, -1):
        scan = _scan(1, lo=-30.0, hi=30.0, direction=direction)
        fixed = synchronize_sweep(scan)
        assert fixed.v_axis_mm is not None and np.all(np.diff(fixed.v_axis_mm) > 0.0)
        np.testing.assert_array_equal(fixed.v_coords(), fixed.v_axis_mm)
        assert abs(_ellipse_axes(fixed)[1] - 6.0) < 0.01


def test_synchronisation_without_jitter_stays_on_the_commanded_grid() -> None:
    plan = plan_scan(RegionGeometry("f", 20.0, 20.0, ()), -0.1, 0.1, patch_margin_mm=1.0)
    steady = simulate_scan(FACE, Placement(), plan, ProfilerModel(), np.random.default_rng(0))
    fixed = synchronize_sweep(steady)
    assert fixed.v_axis_mm is not None
    # Encoder noise of 5 µm rms is averaged down, never amplified.
    assert np.max(np.abs(fixed.v_axis_mm - steady.commanded_v_coords())) < 0.005


def test_missing_timing_is_a_clear_error() -> None:
    scan = _scan(0)
    with pytest.raises(SweepSyncError, match="no row_time_s"):
        synchronize_sweep(replace(scan, row_time_s=None))
    with pytest.raises(SweepSyncError, match="no pose log"):
        synchronize_sweep(replace(scan, pose_time_s=None, pose_v_mm=None))
    assert scan.row_time_s is not None
    with pytest.raises(SweepSyncError, match="outside the pose log"):
        synchronize_sweep(replace(scan, row_time_s=scan.row_time_s + 10.0))


META = ScanMeta(0.1, 0.1, 0.0, 0.0, 0.0, 4.0, "cal", "f")


def _ramp(v_axis: np.ndarray) -> HeightMap:
    """Map of the plane w = 0.1 v sampled at rows ``v_axis`` (mm), with one dropout."""
    height = np.repeat((0.1 * v_axis)[:, None], 3, axis=1)
    code = np.zeros(height.shape, dtype=np.uint8)
    code[2, 1] = ReturnCode.NO_RETURN
    height[2, 1] = np.nan
    return HeightMap(height=height, code=code, meta=META, v_axis_mm=v_axis)


def test_resampling_interpolates_valid_pairs_and_keeps_the_nearer_sample_otherwise() -> None:
    rows = np.array([0.0, 0.13, 0.21, 0.29, 0.42])
    targets = np.array([0.0, 0.16, 0.2, 0.3, 0.42, 0.5])
    height, code = resample_rows(_ramp(rows), targets)
    np.testing.assert_allclose(height[:5, 0], 0.1 * targets[:5])
    assert height[0, 0] == 0.0 and height[4, 0] == 0.1 * 0.42  # on a row: reproduced exactly
    # Column 1 lost the row at 0.21: between 0.13 and 0.21 the nearer row's sample is taken.
    assert code[1, 1] == ReturnCode.VALID and height[1, 1] == 0.1 * 0.13
    assert code[2, 1] == ReturnCode.NO_RETURN and np.isnan(height[2, 1])
    assert height[3, 1] == pytest.approx(0.03)
    assert np.all(code[5] == ReturnCode.NO_RETURN) and np.all(np.isnan(height[5]))


def test_resample_uniform_returns_the_commanded_grid() -> None:
    uniform = resample_uniform(_ramp(np.array([0.0, 0.13, 0.21, 0.29, 0.42])))
    assert uniform.v_axis_mm is None and uniform.row_time_s is None
    np.testing.assert_allclose(uniform.height[:, 0], 0.1 * uniform.v_coords())
    plain = HeightMap(height=np.zeros((2, 2)), code=np.zeros((2, 2), np.uint8), meta=META)
    assert resample_uniform(plain) is plain
