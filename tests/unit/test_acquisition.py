"""Acquisition planning: Z range rule (eq. 14), sweep speed (eq. 15), feasibility, fixes."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.domain.acquisition import (
    LJX8200_RANGES,
    AcquisitionFix,
    AcquisitionInfeasible,
    apply_fix,
    plan_scan,
    select_z_window,
)
from app.domain.metrology.model import RegionGeometry

FACE = RegionGeometry("face_A", 40.0, 40.0, ())


@pytest.mark.parametrize(
    ("lo", "hi", "margin", "expected_range", "expected_f_max"),
    [
        (-0.1, 0.1, 0.5, 4.25, 8000.0),  # a surface: the narrowest range, 8 kHz
        (-3.0, 0.1, 0.5, 4.25, 8000.0),  # 3.1 + 1.0 = 4.1 still fits 4.25
        (-6.05, 0.1, 0.5, 8.5, 4000.0),  # a 6 mm bore
        (-10.0, 0.0, 0.5, 17.0, 2000.0),  # a 10 mm step: both levels, wider range
        (-20.0, 10.0, 1.0, 34.0, 1000.0),
        (-33.0, 33.0, 0.5, 68.0, 500.0),
    ],
)
def test_smallest_sufficient_range_is_selected(
    lo: float, hi: float, margin: float, expected_range: float, expected_f_max: float
) -> None:
    window = select_z_window(lo, hi, margin)
    assert (window.range_mm, window.f_max_hz) == (expected_range, expected_f_max)
    assert window.center_mm == pytest.approx((lo + hi) / 2)
    assert window.low_mm <= lo - margin and window.high_mm >= hi + margin


def test_the_same_narrow_range_is_shifted_to_each_surface_level() -> None:
    # Paper Fig. z-example (a)/(b): same range size, centre follows the surface.
    raised, recessed = select_z_window(-0.1, 0.1, 0.5), select_z_window(-12.1, -11.9, 0.5)
    assert raised.range_mm == recessed.range_mm == 4.25
    assert recessed.center_mm == pytest.approx(-12.0)


@given(
    lo=st.floats(-40.0, 40.0),
    width=st.floats(0.0, 80.0),
    margin=st.floats(0.0, 2.0),
)
def test_selected_range_is_minimal_and_sufficient(lo: float, width: float, margin: float) -> None:
    hi = lo + width
    required = width + 2 * margin
    try:
        window = select_z_window(lo, hi, margin, center_limits_mm=(-100.0, 100.0))
    except AcquisitionInfeasible as error:
        assert error.reason == "Z_RANGE_TOO_SMALL"
        assert required > max(r for r, _ in LJX8200_RANGES)
        return
    assert window.range_mm >= required
    assert all(r < required for r, _ in LJX8200_RANGES if r < window.range_mm)


@pytest.mark.parametrize(
    ("lo", "hi", "margin", "reason"),
    [
        (-40.0, 30.0, 0.5, "Z_RANGE_TOO_SMALL"),
        (-40.0, -38.0, 0.5, "Z_CENTER_OUT_OF_LIMITS"),
        (1.0, 0.0, 0.5, "INVALID_ENVELOPE"),
        (0.0, float("nan"), 0.5, "INVALID_ENVELOPE"),
        (0.0, 1.0, -0.1, "INVALID_ENVELOPE"),
    ],
)
def test_infeasible_windows_are_rejected_with_a_reason(
    lo: float, hi: float, margin: float, reason: str
) -> None:
    with pytest.raises(AcquisitionInfeasible) as raised:
        select_z_window(lo, hi, margin)
    assert raised.value.reason == reason


def test_scan_speed_is_frequency_times_pitch_within_the_robot_limit() -> None:
    # 8 kHz × 25 µm = 200 mm/s exceeds the 100 mm/s robot limit: f_s drops to 4 kHz.
    plan = plan_scan(FACE, -0.1, 0.1)
    assert plan.window.f_max_hz == 8000.0
    assert (plan.f_s_hz, plan.v_s_mm_s) == pytest.approx((4000.0, 100.0))
    # 68 mm range: f_max 500 Hz → 12.5 mm/s, well inside the robot limit.
    wide = plan_scan(FACE, -33.0, 33.0)
    assert (wide.f_s_hz, wide.v_s_mm_s) == pytest.approx((500.0, 12.5))
    # A coarser sweep pitch is limited by the robot again: 8 kHz × 0.05 = 400 > 100.
    coarse = plan_scan(FACE, -0.1, 0.1, pitch_v_mm=0.05)
    assert coarse.v_s_mm_s == pytest.approx(100.0) and coarse.f_s_hz == pytest.approx(2000.0)


def test_patch_covers_the_face_with_margin_and_lead() -> None:
    plan = plan_scan(FACE, -0.1, 0.1, patch_margin_mm=2.0, lead_time_s=0.1)
    assert plan.patch_u_mm == (-2.0, 42.0) and plan.patch_v_mm == (-2.0, 42.0)
    assert plan.lead_mm == pytest.approx(10.0) and plan.fov_u_mm == pytest.approx(80.0)


def test_patch_wider_than_the_profile_is_infeasible() -> None:
    wide_face = RegionGeometry("big", 78.0, 20.0, ())
    with pytest.raises(AcquisitionInfeasible) as raised:
        plan_scan(wide_face, -0.1, 0.1)
    assert raised.value.reason == "PATCH_EXCEEDS_FOV"
    with pytest.raises(AcquisitionInfeasible) as raised:
        plan_scan(FACE, -0.1, 0.1, pitch_v_mm=0.0)
    assert raised.value.reason == "INVALID_SAMPLING"


def test_fixes_change_only_what_they_target() -> None:
    plan = plan_scan(FACE, -6.05, 0.1)
    widened = apply_fix(plan, AcquisitionFix("widen_patch", patch_grow_mm=3.0))
    assert widened.patch_u_mm == (-5.0, 45.0) and widened.patch_v_mm == (-5.0, 45.0)
    assert widened.window == plan.window and widened.attempt == plan.attempt + 1
    shifted = apply_fix(plan, AcquisitionFix("shift_z_center", z_center_shift_mm=-1.5))
    assert shifted.window.center_mm == pytest.approx(plan.window.center_mm - 1.5)
    assert shifted.window.range_mm == plan.window.range_mm
    larger = apply_fix(plan, AcquisitionFix("larger_z_range"))
    assert (larger.window.range_mm, larger.window.f_max_hz) == (17.0, 2000.0)
    assert larger.window.center_mm == plan.window.center_mm
    assert larger.v_s_mm_s == pytest.approx(larger.f_s_hz * larger.pitch_v_mm)
    assert larger.f_s_hz <= 2000.0
    exposed = apply_fix(plan, AcquisitionFix("exposure"))
    assert exposed.exposure_step == 1 and exposed.window == plan.window
    repeated = apply_fix(plan, AcquisitionFix("repeat"))
    assert repeated == type(plan)(**{**plan.__dict__, "attempt": 1})


def test_fixes_that_cannot_be_applied_are_infeasible() -> None:
    widest = plan_scan(FACE, -33.0, 33.0)
    with pytest.raises(AcquisitionInfeasible) as raised:
        apply_fix(widest, AcquisitionFix("larger_z_range"))
    assert raised.value.reason == "NO_LARGER_Z_RANGE"
    with pytest.raises(AcquisitionInfeasible) as raised:
        apply_fix(
            plan_scan(FACE, -0.1, 0.1), AcquisitionFix("shift_z_center", z_center_shift_mm=31)
        )
    assert raised.value.reason == "Z_CENTER_OUT_OF_LIMITS"
    with pytest.raises(AcquisitionInfeasible) as raised:
        apply_fix(plan_scan(FACE, -0.1, 0.1), AcquisitionFix("widen_patch", patch_grow_mm=19.0))
    assert raised.value.reason == "PATCH_EXCEEDS_FOV"


def test_the_second_direction_fix_plans_a_reverse_sweep_to_fuse() -> None:
    from app.domain.acquisition import AcquisitionFix, apply_fix, needs_two_directions

    plan = plan_scan(FACE, -6.1, 0.1)
    assert plan.directions == 1
    revised = apply_fix(plan, AcquisitionFix("second_direction"))
    assert revised.directions == 2 and revised.attempt == plan.attempt + 1
    # a 6 mm deep Ø5 hole shadows more than half its floor at 20° triangulation; Ø8 does not
    assert needs_two_directions(8.0, 5.0) and not needs_two_directions(6.0, 8.0)
