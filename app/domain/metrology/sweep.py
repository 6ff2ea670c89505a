"""Sweep synchronisation: each profile placed at the robot's timestamped pose (paper eq. 15).

The profiler triggers at ``f_s`` and the map's rows sit on the commanded grid
``v = origin_v + i p_v``, but the robot's real speed varies, so rows are unevenly spaced in
truth. The map carries each row's trigger time ``row_time_s`` and the robot controller's own log
``(pose_time_s, pose_v_mm)`` on the same clock, sampled at its servo rate and not at the profile
times. :func:`synchronize_sweep` fits a least-squares cubic B-spline with uniform knots every
``knot_spacing_s`` to the pose log — it follows the robot's tracking error, whose content lies
well below 1 / (2 knot_spacing_s) (20 Hz at 25 ms), while averaging the encoder noise over the
samples of each knot interval — and evaluates it at the row times, giving ``v_axis_mm`` (every
``v_coords()`` consumer then sees true positions). Motion faster than that, e.g. per-profile
vibration, cannot be recovered. (scipy's GCV smoothing spline was tried and rejected: on pose
logs of a few hundred samples it chose near-linear fits that ignored the tracking error.)
:func:`resample_rows` / :func:`resample_uniform` re-grid rows onto chosen v positions for
consumers that need a uniform grid.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.interpolate import make_lsq_spline

from app.domain.metrology.scan import HeightMap, ReturnCode


class SweepSyncError(ValueError):
    """The map lacks the timing that synchronisation needs, or the timing is inconsistent."""


def synchronize_sweep(hm: HeightMap, *, knot_spacing_s: float = 0.025) -> HeightMap:
    """Copy of ``hm`` with ``v_axis_mm`` ``(Nv,)`` (mm) reconstructed from its pose log.

    Raises :class:`SweepSyncError` when ``row_time_s`` or the pose log is missing, when a row
    was triggered outside the logged interval (no extrapolation), or when the reconstructed
    positions do not increase with the row index.
    """
    if hm.row_time_s is None:
        raise SweepSyncError("cannot synchronise the sweep: the map has no row_time_s")
    if hm.pose_time_s is None or hm.pose_v_mm is None:
        raise SweepSyncError("cannot synchronise the sweep: the map has no pose log")
    t, pose_v = hm.pose_time_s, hm.pose_v_mm
    rows = hm.row_time_s
    if rows.min() < t[0] or rows.max() > t[-1]:
        raise SweepSyncError(
            f"rows triggered over [{rows.min():.6f}, {rows.max():.6f}] s lie outside the pose"
            f" log [{t[0]:.6f}, {t[-1]:.6f}] s"
        )
    if len(t) < 8:
        raise SweepSyncError(f"the pose log has {len(t)} samples, at least 8 are needed")
    x = t - t[0]
    intervals = max(1, min(math.ceil(x[-1] / knot_spacing_s), len(t) // 4))
    inner = np.linspace(0.0, x[-1], intervals + 1)[1:-1]
    knots = np.concatenate([np.zeros(4), inner, np.full(4, x[-1])])
    try:
        spline = make_lsq_spline(x, pose_v, knots, k=3)
    except (ValueError, np.linalg.LinAlgError) as error:
        raise SweepSyncError(f"pose log cannot be fitted: {error}") from error
    v_axis = np.asarray(spline(rows - t[0]), dtype=np.float64)
    if np.any(np.diff(v_axis) <= 0.0):
        raise SweepSyncError("reconstructed row positions do not increase along the stored rows")
    return replace(hm, v_axis_mm=v_axis)


def resample_rows(hm: HeightMap, v_target_mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Heights and codes ``(M, Nu)`` of ``hm`` at region-frame rows ``v_target_mm`` ``(M,)``.

    Between two rows whose samples are both VALID the height is interpolated linearly in v;
    otherwise the nearer row's sample (height and code) is taken unchanged, so a target on a row
    reproduces it exactly. Targets outside the map's v range get NO_RETURN (no data).
    """
    vs = hm.v_coords()
    target = np.asarray(v_target_mm, dtype=np.float64)
    lo = np.clip(np.searchsorted(vs, target, side="right") - 1, 0, len(vs) - 2)
    weight = ((target - vs[lo]) / (vs[lo + 1] - vs[lo]))[:, None]
    near = np.where(weight[:, 0] < 0.5, lo, lo + 1)
    valid = hm.code == ReturnCode.VALID
    both = valid[lo] & valid[lo + 1]
    with np.errstate(invalid="ignore"):
        blend = (1.0 - weight) * hm.height[lo] + weight * hm.height[lo + 1]
    height = np.where(both, blend, hm.height[near])
    code = np.where(both, np.uint8(ReturnCode.VALID), hm.code[near]).astype(np.uint8)
    outside = (target < vs[0]) | (target > vs[-1])
    height[outside] = np.nan
    code[outside] = ReturnCode.NO_RETURN
    return height, code


def resample_uniform(hm: HeightMap) -> HeightMap:
    """``hm`` re-gridded onto its commanded uniform rows (``v_axis_mm`` and row times dropped).

    A map without ``v_axis_mm`` is already uniform and is returned as is. The pose log is kept
    as provenance; rows the sweep did not reach are NO_RETURN.
    """
    if hm.v_axis_mm is None:
        return hm
    height, code = resample_rows(hm, hm.commanded_v_coords())
    return replace(hm, height=height, code=code, v_axis_mm=None, row_time_s=None)
