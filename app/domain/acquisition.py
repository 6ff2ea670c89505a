"""Specification-driven acquisition planning (paper eqs. 14–15) and targeted recovery fixes.

Lengths in mm in the region frame (w along the face normal, w = 0 on the nominal host), speeds in
mm/s, frequencies in Hz. An infeasible configuration is rejected before motion with
:class:`AcquisitionInfeasible`, whose ``reason`` is one of

- ``INVALID_ENVELOPE``: the envelope is empty, reversed or not finite, or the margin is negative;
- ``Z_RANGE_TOO_SMALL``: no profiler range holds the envelope plus margins (eq. 14);
- ``Z_CENTER_OUT_OF_LIMITS``: the window centre is outside the device centre limits;
- ``NO_LARGER_Z_RANGE``: a wider range was requested but the widest is in use;
- ``INVALID_SAMPLING``: a pitch, speed limit or profile size is not positive;
- ``PATCH_EXCEEDS_FOV``: the lateral patch is wider than the profile field of view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

from app.domain.metrology.model import RegionGeometry

# (range R_k mm, f_max Hz) of the Keyence LJ-X8200, paper Fig. "scanner".
LJX8200_RANGES: tuple[tuple[float, float], ...] = (
    (68.0, 500.0),
    (34.0, 1000.0),
    (17.0, 2000.0),
    (8.5, 4000.0),
    (4.25, 8000.0),
)
DEFAULT_CENTER_LIMITS_MM: tuple[float, float] = (-30.0, 30.0)
DEFAULT_PATCH_GROW_MM = 2.0


class AcquisitionInfeasible(ValueError):
    """The requested acquisition cannot be configured; ``reason`` is a stable code."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(f"{reason}: {detail}")
        self.reason = reason
        self.detail = detail


@dataclass(frozen=True)
class ZWindow:
    """Profiler measurement window: full range, centre (region-frame w) and its f_max."""

    range_mm: float
    center_mm: float
    f_max_hz: float

    @property
    def low_mm(self) -> float:
        """Lower window edge, mm."""
        return self.center_mm - 0.5 * self.range_mm

    @property
    def high_mm(self) -> float:
        """Upper window edge, mm."""
        return self.center_mm + 0.5 * self.range_mm


def _f_max(range_mm: float) -> float:
    for candidate, f_max in LJX8200_RANGES:
        if candidate == range_mm:
            return f_max
    raise AcquisitionInfeasible("Z_RANGE_TOO_SMALL", f"{range_mm} mm is not an LJ-X8200 range")


def _check_center(center_mm: float, limits: tuple[float, float]) -> None:
    if not limits[0] <= center_mm <= limits[1]:
        raise AcquisitionInfeasible(
            "Z_CENTER_OUT_OF_LIMITS",
            f"centre {center_mm:.3f} mm outside device limits [{limits[0]}, {limits[1]}] mm",
        )


def select_z_window(
    envelope_lo_mm: float,
    envelope_hi_mm: float,
    margin_mm: float,
    center_limits_mm: tuple[float, float] = DEFAULT_CENTER_LIMITS_MM,
) -> ZWindow:
    """Eq. 14: smallest ``R_k >= (hi - lo) + 2 m_z``, centred on ``(lo + hi) / 2``."""
    values = (envelope_lo_mm, envelope_hi_mm, margin_mm)
    if not all(math.isfinite(x) for x in values) or envelope_hi_mm < envelope_lo_mm:
        raise AcquisitionInfeasible(
            "INVALID_ENVELOPE", f"envelope [{envelope_lo_mm}, {envelope_hi_mm}] mm"
        )
    if margin_mm < 0.0:
        raise AcquisitionInfeasible("INVALID_ENVELOPE", f"negative margin {margin_mm} mm")
    required = envelope_hi_mm - envelope_lo_mm + 2.0 * margin_mm
    fitting = [(r, f) for r, f in LJX8200_RANGES if r >= required]
    if not fitting:
        raise AcquisitionInfeasible(
            "Z_RANGE_TOO_SMALL",
            f"needs {required:.3f} mm, widest range is {max(r for r, _ in LJX8200_RANGES)} mm",
        )
    range_mm, f_max = min(fitting)
    center = 0.5 * (envelope_lo_mm + envelope_hi_mm)
    _check_center(center, center_limits_mm)
    return ZWindow(range_mm=range_mm, center_mm=center, f_max_hz=f_max)


