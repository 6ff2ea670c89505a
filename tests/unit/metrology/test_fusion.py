"""Fusing opposite sweeps: each fills the other's occlusion shadow; mismatches are refused."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from app.domain.acquisition import plan_scan
from app.domain.metrology.fusion import FusionError, fuse_opposite
from app.domain.metrology.model import RegionGeometry
from app.domain.metrology.scan import HeightMap, ReturnCode, ScanMeta, is_missing
from app.domain.metrology.sweep import synchronize_sweep
from app.sim.profiler import FaceAsBuilt, HoleAsBuilt, Placement, ProfilerModel, simulate_scan

# Ground truth: a Ø6 × 3 blind hole at (10, 10); at 0.35 rad each sweep shadows a band of
# 3 tan(0.35) = 1.095 mm of floor next to one wall, ~21 % of the floor.
BLIND = HoleAsBuilt("B", 10.0, 10.0, 6.0, 3.0)
FACE = FaceAsBuilt("f", 20.0, 20.0, (BLIND,))
PLAN = plan_scan(RegionGeometry("f", 20.0, 20.0, ()), -3.1, 0.1, patch_margin_mm=1.0)


def _pair(model: ProfilerModel) -> tuple[HeightMap, HeightMap]:
    forward = simulate_scan(FACE, Placement(), PLAN, model, np.random.default_rng(1))
    backward = simulate_scan(FACE, Placement(), PLAN, model, np.random.default_rng(2), direction=-1)
    return forward, backward


def _floor_missing(hm: HeightMap, radius: float) -> float:
    u, v = hm.u_coords(), hm.v_coords()
    core = np.hypot(u[None, :] - 10.0, v[:, None] - 10.0) < radius
    return float(np.mean(is_missing(hm.code[core])))


def test_fusion_fills_the_shadow_of_a_deep_blind_hole() -> None:
    forward, backward = _pair(ProfilerModel(missing_rate=0.0))
    fused = fuse_opposite(forward, backward)
    assert fused.meta.direction == 0 and fused.shape == forward.shape
    assert _floor_missing(forward, 2.9) > 0.15 and _floor_missing(backward, 2.9) > 0.15
    # Within r < 2.7 every floor point is seen from one side or the other (the chord is
    # longer than the band): only the guard band (FILL_GUARD_PX) next to the seen floor stays
    # unfilled; near the side walls at r ≈ 2.9 both sightlines hit the wall.
    assert _floor_missing(fused, 2.7) < 0.03
    assert _floor_missing(fused, 2.9) < 0.05
    u, v = fused.u_coords(), fused.v_coords()
    core = np.hypot(u[None, :] - 10.0, v[:, None] - 10.0) < 2.7
    seen = fused.height[core][np.isfinite(fused.height[core])]
    np.testing.assert_allclose(seen, -3.0, atol=0.006)


def test_fusion_of_synchronised_jittered_sweeps_loses_the_shadow_too() -> None:
    forward, backward = _pair(ProfilerModel(sweep_jitter=0.05))
    synced = synchronize_sweep(forward)
    fused = fuse_opposite(synced, synchronize_sweep(backward))
    # Dropouts at 0.2 % remain only where both sweeps missed, or in the guard band.
    assert _floor_missing(fused, 2.7) < 0.03
    # the forward sweep is the base: its true row positions carry over unchanged
    assert fused.v_axis_mm is not None
    np.testing.assert_array_equal(fused.v_axis_mm, synced.v_axis_mm)


META = ScanMeta(0.1, 0.1, 0.0, 0.0, 0.0, 4.0, "cal", "f")


def _map(height: list[float], code: list[int], direction: int) -> HeightMap:
    h = np.array([height, height], dtype=np.float64)
    c = np.array([code, code], dtype=np.uint8)
    return HeightMap(
        height=np.where(c == 0, h, np.nan), code=c, meta=replace(META, direction=direction)
    )


def test_forward_returns_are_kept_gaps_filled_from_backward_else_the_most_informative_code(
) -> None:
    no, below, alarm = ReturnCode.NO_RETURN, ReturnCode.BELOW_RANGE, ReturnCode.ALARM
    nan = math.nan
    forward = _map([1.0, 1.0, nan, nan, nan, nan, nan, nan],
                   [0, 0, no, no, no, no, no, alarm], 1)
    backward = _map([3.0, nan, 2.0, 2.0, 2.0, 2.0, nan, nan],
                    [0, no, 0, 0, 0, 0, below, no], -1)
    fused = fuse_opposite(forward, backward)
    # never averaged: a forward return stands; a gap is filled only FILL_GUARD_PX (2) samples
    # away from forward returns (columns 4, 5), so an edge next to them cannot move
    np.testing.assert_array_equal(fused.code[0], [0, 0, no, no, 0, 0, below, alarm])
    np.testing.assert_array_equal(fused.height[0, [0, 1, 4, 5]], [1.0, 1.0, 2.0, 2.0])
    assert np.all(np.isnan(fused.height[0, [2, 3, 6, 7]]))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"region_id": "g"}, "region_id differs"),
        ({"calibration_id": "other"}, "calibration_id differs"),
        ({"z_center_mm": 0.5}, "z_center_mm differs"),
        ({"pitch_u_mm": 0.05}, "pitch_u_mm differs"),
        ({"direction": 1}, "not opposite"),
    ],
)
def test_mismatched_sweeps_are_refused(change: dict[str, object], message: str) -> None:
    forward = _map([1.0, 1.0], [0, 0], 1)
    backward = _map([1.0, 1.0], [0, 0], -1)
    with pytest.raises(FusionError, match=message):
        fuse_opposite(forward, replace(backward, meta=replace(backward.meta, **change)))


def test_a_synchronised_map_is_not_fused_with_one_on_the_commanded_grid() -> None:
    forward = _map([1.0, 1.0], [0, 0], 1)
    backward = replace(_map([1.0, 1.0], [0, 0], -1), v_axis_mm=np.array([0.0, 0.1]))
    with pytest.raises(FusionError, match="synchronised"):
        fuse_opposite(forward, backward)
