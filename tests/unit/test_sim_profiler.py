"""The simulated line profiler: exact geometry, window clipping, shadows, noise, determinism."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from app.domain.acquisition import AcquisitionPlan, plan_scan
from app.domain.metrology.model import RegionGeometry
from app.domain.metrology.scan import HeightMap, ReturnCode
from app.sim.profiler import (
    FaceAsBuilt,
    HoleAsBuilt,
    Placement,
    ProfilerModel,
    simulate_scan,
)

BLIND = HoleAsBuilt("B", 8.0, 9.0, 6.0, 3.0)
THROUGH = HoleAsBuilt("T", 15.0, 15.0, 3.0, None)
FACE = FaceAsBuilt("f", 20.0, 20.0, (BLIND, THROUGH))
REGION = RegionGeometry("f", 20.0, 20.0, ())
IDEAL = ProfilerModel(z_noise_mm=0.0, missing_rate=0.0)
AS_PLANNED = Placement()


def _plan(lo: float = -3.1, hi: float = 0.1) -> AcquisitionPlan:
    return plan_scan(REGION, lo, hi, patch_margin_mm=1.0)


def _scan(
    placement: Placement = AS_PLANNED,
    model: ProfilerModel = IDEAL,
    seed: int = 0,
    plan: AcquisitionPlan | None = None,
    face: FaceAsBuilt = FACE,
    **kwargs: float,
) -> HeightMap:
    return simulate_scan(
        face, placement, plan or _plan(), model, np.random.default_rng(seed), **kwargs
    )


def _pixel(scan: HeightMap, u: float, v: float) -> tuple[int, int]:
    return (
        int(round((v - scan.meta.origin_v_mm) / scan.meta.pitch_v_mm)),
        int(round((u - scan.meta.origin_u_mm) / scan.meta.pitch_u_mm)),
    )


def test_grid_and_metadata_follow_the_plan() -> None:
    scan = _scan()
    assert scan.shape == (881, 881)  # 22 mm at 25 µm, both ends included
    assert (scan.meta.origin_u_mm, scan.meta.origin_v_mm) == (-1.0, -1.0)
    assert (scan.meta.z_center_mm, scan.meta.z_range_mm) == (-1.5, 4.25)
    assert scan.meta.calibration_id == "sim-cal-1" and scan.meta.region_id == "f"


def test_ideal_host_is_exactly_flat_and_off_face_is_the_table_below_the_window() -> None:
    scan = _scan()
    r, c = _pixel(scan, 2.0, 17.0)
    assert scan.height[r, c] == 0.0 and scan.code[r, c] == ReturnCode.VALID
    r, c = _pixel(scan, -0.5, 10.0)
    assert scan.code[r, c] == ReturnCode.BELOW_RANGE and math.isnan(scan.height[r, c])


def test_hole_membership_is_exact_at_the_rim() -> None:
    # Pixels 1 µm inside / outside the as-built circle along +u (Ø6 centred at u = 8).
    scan = _scan(plan=_plan(-3.1, 0.1))
    u = scan.u_coords()
    inside = np.flatnonzero(np.abs(u - BLIND.center_u_mm) < 3.0)
    row = _pixel(scan, 0.0, BLIND.center_v_mm)[0]
    recessed = ~np.isclose(np.nan_to_num(scan.height[row], nan=-1.0), 0.0)
    np.testing.assert_array_equal(np.flatnonzero(recessed & (u > 4.0) & (u < 12.0)), inside)


def test_blind_floor_depth_and_one_sided_triangulation_shadow() -> None:
    # Floor at -3.0; the camera looks back along +v at 0.35 rad, so floor points within
    # 3 tan(0.35) = 1.095 mm of the +v wall are shadowed, the -v side is seen.
    scan = _scan()
    col = _pixel(scan, BLIND.center_u_mm, 0.0)[1]
    v = scan.v_coords()
    in_hole = np.abs(v - BLIND.center_v_mm) < 3.0
    column = scan.code[:, col]
    seen = in_hole & (column == ReturnCode.VALID)
    assert np.all(scan.height[seen, col] == -3.0)
    shadow = v[in_hole & (column == ReturnCode.NO_RETURN)]
    assert shadow.min() == pytest.approx(BLIND.center_v_mm + 3.0 - 3.0 * math.tan(0.35), abs=0.03)
    assert shadow.max() == pytest.approx(BLIND.center_v_mm + 3.0, abs=0.03)


def test_through_hole_never_returns() -> None:
    scan = _scan()
    r, c = _pixel(scan, THROUGH.center_u_mm, THROUGH.center_v_mm)
    window = scan.code[r - 40 : r + 40, c - 40 : c + 40]
    assert window.min() > ReturnCode.VALID  # shadowed (NO_RETURN) or below the window


def test_window_clips_what_lies_outside_it() -> None:
    # The part sits 2.5 mm high in a ±2.125 mm window: the host is ABOVE_RANGE everywhere.
    scan = _scan(placement=Placement(z_offset_mm=2.5), plan=_plan(-0.1, 0.1))
    r, c = _pixel(scan, 2.0, 2.0)
    assert scan.code[r, c] == ReturnCode.ABOVE_RANGE
    # The 3 mm floor in a window planned for the host only is BELOW_RANGE.
    shallow = _scan(plan=_plan(-0.1, 0.1))
    r, c = _pixel(shallow, BLIND.center_u_mm, BLIND.center_v_mm - 2.0)
    assert shallow.code[r, c] == ReturnCode.BELOW_RANGE


def test_placement_moves_and_tilts_the_part() -> None:
    placement = Placement(du_mm=0.3, dv_mm=-0.2, yaw_rad=0.0, z_offset_mm=0.05, tilt_u_rad=0.004)
    scan = _scan(placement=placement)
    for u, v in [(3.0, 3.0), (17.0, 4.0), (12.0, 18.0)]:
        r, c = _pixel(scan, u, v)
        # Host height: z_offset at the face centre (10.3, 9.8) plus tan(tilt) along u.
        expected = 0.05 + math.tan(0.004) * (u - 10.3)
        assert scan.height[r, c] == pytest.approx(expected, abs=1e-9)
    r, c = _pixel(scan, 0.1, 10.0)  # the nominal edge region is now off the moved face
    assert scan.code[r, c] == ReturnCode.BELOW_RANGE


def test_saddle_bow_has_the_stated_peak_to_valley() -> None:
    face = replace(FACE, holes=(), flatness_bow_mm=0.02)
    scan = _scan(face=face)
    host = scan.height[np.isfinite(scan.height)]
    assert host.max() - host.min() == pytest.approx(0.02, abs=1e-6)


def test_noise_and_dropouts_have_the_modelled_statistics() -> None:
    model = ProfilerModel(z_noise_mm=0.001, missing_rate=0.01)
    scan = _scan(model=model, face=replace(FACE, holes=()))
    face_px = scan.code[40:-40, 40:-40]
    assert np.mean(face_px == ReturnCode.NO_RETURN) == pytest.approx(0.01, rel=0.1)
    assert np.nanstd(scan.height[40:-40, 40:-40]) == pytest.approx(0.001, rel=0.02)


def test_exposure_recovers_low_signal_dropouts() -> None:
    dark = ProfilerModel(missing_rate=0.0, low_signal_rate=0.2)
    face = replace(FACE, holes=())
    base = _scan(model=dark, face=face)
    brighter = _scan(model=dark, face=face, plan=replace(_plan(), exposure_step=2))
    missing = [np.mean(s.code[40:-40, 40:-40] == ReturnCode.NO_RETURN) for s in (base, brighter)]
    assert missing[0] == pytest.approx(0.2, rel=0.05)
    assert missing[1] == pytest.approx(0.05, rel=0.1)


def test_same_generator_state_gives_the_same_scan() -> None:
    model = ProfilerModel(sweep_jitter=0.01)
    first, second = _scan(model=model, seed=5), _scan(model=model, seed=5)
    np.testing.assert_array_equal(first.code, second.code)
    np.testing.assert_array_equal(first.height, second.height)
    other = _scan(model=model, seed=6)
    assert not np.array_equal(first.code, other.code)


def test_sweep_jitter_distorts_the_map_that_assumes_uniform_rows() -> None:
    steady = _scan()
    jittered = _scan(model=replace(IDEAL, sweep_jitter=0.2), seed=3)
    assert steady.meta == jittered.meta
    assert not np.array_equal(steady.code, jittered.code)


def test_patch_shrink_cuts_the_far_ends() -> None:
    scan = _scan(patch_shrink_mm=5.0)
    assert scan.shape == (681, 681)
    assert (scan.meta.origin_u_mm, scan.meta.origin_v_mm) == (-1.0, -1.0)


def test_plan_and_profiler_must_agree_on_the_pitch() -> None:
    with pytest.raises(ValueError, match="pitch"):
        _scan(model=replace(IDEAL, pitch_u_mm=0.05))
