"""Measurement diagnostic and targeted recovery (paper §Evidence-Coverage Steering).

Steering is evidence-driven, not value-driven: only the failure codes of inadmissible records and
the reconstruction diagnostics are read, never a measured value or a tolerance, so an admitted
out-of-tolerance record is simply ``ADMITTED``.

Targeted fixes, in precedence order (the first that applies is proposed):

1. Z clipping → ``shift_z_center`` by the observed host level when the host is seen off its
   nominal level w = 0 by more than ``HOST_LEVEL_TOLERANCE_MM`` in the direction of the
   clipping (low for BELOW, high for ABOVE), else ``larger_z_range``;
2. boundary contact or truncation → ``widen_patch``;
3. missing returns → ``exposure``: low density, low interior coverage, a host ring around a
   recessed feature without returns (``HOST_SUPPORT``), a step support region without returns
   (``STEP_SUPPORT``), a counterbore level unobserved (``COUNTERBORE_LEVELS``), a groove floor
   seen over too small an extent (``FLOOR_EXTENT``); a blind recess floor unobserved
   (``NO_FLOOR``: a deep, narrow feature shadowed by its own wall) → ``second_direction``, a
   reverse sweep fused with the first;
4. a host plane without enough support → ``widen_patch``; an unstable tilt, fit or groove floor
   (``FLOOR_FIT``) → ``repeat``;
5. an opening contour partly unobserved without a fit problem (arc coverage, open contour) →
   ``exposure`` (the rim lost returns);
6. nested circle fits of a counterbore that are not valid for another named reason
   (``NESTED_FIT`` alone) → ``repeat``.

A scan under an unaccepted calibration (``CALIBRATION``) is ``UNRESOLVED`` at once. Failures no
acquisition change can fix from this configuration (``DRF_INVALID`` without boundary
contact: a datum edge is not visible; ``NO_CANDIDATE``: the feature is not in this region) give
``CHANGE_ACCESS``. ``AMBIGUOUS_ASSOCIATION`` and a groove footprint fragmented on
the part (``GROOVE_TRUNCATED`` without boundary contact: host-level material splits it) cannot be
recovered by acquisition at all and give ``UNRESOLVED``, as does any needed fix once the
reacquisition budget is spent.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

from app.domain.acquisition import DEFAULT_PATCH_GROW_MM, AcquisitionFix
from app.domain.metrology import failures as F
from app.domain.metrology.model import RegionMeasurement

Diagnostic = Literal["ADMITTED", "REACQUIRE", "CHANGE_ACCESS", "UNRESOLVED"]
HOST_LEVEL_TOLERANCE_MM = 0.1

_MISSING_RETURNS = (
    F.LOW_DENSITY,
    F.LOW_INTERIOR_COVERAGE,
    F.HOST_SUPPORT,
    F.STEP_SUPPORT,
    F.COUNTERBORE_LEVELS,
    F.FLOOR_EXTENT,
)
_UNSTABLE_FIT = (F.TILT_RESIDUAL, F.FIT_RESIDUAL, F.FLOOR_FIT)
_PARTIAL_CONTOUR = (F.ARC_COVERAGE, F.CONTOUR_OPEN)
_CHANGE_ACCESS = (F.DRF_INVALID, F.NO_CANDIDATE)


@dataclass(frozen=True)
class Diagnosis:
    """Diagnostic of one region scan: the kind, the proposed fix and the failures behind it."""

    kind: Diagnostic
    fix: AcquisitionFix | None
    failures: tuple[str, ...]
    reason: str


def _targeted_fix(
    failures: set[str], plane: Mapping[str, float]
) -> tuple[AcquisitionFix, str] | None:
    below, above = F.Z_CLIPPED_BELOW in failures, F.Z_CLIPPED_ABOVE in failures
    if below or above:
        level = plane.get("host_level_mm")
        # Shifting helps only when the host moved the same way as the clipped data.
        moved = level is not None and (
            (below and not above and level < -HOST_LEVEL_TOLERANCE_MM)
            or (above and not below and level > HOST_LEVEL_TOLERANCE_MM)
        )
        if moved and level is not None:
            return (
                AcquisitionFix("shift_z_center", z_center_shift_mm=float(level)),
                f"Z clipping with the host observed {level:+.3f} mm off its nominal level",
            )
        seen = "not observed" if level is None else f"at {level:+.3f} mm does not explain it"
        return AcquisitionFix("larger_z_range"), f"Z clipping; the host level {seen}"
    if F.BOUNDARY_CONTACT in failures:
        return (
            AcquisitionFix("widen_patch", patch_grow_mm=DEFAULT_PATCH_GROW_MM),
            "evidence touches or is truncated by the scan patch edge",
        )
    missing = [code for code in _MISSING_RETURNS if code in failures]
    if missing:
        return AcquisitionFix("exposure"), f"missing returns ({', '.join(missing)})"
    if F.NO_FLOOR in failures:
        return (AcquisitionFix("second_direction"),
                "recess floor unobserved: sweep the other way too and fuse (occlusion shadow)")
    if F.TILT_RESIDUAL in failures and plane.get("support_ok", 0.0) < 0.5:
        return (
            AcquisitionFix("widen_patch", patch_grow_mm=DEFAULT_PATCH_GROW_MM),
            "host plane lacks support",
        )
    unstable = [code for code in _UNSTABLE_FIT if code in failures]
    if unstable:
        return AcquisitionFix("repeat"), f"unstable tilt or primitive fit ({', '.join(unstable)})"
    partial = [code for code in _PARTIAL_CONTOUR if code in failures]
    if partial:
        return AcquisitionFix("exposure"), f"contour partly unobserved ({', '.join(partial)})"
    if F.NESTED_FIT in failures:
        return AcquisitionFix("repeat"), "counterbore circles not validly nested"
    return None


def diagnose(result: RegionMeasurement, reacquire_budget_left: int) -> Diagnosis:
    """Map a region's measurement records to ADMITTED / REACQUIRE / CHANGE_ACCESS / UNRESOLVED."""
    rejected = [m for m in result.measurements if not m.admissible]
    if not rejected:
        return Diagnosis("ADMITTED", None, (), f"{len(result.measurements)} record(s) admitted")
    present = {code for m in rejected for code in m.failures}
    codes = F.ordered(present)
    if F.CALIBRATION in present:
        return Diagnosis("UNRESOLVED", None, codes, "scan acquired under a calibration the cell "
                         "does not accept: recalibrate; no acquisition change can fix this")
    targeted = _targeted_fix(present, result.plane)
    if targeted is not None:
        fix, why = targeted
        if reacquire_budget_left <= 0:
            return Diagnosis("UNRESOLVED", None, codes, f"{why}; reacquisition budget exhausted")
        return Diagnosis("REACQUIRE", fix, codes, why)
    blocking = [code for code in _CHANGE_ACCESS if code in present]
    if blocking:
        return Diagnosis(
            "CHANGE_ACCESS",
            None,
            codes,
            f"not recoverable from this configuration ({', '.join(blocking)})",
        )
    return Diagnosis("UNRESOLVED", None, codes, "no acquisition change recovers this evidence")