# Angle between the laser plane and the camera's line of sight: a recess of depth d shadows a
# band of about d * tan(angle) of its floor next to one wall (LJ-X8200 geometry, approximately).
TRIANGULATION_ANGLE_RAD = 0.35
# A second, reverse sweep is planned when that shadow would cover more than this fraction of
# the feature's width: the floor and the far wall would otherwise be seen from one side only.
SHADOW_FRACTION_FOR_FUSION = 0.5


def needs_two_directions(depth_mm: float, width_mm: float) -> bool:
    """Whether a recess is deep enough, for its width, that one sweep direction is not enough."""
    return depth_mm * math.tan(TRIANGULATION_ANGLE_RAD) > SHADOW_FRACTION_FOR_FUSION * width_mm


@dataclass(frozen=True)
class AcquisitionPlan:
    """Validated scan configuration of one region (patch in region-frame mm).

    ``exposure_step`` counts exposure increases and ``attempt`` counts applied fixes, so a
    revised plan always differs from the one it revises. ``directions`` is 1 (one sweep) or 2
    (a forward and a reverse sweep fused into one measurement, so a deep feature's occlusion
    shadow on one wall is filled from the other direction); ``pose_sync`` places each profile
    at the robot's timestamped pose instead of the commanded uniform grid.
    """

    region_id: str
    window: ZWindow
    pitch_u_mm: float
    pitch_v_mm: float
    f_s_hz: float
    v_s_mm_s: float
    patch_u_mm: tuple[float, float]
    patch_v_mm: tuple[float, float]
    lead_mm: float
    fov_u_mm: float = 80.0
    exposure_step: int = 0
    attempt: int = 0
    directions: int = 1
    pose_sync: bool = True


def _sweep(window: ZWindow, pitch_v_mm: float, speed_limit_mm_s: float) -> tuple[float, float]:
    """Eq. 15: ``v_s = f_s p_v`` with ``f_s <= f_max(R_f)`` and ``v_s`` within the robot limit."""
    f_s = min(window.f_max_hz, speed_limit_mm_s / pitch_v_mm)
    return f_s, f_s * pitch_v_mm


def plan_scan(
    region: RegionGeometry,
    envelope_lo_mm: float,
    envelope_hi_mm: float,
    *,
    margin_z_mm: float = 0.5,
    patch_margin_mm: float = 2.0,
    pitch_u_mm: float = 0.025,
    pitch_v_mm: float = 0.025,
    robot_speed_limit_mm_s: float = 100.0,
    profile_points: int = 3200,
    lead_time_s: float = 0.1,
    center_limits_mm: tuple[float, float] = DEFAULT_CENTER_LIMITS_MM,
) -> AcquisitionPlan:
    """Plan a scan of ``region``: Z window (eq. 14), sweep speed (eq. 15), patch and lead.

    The patch is the face grown by ``patch_margin_mm`` on every side (so datum edges and the
    drop to the table are inside it; a circular face's bounding square is grown, so its whole
    rim, datum axis B, is); the lead-in/out covers ``lead_time_s`` at sweep speed.
    """
    if min(pitch_u_mm, pitch_v_mm, robot_speed_limit_mm_s) <= 0.0 or profile_points <= 0:
        raise AcquisitionInfeasible(
            "INVALID_SAMPLING",
            f"pitches {pitch_u_mm}, {pitch_v_mm} mm, speed limit {robot_speed_limit_mm_s} mm/s,"
            f" {profile_points} points must all be positive",
        )
    if patch_margin_mm < 0.0 or lead_time_s < 0.0:
        raise AcquisitionInfeasible("INVALID_SAMPLING", "patch margin and lead time must be >= 0")
    window = select_z_window(envelope_lo_mm, envelope_hi_mm, margin_z_mm, center_limits_mm)
    fov = profile_points * pitch_u_mm
    patch_u = (-patch_margin_mm, region.size_u_mm + patch_margin_mm)
    patch_v = (-patch_margin_mm, region.size_v_mm + patch_margin_mm)
    if patch_u[1] - patch_u[0] > fov:
        raise AcquisitionInfeasible(
            "PATCH_EXCEEDS_FOV",
            f"patch width {patch_u[1] - patch_u[0]:.3f} mm > field of view {fov:.3f} mm",
        )
    f_s, v_s = _sweep(window, pitch_v_mm, robot_speed_limit_mm_s)
    return AcquisitionPlan(
        region_id=region.region_id,
        window=window,
        pitch_u_mm=pitch_u_mm,
        pitch_v_mm=pitch_v_mm,
        f_s_hz=f_s,
        v_s_mm_s=v_s,
        patch_u_mm=patch_u,
        patch_v_mm=patch_v,
        lead_mm=v_s * lead_time_s,
        fov_u_mm=fov,
    )


