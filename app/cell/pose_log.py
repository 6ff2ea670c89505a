"""The measurement arm's pose log during a sweep, cleaned for placing profile rows.

The log comes from the arm controller's real-time report (`app/cell/xarm_realtime.py`): every
sample is stamped by the controller's clock where it was measured, so no sample's time depends
on when the host read it. The profiler's rows are placed along the sweep by interpolating
this log at each row's instant (`sweep.synchronize_sweep`). Before that:

1. with a `v_range`, the samples outside it are dropped: the caller keeps the stretch the arm
   crossed at constant speed, since neither the smoothing below nor the measurement's spline
   through the log follows the corner where the arm starts or stops accelerating;
2. the rest are smoothed by a local quadratic fit over `smoothing_s` either side of each sample
   (tricube weights), which averages the encoder and servo noise of neighbouring samples and
   follows the arm's accelerations and vibrations slower than the window; 0 leaves the samples
   as reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CleanedLog:
    """A pose log after cleaning: times (s, the arm's clock), v (mm), and how many samples lay
    outside the range kept."""

    times: np.ndarray
    v: np.ndarray
    trimmed: int = 0


def clean_pose_log(times: np.ndarray, v: np.ndarray, smoothing_s: float,
                   v_range: tuple[float, float] | None = None) -> CleanedLog:
    """Keep the samples inside `v_range` (if given), then smooth v(t) (see the module
    docstring); `times` (K,) s strictly increasing, `v` (K,) mm."""
    t, v = (np.asarray(a, dtype=np.float64) for a in (times, v))
    if len(t) != len(v):
        raise ValueError("times and v must have one value per sample")
    if smoothing_s < 0:
        raise ValueError("the smoothing window must not be negative")
    if len(t) > 1 and not np.all(np.diff(t) > 0):
        raise ValueError("the pose log's times must increase strictly")
    keep = np.ones(len(t), dtype=bool)
    if v_range is not None:
        keep &= (v >= v_range[0]) & (v <= v_range[1])
    trimmed = int(np.count_nonzero(~keep))
    t, v = t[keep], v[keep]
    if smoothing_s > 0 and len(t) >= 4:
        v = _local_quadratic(t, v, smoothing_s)
    return CleanedLog(t, v, trimmed)


def _local_quadratic(t: np.ndarray, v: np.ndarray, h: float) -> np.ndarray:
    """v(t) re-estimated at each t by a tricube-weighted quadratic fit over [t - h, t + h]
    (a sample with fewer than four neighbours in its window keeps its value)."""
    out = v.copy()
    for i, ti in enumerate(t):
        lo, hi = np.searchsorted(t, ti - h), np.searchsorted(t, ti + h, side="right")
        if hi - lo < 4:
            continue
        d = t[lo:hi] - ti
        w = (1.0 - np.minimum(np.abs(d / h), 1.0) ** 3) ** 3
        a = np.stack([np.ones_like(d), d, d * d], axis=1) * np.sqrt(w)[:, None]
        coef, *_ = np.linalg.lstsq(a, v[lo:hi] * np.sqrt(w), rcond=None)
        out[i] = coef[0]
    return out


def time_at(log: CleanedLog, v_at: float, v_from: float | None = None) -> float | None:
    """The instant the arm was at `v_at` mm, by the cleaned log (times and v increasing in the
    sweep's direction: multiply v by -1 for a backward sweep).

    Inside the logged v it is interpolated. The steady stretch begins at `v_from` (the range
    kept, at the sweep's constant speed), and its first sample lies anywhere up to one sample
    spacing past it; a point between the two is reached at that constant speed, so it is
    extrapolated from the line through the stretch's first samples. None when `v_at` lies
    anywhere else: before the steady stretch, or further from its samples than that."""
    t, v = log.times, log.v
    if len(t) < 2:
        return None
    if v[0] <= v_at <= v[-1]:
        return float(np.interp(v_at, v, t))
    step = float(v[1] - v[0])
    if v_from is None or not (v_from <= v_at < v[0]) or not (0 < v[0] - v_at <= step):
        return None
    n = min(len(t), 5)
    slope, intercept = np.polyfit(v[:n], t[:n], 1)
    return float(slope * v_at + intercept)
