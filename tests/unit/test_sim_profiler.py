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
    CounterboreAsBuilt,
    DentAsBuilt,
    FaceAsBuilt,
    GrooveAsBuilt,
    HoleAsBuilt,
    Placement,
    ProfilerModel,
    StepAsBuilt,
    render_rays,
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


def _shadow_span(scan: HeightMap, hole: HoleAsBuilt) -> tuple[float, float]:
    col = _pixel(scan, hole.center_u_mm, 0.0)[1]
    v = scan.v_coords()
    in_hole = np.abs(v - hole.center_v_mm) < 0.5 * hole.diameter_mm
    shadow = v[in_hole & (scan.code[:, col] == ReturnCode.NO_RETURN)]
    return float(shadow.min()), float(shadow.max())


def test_reverse_sweep_moves_the_shadow_to_the_other_wall() -> None:
    # Ø6 × 3 blind hole, 0.35 rad: a 3 tan(0.35) = 1.095 mm band next to the leading wall.
    band = 3.0 * math.tan(0.35)
    low, high = BLIND.center_v_mm - 3.0, BLIND.center_v_mm + 3.0
    forward = _shadow_span(_scan(), BLIND)
    backward = _shadow_span(_scan(direction=-1), BLIND)
    assert forward == pytest.approx((high - band, high), abs=0.03)
    assert backward == pytest.approx((low, low + band), abs=0.03)


def test_step_tread_is_exact_and_shadowed_only_when_sweeping_toward_the_riser() -> None:
    # Tread 0.8 mm below the host for v > 12: sweeping +v the camera looks away from the
    # riser; sweeping -v it looks across it and loses 0.8 tan(0.35) = 0.292 mm of tread.
    face = FaceAsBuilt("f", 20.0, 20.0, (), steps=(StepAsBuilt("S", "v", 12.0, 0.8),))
    plan = _plan(-0.9, 0.1)
    for direction, shadow in ((1, 0.0), (-1, 0.8 * math.tan(0.35))):
        scan = _scan(face=face, plan=plan, direction=direction)
        v = scan.v_coords()
        col = _pixel(scan, 6.0, 0.0)[1]
        column, heights = scan.code[:, col], scan.height[:, col]
        on_face = (v >= 0.0) & (v <= 20.0)
        tread = on_face & (v > 12.0)
        np.testing.assert_array_equal(heights[on_face & ~tread], 0.0)
        lost = tread & (column == ReturnCode.NO_RETURN)
        np.testing.assert_array_equal(heights[tread & ~lost], -0.8)
        width = float(v[lost].max() - 12.0) if lost.any() else 0.0
        assert width == pytest.approx(shadow, abs=0.03)


def test_counterbore_seat_and_eccentric_inner_bore_are_exact() -> None:
    bore = CounterboreAsBuilt(
        "CB", 10.0, 10.0, 8.0, 1.0, 4.0, 2.5, inner_offset_u_mm=0.3, inner_offset_v_mm=0.0
    )
    face = FaceAsBuilt("f", 20.0, 20.0, (), counterbores=(bore,))
    scan = _scan(face=face, plan=_plan(-2.6, 0.1))
    u, v = scan.u_coords(), scan.v_coords()
    r_outer = np.hypot(u[None, :] - 10.0, v[:, None] - 10.0)
    r_inner = np.hypot(u[None, :] - 10.3, v[:, None] - 10.0)
    valid = scan.code == ReturnCode.VALID
    expected = np.where(r_outer < 4.0, np.where(r_inner < 2.0, -2.5, -1.0), 0.0)
    on_face = ((u >= 0.0) & (u <= 20.0))[None, :] & ((v >= 0.0) & (v <= 20.0))[:, None]
    np.testing.assert_array_equal(scan.height[valid & on_face], expected[valid & on_face])
    # Shadows only ever hide floor: every pixel of the seat ring and inner floor band far from
    # the +v walls returns.
    assert valid[(r_outer < 3.9) & (r_inner > 2.1) & (v[:, None] < 10.0)].all()
    assert valid[(r_inner < 1.9) & (v[:, None] < 10.0)].all()


