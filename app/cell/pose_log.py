"""The measurement arm's pose log during a sweep: host-stamped TCP reads, cleaned of stamp noise.

The profiler's rows are placed along the sweep by interpolating this log at each row's trigger
time (`sweep.synchronize_sweep`), so an error in a sample's time stamp becomes an error in v of
the sweep speed times the stamp error: at 100 mm/s, 1 ms is 0.1 mm, four times the row pitch.
A read is stamped at the midpoint of its request, which is right to within half its round trip;
a thread that waited for the interpreter lock, or a reply the controller delayed, makes that
round trip long and the stamp uncertain. So when the sweep ends:

1. samples whose round trip exceeds `max(2 * median, median + 0.5 ms)` are dropped (the first
   and last are kept: they bound the log);
2. with a `v_range`, so are the samples outside it: the caller keeps the stretch the arm
   crossed at constant speed, since neither the smoothing below nor the measurement's spline
   through the log follows the corner where the arm starts or stops accelerating;
3. the rest are smoothed by a local quadratic fit over `smoothing_s` either side of each sample
   (tricube weights), which averages the stamp noise of neighbouring reads and follows the
   arm's accelerations and vibrations slower than the window; 0 leaves the samples as read.

Read failures end the log and are re-raised by `stop()`.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from app.cell.config import Pose
from app.cell.devices import Arm

ROUND_TRIP_FACTOR, ROUND_TRIP_SLACK_S = 2.0, 0.5e-3


@dataclass(frozen=True)
class CleanedLog:
    """A pose log after cleaning: times (s), v (mm), how many samples were dropped for an
    uncertain stamp, and how many lay outside the range kept."""

    times: np.ndarray
    v: np.ndarray
    dropped: int
    trimmed: int = 0


def clean_pose_log(times: np.ndarray, v: np.ndarray, round_trip_s: np.ndarray,
                   smoothing_s: float, v_range: tuple[float, float] | None = None
                   ) -> CleanedLog:
    """Drop the samples with uncertain stamps (and outside `v_range`), then smooth v(t) (see
    the module docstring)."""
    t, v, rtt = (np.asarray(a, dtype=np.float64) for a in (times, v, round_trip_s))
    if not len(t) == len(v) == len(rtt):
        raise ValueError("times, v and round trips must have one value per sample")
    if smoothing_s < 0:
        raise ValueError("the smoothing window must not be negative")
    keep = np.ones(len(t), dtype=bool)
    if len(t) > 2:
        median = float(np.median(rtt))
        keep = rtt <= max(ROUND_TRIP_FACTOR * median, median + ROUND_TRIP_SLACK_S)
        keep[0] = keep[-1] = True
    dropped = int(np.count_nonzero(~keep))
    if v_range is not None:
        keep &= (v >= v_range[0]) & (v <= v_range[1])
    trimmed = int(np.count_nonzero(~keep)) - dropped
    t, v = t[keep], v[keep]
    if smoothing_s > 0 and len(t) >= 4:
        v = _local_quadratic(t, v, smoothing_s)
    return CleanedLog(t, v, dropped, trimmed)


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


class PoseLog:
    """A daemon thread sampling `arm.position()` into (host time s, v mm) pairs until stopped.

    Each sample is stamped at the midpoint of its request, and its round trip is kept.
    """

    def __init__(self, arm: Arm, to_v: Callable[[Pose], float], hz: float = 100.0,
                 smoothing_s: float = 0.04) -> None:
        if hz <= 0:
            raise ValueError("the pose log rate must be positive")
        self.arm, self.to_v, self.period, self.smoothing_s = arm, to_v, 1.0 / hz, smoothing_s
        self.times: list[float] = []
        self.v: list[float] = []
        self.round_trips: list[float] = []
        self.dropped = self.trimmed = 0
        self._stop = threading.Event()
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name=f"pose-log-{arm.name}",
                                        daemon=True)

    def start(self) -> PoseLog:
        """Take the first sample now, then keep sampling from the thread."""
        self._sample()
        self._thread.start()
        return self

    def _sample(self) -> None:
        before = time.monotonic()
        pose = self.arm.position()
        after = time.monotonic()
        stamp = 0.5 * (before + after)
        if not self.times or stamp > self.times[-1]:
            self.times.append(stamp)
            self.v.append(float(self.to_v(pose)))
            self.round_trips.append(after - before)

    def _run(self) -> None:
        while not self._stop.wait(self.period):
            try:
                self._sample()
            except BaseException as exc:  # re-raised in stop(): the sweep then fails
                self._error = exc
                return

    def stop(self, v_range: tuple[float, float] | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
        """End the log after one last sample; the cleaned ((K,) times s, (K,) v mm), only
        the samples inside `v_range` if given."""
        self._stop.set()
        self._thread.join()
        if self._error is not None:
            raise self._error
        self._sample()
        cleaned = clean_pose_log(np.array(self.times), np.array(self.v),
                                 np.array(self.round_trips), self.smoothing_s, v_range)
        self.dropped, self.trimmed = cleaned.dropped, cleaned.trimmed
        return cleaned.times, cleaned.v
