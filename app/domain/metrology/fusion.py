"""Fusion of two opposite-direction sweeps of one patch into one height map.

A triangulation profiler shadows the floor of a recess next to the wall its camera looks
across, and which wall that is depends on the sweep direction (:mod:`app.sim.profiler`). Two
sweeps in opposite directions within one measurement see complementary floors, so their fusion
loses the shadow. Assumptions, checked where the metadata allows: the same patch of the same
placed part (the part does not move between sweeps), the same calibration, u grid, v pitch and
Z window, and opposite sweep directions; both maps on true positions (synchronised) or both on
commanded ones. The forward map is the base; its samples without a valid return are filled
from the backward map's nearest row in v (within one pitch), without interpolation.

Per sample: forward VALID → forward; else backward VALID → backward; neither → an
out-of-window code (the surface was seen outside the Z window) wins over a missing-return code,
otherwise the forward map's code is kept.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy import ndimage

from app.domain.metrology.scan import HeightMap, ReturnCode, is_missing

FILL_GUARD_PX = 2


class FusionError(ValueError):
    """The two maps cannot be fused; the message names the mismatch."""


def _check_compatible(forward: HeightMap, backward: HeightMap) -> None:
    f, b = forward.meta, backward.meta
    for name in ("region_id", "calibration_id"):
        if getattr(f, name) != getattr(b, name):
            raise FusionError(f"{name} differs: {getattr(f, name)!r} vs {getattr(b, name)!r}")
    for name in ("pitch_u_mm", "pitch_v_mm", "origin_u_mm", "z_center_mm", "z_range_mm"):
        x, y = getattr(f, name), getattr(b, name)
        if not math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-9):
            raise FusionError(f"{name} differs: {x} vs {y}")
    if forward.shape[1] != backward.shape[1]:
        raise FusionError(f"column count differs: {forward.shape[1]} vs {backward.shape[1]}")
    if f.direction == 0 or f.direction != -b.direction:
        raise FusionError(f"sweep directions {f.direction} and {b.direction} are not opposite")
    if (forward.v_axis_mm is None) != (backward.v_axis_mm is None):
        raise FusionError("one map is synchronised and the other is not: do both or neither")


def fuse_opposite(forward: HeightMap, backward: HeightMap) -> HeightMap:
    """One ``(Nv, Nu)`` map from two opposite sweeps of the same patch (``direction`` 0).

    The forward sweep is the base: its rows, v positions and valid returns are kept unchanged.
    Each of its samples without a valid return, at least ``FILL_GUARD_PX`` samples away from any
    forward return, is filled from the backward sweep's nearest row (within one pitch in v),
    never interpolated: blending rows would smear every edge a contour is fitted to, while the
    shadow to fill lies in the recess floor, away from edges.
    Raises :class:`FusionError` on mismatched metadata (see the module docstring).
    """
    _check_compatible(forward, backward)
    vf, vb = forward.v_coords(), backward.v_coords()
    pitch = forward.meta.pitch_v_mm
    j = np.clip(np.searchsorted(vb, vf), 1, len(vb) - 1)
    j = np.where(np.abs(vb[j - 1] - vf) <= np.abs(vb[j] - vf), j - 1, j)
    near = np.abs(vb[j] - vf) <= pitch + 1e-9
    hb = np.where(near[:, None], backward.height[j], np.nan)
    cb = np.where(near[:, None], backward.code[j], np.uint8(ReturnCode.NO_RETURN))
    valid_f = forward.code == ReturnCode.VALID
    # Fill only well inside forward's gaps: a sample next to a forward return may sit on an edge
    # (the rim of the recess whose floor is shadowed), where a row up to one pitch away can see
    # the other side of the edge and would move the contour.
    guard = ndimage.binary_dilation(valid_f, structure=np.ones((3, 3), bool),
                                    iterations=FILL_GUARD_PX)
    fill = ~guard & (cb == ReturnCode.VALID)
    height = np.where(valid_f, forward.height, np.where(fill, hb, np.nan))
    code = np.where(fill, np.uint8(ReturnCode.VALID), forward.code)
    seen_b = ~valid_f & (cb != ReturnCode.VALID) & is_missing(forward.code) & ~is_missing(cb)
    code = np.where(seen_b, cb, code).astype(np.uint8)
    meta = replace(forward.meta, direction=0)
    return replace(forward, height=height.astype(np.float64), code=code, meta=meta)