def test_groove_footprint_under_yaw_and_its_tilted_floor_are_exact() -> None:
    groove = GrooveAsBuilt("G", 10.0, 9.0, 12.0, 3.0, 0.5, 30.0, floor_tilt_mm=0.06)
    face = FaceAsBuilt("f", 20.0, 20.0, (), grooves=(groove,))
    placement = Placement(du_mm=0.2, dv_mm=-0.1, yaw_rad=math.radians(1.0))
    scan = _scan(face=face, placement=placement, plan=_plan(-0.6, 0.1))
    # Scan → part frame: rotate back about the moved face centre (10.2, 9.9).
    yaw = math.radians(1.0)
    du = scan.u_coords()[None, :] - 10.2
    dv = scan.v_coords()[:, None] - 9.9
    a = math.cos(yaw) * du + math.sin(yaw) * dv + 10.0
    b = -math.sin(yaw) * du + math.cos(yaw) * dv + 10.0
    c, s = math.cos(math.radians(30.0)), math.sin(math.radians(30.0))
    along = c * (a - 10.0) + s * (b - 9.0)
    across = -s * (a - 10.0) + c * (b - 9.0)
    inside = (np.abs(along) < 6.0) & (np.abs(across) < 1.5)
    valid = scan.code == ReturnCode.VALID
    recessed = valid & (scan.height < -0.25)
    np.testing.assert_array_equal(recessed, inside & valid)
    floor = -0.5 + 0.06 * along / 12.0
    np.testing.assert_allclose(scan.height[recessed], floor[recessed], atol=1e-12)


def test_dent_is_a_spherical_cap_of_the_stated_radius_and_depth() -> None:
    dent = DentAsBuilt(6.0, 14.0, 1.5, 0.05)
    face = FaceAsBuilt("f", 20.0, 20.0, (), dents=(dent,))
    scan = _scan(face=face, plan=_plan(-0.1, 0.1))
    r, c = _pixel(scan, 6.0, 14.0)
    assert scan.height[r, c] == pytest.approx(-0.05, abs=1e-12)
    sphere = (1.5**2 + 0.05**2) / (2 * 0.05)
    r, c = _pixel(scan, 6.75, 14.0)
    assert scan.height[r, c] == pytest.approx(-(math.sqrt(sphere**2 - 0.75**2) - sphere + 0.05))
    rho = np.hypot(scan.u_coords()[None, :] - 6.0, scan.v_coords()[:, None] - 14.0)
    assert np.all(scan.height[(rho >= 1.5) & (rho < 3.0)] == 0.0)
    assert np.all(scan.height[rho < 1.45] < 0.0)


def test_profile_timing_and_the_robot_pose_log() -> None:
    plan = _plan()
    forward = _scan(model=replace(IDEAL, encoder_noise_mm=0.0))
    lead_s = plan.lead_mm / plan.v_s_mm_s
    assert forward.row_time_s is not None and forward.pose_time_s is not None
    np.testing.assert_allclose(np.diff(forward.row_time_s), 1.0 / plan.f_s_hz)
    assert forward.row_time_s[0] == pytest.approx(lead_s)
    np.testing.assert_allclose(np.diff(forward.pose_time_s), 1.0 / 250.0)
    assert forward.pose_time_s[-1] >= forward.row_time_s[-1] + lead_s
    # Without jitter the logged pose is the commanded line through the rows.
    expected = forward.meta.origin_v_mm + plan.v_s_mm_s * (forward.pose_time_s - lead_s)
    np.testing.assert_allclose(forward.pose_v_mm, expected, atol=1e-9)
    backward = _scan(direction=-1)
    assert backward.meta.direction == -1 and backward.row_time_s is not None
    np.testing.assert_allclose(backward.row_time_s, forward.row_time_s[::-1])
    noisy = _scan(model=replace(IDEAL, encoder_noise_mm=0.005))
    assert noisy.pose_v_mm is not None
    assert np.std(noisy.pose_v_mm - expected) == pytest.approx(0.005, rel=0.3)