FixKind = Literal["widen_patch", "shift_z_center", "larger_z_range", "exposure", "repeat",
                  "second_direction"]


@dataclass(frozen=True)
class AcquisitionFix:
    """A targeted change of the measurement process only (paper §Diagnostic Recovery)."""

    kind: FixKind
    z_center_shift_mm: float = 0.0
    patch_grow_mm: float = 0.0


def _larger_window(window: ZWindow) -> ZWindow:
    wider = sorted(r for r, _ in LJX8200_RANGES if r > window.range_mm)
    if not wider:
        raise AcquisitionInfeasible(
            "NO_LARGER_Z_RANGE", f"{window.range_mm} mm is already the widest range"
        )
    return ZWindow(range_mm=wider[0], center_mm=window.center_mm, f_max_hz=_f_max(wider[0]))


def apply_fix(
    plan: AcquisitionPlan,
    fix: AcquisitionFix,
    center_limits_mm: tuple[float, float] = DEFAULT_CENTER_LIMITS_MM,
) -> AcquisitionPlan:
    """Revise ``plan`` by ``fix``, re-validating what the fix touches; ``attempt`` increments."""
    revised = replace(plan, attempt=plan.attempt + 1)
    if fix.kind == "widen_patch":
        grow = fix.patch_grow_mm if fix.patch_grow_mm > 0.0 else DEFAULT_PATCH_GROW_MM
        patch_u = (plan.patch_u_mm[0] - grow, plan.patch_u_mm[1] + grow)
        if patch_u[1] - patch_u[0] > plan.fov_u_mm:
            raise AcquisitionInfeasible(
                "PATCH_EXCEEDS_FOV",
                f"widened patch {patch_u[1] - patch_u[0]:.3f} mm > field of view"
                f" {plan.fov_u_mm:.3f} mm",
            )
        patch_v = (plan.patch_v_mm[0] - grow, plan.patch_v_mm[1] + grow)
        return replace(revised, patch_u_mm=patch_u, patch_v_mm=patch_v)
    if fix.kind == "shift_z_center":
        center = plan.window.center_mm + fix.z_center_shift_mm
        _check_center(center, center_limits_mm)
        return replace(revised, window=replace(plan.window, center_mm=center))
    if fix.kind == "larger_z_range":
        window = _larger_window(plan.window)
        # A lower f_max can only lower f_s, so the robot limit still holds (eq. 15).
        f_s = min(plan.f_s_hz, window.f_max_hz)
        return replace(
            revised,
            window=window,
            f_s_hz=f_s,
            v_s_mm_s=f_s * plan.pitch_v_mm,
            lead_mm=plan.lead_mm * f_s / plan.f_s_hz,
        )
    if fix.kind == "exposure":
        return replace(revised, exposure_step=plan.exposure_step + 1)
    if fix.kind == "second_direction":
        return replace(revised, directions=2)
    return revised