def test_the_pose_log_is_drawn_last_so_a_steady_sweep_does_not_depend_on_it() -> None:
    model = ProfilerModel()
    quiet = _scan(model=replace(model, encoder_noise_mm=0.0), seed=4)
    logged = _scan(model=model, seed=4)
    assert quiet.height.tobytes() == logged.height.tobytes()
    np.testing.assert_array_equal(quiet.code, logged.code)


def test_jittered_scans_repeat_exactly_from_the_same_generator_state() -> None:
    model = ProfilerModel(sweep_jitter=0.05)
    first, second = _scan(model=model, seed=5), _scan(model=model, seed=5)
    assert first.height.tobytes() == second.height.tobytes()
    for name in ("row_time_s", "pose_time_s", "pose_v_mm"):
        np.testing.assert_array_equal(getattr(first, name), getattr(second, name))
    other = _scan(model=model, seed=6)
    assert other.pose_v_mm is not None and first.pose_v_mm is not None
    assert not np.array_equal(first.pose_v_mm, other.pose_v_mm)


def test_infeasible_settings_are_rejected() -> None:
    with pytest.raises(ValueError, match="direction"):
        _scan(direction=0)
    with pytest.raises(ValueError, match="f_max"):
        _scan(plan=replace(_plan(), f_s_hz=9000.0, v_s_mm_s=225.0))
    with pytest.raises(ValueError, match="eq. 15"):
        _scan(plan=replace(_plan(), v_s_mm_s=50.0))
    with pytest.raises(ValueError, match="field of view"):
        _scan(plan=replace(_plan(), patch_u_mm=(-1.0, 80.5)))
    with pytest.raises(ValueError, match="sweep_jitter"):
        _scan(model=replace(IDEAL, sweep_jitter=0.5))
    with pytest.raises(ValueError, match="dent too steep"):
        _scan(face=FaceAsBuilt("f", 20.0, 20.0, (), dents=(DentAsBuilt(5.0, 5.0, 1.0, 0.8),)))
    with pytest.raises(ValueError, match="inside and below"):
        CounterboreAsBuilt("CB", 5.0, 5.0, 6.0, 1.0, 4.0, 0.5)


@pytest.mark.parametrize("direction", [1, -1])
def test_rays_render_the_same_for_one_row_alone_or_rows_in_any_order(direction: int) -> None:
    # Every feature kind, tilted, moved and yawed: each row rendered alone (one profile, as the
    # LJ-X fake's scene asks) and the rows shuffled (a reverse sweep) match the grid exactly.
    face = FaceAsBuilt(
        "f", 20.0, 20.0, (BLIND, THROUGH), flatness_bow_mm=0.01,
        counterbores=(CounterboreAsBuilt("CB", 14.0, 5.0, 5.0, 0.5, 2.0, 1.5),),
        grooves=(GrooveAsBuilt("G", 5.0, 16.0, 6.0, 1.5, 0.4, 20.0),),
        steps=(StepAsBuilt("S", "u", 18.5, 0.3),), dents=(DentAsBuilt(12.0, 12.0, 1.0, 0.03),),
    )
    placement = Placement(du_mm=0.2, dv_mm=-0.1, yaw_rad=0.01, z_offset_mm=0.05,
                          tilt_u_rad=0.003, tilt_v_rad=-0.002)
    u = -1.0 + 0.025 * np.arange(881)
    v = -1.0 + 0.025 * np.arange(881)
    w, returns = render_rays(face, placement, u, v, IDEAL, direction)
    assert w.shape == returns.shape == (881, 881) and not returns.all()
    assert np.unique(np.round(w[returns], 3)).size > 100       # host, floors, dent, table
    for i in (0, 120, 360, 440, 600, 880):
        w_i, returns_i = render_rays(face, placement, u, v[i : i + 1], IDEAL, direction)
        np.testing.assert_array_equal(w_i[0], w[i])
        np.testing.assert_array_equal(returns_i[0], returns[i])
    for order in (np.arange(len(v))[::-1], np.random.default_rng(1).permutation(len(v))):
        w_p, returns_p = render_rays(face, placement, u, v[order], IDEAL, direction)
        np.testing.assert_array_equal(w_p, w[order])
        np.testing.assert_array_equal(returns_p, returns[order])
